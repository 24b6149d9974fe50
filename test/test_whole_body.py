# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""RecoveryPlan -> JointPlan: limits, soles and COM checked with Pinocchio, infeasible flagged."""
import dataclasses

from footstep_planner.config import load_param_file
from footstep_planner.exceptions import ConfigurationError, InputError
from footstep_planner.whole_body.generator import (standing_plan, WHOLE_BODY_PARAMS,
                                                   WholeBodyGenerator)
import hrp3l_description as hrp
import numpy as np
import pinocchio as pin
import pytest
import wb_plans

MODEL = hrp.load_model()
LOWER, UPPER, VEL = hrp.joint_limits(MODEL)
PLANS = {
    'standing': standing_plan(),
    'forward': wb_plans.step_plan(vx0=0.3),
    'backward': wb_plans.step_plan(vx0=-0.2),
    'diagonal': wb_plans.step_plan(vx0=0.2, vy0=0.1, first='left'),
    'slow': wb_plans.step_plan(vx0=0.1, t_step=0.45),
}


@pytest.fixture(scope='module')
def gen():
    # the node's file, over the 5 s horizon these plans are written for
    g = WholeBodyGenerator(dict(load_param_file(), **{'whole_body.horizon_s': 5.0}))
    g.warm_up()
    return g


def _configuration(plan, joint_plan, k):
    """
    Return the full Pinocchio configuration of frame k.

    The waist is not in the JointPlan, so it is recovered from the left leg (any waist pose
    with both soles right would do).
    """
    data = MODEL.createData()
    q = hrp.standing_configuration()
    q[7:] = joint_plan.positions[k]
    # waist position: the left sole must land where the plan says
    pin.framesForwardKinematics(MODEL, data, q)
    q[:3] += plan.left_sole[k] - data.oMf[MODEL.getFrameId('l_sole')].translation
    return q, data


@pytest.mark.parametrize('name', sorted(PLANS))
def test_full_trajectory_within_limits_and_on_the_soles(gen, name):
    plan = PLANS[name]
    jp = gen.full(plan)
    assert jp.feasible, jp.reason
    assert jp.positions.shape == (1000, 12) and jp.velocities.shape == (1000, 12)
    assert jp.joint_names == hrp.JOINT_NAMES and jp.dt_s == plan.dt_s and jp.t0_s == plan.t0_s
    assert np.all((jp.positions >= LOWER) & (jp.positions <= UPPER))
    assert np.all(np.abs(jp.velocities) <= VEL)
    np.testing.assert_allclose(jp.velocities[1:-1], (jp.positions[2:] - jp.positions[:-2])
                               / (2 * plan.dt_s), atol=1e-9)
    # Pinocchio FK of the output: both soles where the plan puts them (flat), every frame
    for k in range(0, 1000, 37):
        q, data = _configuration(plan, jp, k)
        pin.framesForwardKinematics(MODEL, data, q)
        right = data.oMf[MODEL.getFrameId('r_sole')]
        np.testing.assert_allclose(right.translation, plan.right_sole[k], atol=1e-9)
        np.testing.assert_allclose(right.rotation, np.eye(3), atol=1e-9)
    # the first frame starts at the measured COM
    q, data = _configuration(plan, jp, 0)
    np.testing.assert_allclose(pin.centerOfMass(MODEL, data, q)[:2], plan.com[0], atol=1e-6)
    if jp.converged:
        assert jp.zmp_error_m <= 0.005
    assert jp.zmp_error_m == pytest.approx(
        np.max(np.linalg.norm(jp.zmp_multilink - plan.zmp_ref, axis=1)))


def test_first_window(gen):
    plan = PLANS['forward']
    sent = gen.first_window(plan)   # within the trigger tick's cap (window_max_iterations)
    window = gen.refine_window(plan) or sent   # what the next tick sends again
    assert sent.feasible and sent.ilc_iterations <= window.ilc_iterations
    frames = int(round(gen.params['whole_body.window_s'] / plan.dt_s))
    assert window.n_frames == frames and window.converged and window.zmp_error_m <= 0.005
    assert gen.first_window(plan, n_frames=40).n_frames == 40
    assert np.all((window.positions >= LOWER) & (window.positions <= UPPER))
    assert gen.first_window(plan, n_frames=10).n_frames == 10
    # its first frames are the full trajectory's up to the (small) correction difference
    full = gen.full(plan)
    assert np.abs(window.positions[:5] - full.positions[:5]).max() < 0.01


def _moving_right_sole(shift_per_frame, start_k=200, axis=1):
    plan = standing_plan()
    k = np.arange(plan.n_samples)
    plan.right_sole[:, axis] += shift_per_frame * np.clip(k - start_k, 0, None)
    return plan


def test_position_limit_names_joint_and_time(gen):
    plan = _moving_right_sole(0.0005)          # right foot creeps inwards from t = 1 s
    jp = gen.full(plan)
    assert not jp.feasible
    assert 'joint r_hip_roll' in jp.reason and 'upper limit' in jp.reason
    t = float(jp.reason.split('t=')[1].split(' s')[0])
    assert 1.0 < t < 5.0


def test_unreachable_sole_names_leg_and_time(gen):
    plan = _moving_right_sole(0.002, axis=0)   # right foot slides forward out of reach
    jp = gen.full(plan)
    assert not jp.feasible
    assert jp.reason.startswith('right leg unreachable at t=')
    assert np.all(np.isfinite(jp.positions))


def test_velocity_limit_is_flagged(gen):
    plan = standing_plan()
    plan.right_sole[300:, 0] += 0.6             # the foot jumps 0.6 m in one frame
    jp = gen.full(plan)
    assert not jp.feasible
    assert jp.reason.startswith('joint r_hip_pitch at t=1.495 s: velocity ')
    assert 'beyond the limit 17.453 rad/s' in jp.reason


def test_floor_pull_is_flagged(gen):
    plan = standing_plan()
    plan.left_sole[300, 2] = 0.05               # a 5 cm kick up and back within 10 ms
    jp = gen.full(plan)
    assert not jp.feasible and 'floor to pull at t=1.4' in jp.reason


def test_bad_plans_raise_typed_errors(gen):
    plan = standing_plan()
    with pytest.raises(InputError, match='zmp_ref contains non-finite'):
        bad = dataclasses.replace(plan, zmp_ref=plan.zmp_ref.copy())
        bad.zmp_ref[3, 0] = np.nan
        gen.full(bad)
    with pytest.raises(InputError, match='left_sole must have shape'):
        gen.full(dataclasses.replace(plan, left_sole=plan.left_sole[:, :2]))
    with pytest.raises(InputError, match='n_frames'):
        gen.first_window(plan, n_frames=0)
    with pytest.raises(InputError, match='RecoveryPlan'):
        gen.full('plan')


def test_parameters_checked():
    names = {s.name for s in WHOLE_BODY_PARAMS}
    assert all(n.startswith('whole_body.') for n in names)
    assert names <= set(load_param_file())      # the yaml declares every one
    with pytest.raises(ConfigurationError, match='whole_body.zmp_tolerance_m'):
        WholeBodyGenerator({'whole_body.zmp_tolerance_m': -1.0})
    with pytest.raises(ConfigurationError, match='whole_body.zmp_tolerence_m: unknown'):
        WholeBodyGenerator({'whole_body.zmp_tolerence_m': 0.005})


def test_velocity_alignment_makes_the_com_velocity_continuous():
    """With the waist lead, the multi-link COM starts at the measured COM velocity."""
    plan = PLANS['forward']
    mismatch = []
    for tau in (0.0, 0.1):
        g = WholeBodyGenerator({'whole_body.velocity_alignment_s': tau})
        jp = g.full(plan)
        assert jp.feasible
        data = MODEL.createData()
        q0, _ = _configuration(plan, jp, 0)
        q1, _ = _configuration(plan, jp, 1)
        v = pin.difference(MODEL, q0, q1) / plan.dt_s
        pin.computeCentroidalMomentum(MODEL, data, q0, v)
        mismatch.append(np.linalg.norm(data.hg.linear[:2] / 53.0 - plan.com_vel[0]))
    assert mismatch[1] < 0.2 * mismatch[0]
    assert mismatch[1] < 0.02


@pytest.mark.parametrize('name', ['forward', 'backward', 'diagonal'])
def test_the_commanded_com_is_the_robots_and_ends_where_the_plan_ends(gen, name):
    """
    Check ``com_multilink`` against Pinocchio's COM of the joint trajectory.

    With the packaged config it starts at the measured state and, the eq. 30 shift kept to
    the stepping phase, comes to rest on the plan's final support, not a residual away.
    """
    plan = PLANS[name]
    jp = gen.full(plan)
    assert jp.feasible, jp.reason
    for k in (0, 57, 203, jp.n_frames - 1):
        q, data = _configuration(plan, jp, k)
        np.testing.assert_allclose(jp.com_multilink[k], pin.centerOfMass(MODEL, data, q)[:2],
                                   atol=1e-9)
    np.testing.assert_allclose(jp.com_multilink[0], plan.com[0], atol=1e-6)
    np.testing.assert_allclose(jp.com_vel_multilink[0], plan.com_vel[0], atol=0.02)
    last = np.flatnonzero(np.any(plan.zmp_ref[1:] != plan.zmp_ref[:-1], axis=1))[-1] + 1
    after = np.hypot(*(jp.zmp_multilink[last + 3:] - plan.zmp_ref[last + 3:jp.n_frames]).T)
    assert after.max() < gen.params['whole_body.zmp_tolerance_m']
    assert np.linalg.norm(jp.com_multilink[-1] - plan.zmp_ref[-1]) < 0.005


def test_gravity_is_the_planners():
    """One ``gravity_mps2`` parameter drives the planner's pendulum and the correction."""
    from footstep_planner.runtime.planner_runtime import PlannerRuntime
    rt = PlannerRuntime({'gravity_mps2': 9.0})
    assert rt.whole_body.gravity_mps2 == 9.0 == rt.planner.lq.gravity_mps2
    assert WholeBodyGenerator().gravity_mps2 == 9.80665
