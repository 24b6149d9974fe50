# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The truth judge (sim/truth_judge): its kinematics against MuJoCo's, and its verdicts.

The judge sees only the waist's truth (through the sim/ground_truth adapter) and the
encoders; MuJoCo's own COM (``subtree_com``) and its placement of the URDF's visual boxes
are the independent references.
"""
import math

from footstep_planner.sim import truth_judge as tj
from footstep_planner.types import BaseTruth
import hrp3l_description as hrp
import numpy as np
import pytest

DT_S = 0.001


def _run(model, seconds, push=None, every=4):
    """Return (driver, TruthSeries, [MuJoCo's COM, COM velocity per sample])."""
    from footstep_planner.bridge.drivers.mujoco.driver import MujocoDriver
    d = MujocoDriver(model=model)
    d.enable()
    q = hrp.standing_leg_angles()
    series, reference = tj.TruthSeries(), []
    for k in range(int(round(seconds / DT_S))):
        if push is not None and k == 100:
            d.apply_push(push, 0.1)
        d.write_positions(q)
        d.step(DT_S)
        if k % every == 0:
            series.add_driver_truth(d, d.time_s)
            truth = d.ground_truth()
            reference.append((truth.com.copy(), truth.com_velocity.copy()))
    return d, series, reference


@pytest.fixture(scope='module')
def standing(model):
    return _run(model, 1.0)


@pytest.fixture(scope='module')
def kinematics(model):
    return tj.TruthKinematics(model)


def test_the_true_com_from_the_waist_and_the_encoders_is_mujocos(standing, kinematics):
    _, series, reference = standing
    curves = tj.truth_curves(series, kinematics)
    for k, (com, vel) in enumerate(reference):
        np.testing.assert_allclose(curves['com'][k], com, atol=1e-9)
        np.testing.assert_allclose(curves['com_velocity'][k], vel, atol=1e-6)


def test_the_boxes_are_where_mujoco_draws_them(model, kinematics):
    """The lowest non-foot box corner against MuJoCo's visual geoms, in a random pose."""
    from footstep_planner.bridge.drivers.mujoco.model import joint_qpos_addresses
    from footstep_planner.sim.truth_frames import render_model
    import mujoco
    m = render_model()
    data = mujoco.MjData(m)
    rng = np.random.default_rng(3)
    lower, upper, _ = hrp.joint_limits(model)
    for _ in range(5):
        quat = rng.normal(size=4)
        quat /= np.linalg.norm(quat)
        joints = rng.uniform(lower, upper)
        series = tj.TruthSeries()
        series.add(BaseTruth(0.0, np.array([0.1, -0.2, 0.7]), quat, np.zeros(3), np.zeros(3)),
                   0.0, joints, np.zeros(12))
        got = kinematics.evaluate(series, 0)
        data.qpos[0:3] = (0.1, -0.2, 0.7)
        data.qpos[3:7] = (quat[3], quat[0], quat[1], quat[2])
        data.qpos[joint_qpos_addresses(m)] = joints
        mujoco.mj_forward(m, data)
        lowest = math.inf
        signs = np.array([[a, b, c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)])
        for g in range(m.ngeom):
            body = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, m.geom_bodyid[g])
            if m.geom_type[g] != mujoco.mjtGeom.mjGEOM_BOX or body in tj.FOOT_LINKS:
                continue
            corners = (signs * m.geom_size[g]) @ data.geom_xmat[g].reshape(3, 3).T
            lowest = min(lowest, float(np.min(corners[:, 2] + data.geom_xpos[g][2])))
        assert got['lowest_z'] == pytest.approx(lowest, abs=1e-9)


def test_standing_still_is_recovered(standing, kinematics):
    _, series, _ = standing
    verdict = tj.judge(tj.truth_curves(series, kinematics), last_push_s=-5.0)
    assert verdict['recovered'], verdict
    fig = verdict['figures']
    assert fig['final_support'] == ['left', 'right']
    assert 0.55 < fig['min_base_height_m'] < 0.65 and fig['max_tilt_deg'] < 1.0
    assert fig['final_com_distance_m'] < 0.01 and fig['rate_hz'] == pytest.approx(250.0)
    assert fig['lowest_non_sole_z_m'] > 0.02


def test_a_run_too_short_after_the_push_is_not_judged_recovered(standing, kinematics):
    _, series, _ = standing
    verdict = tj.judge(tj.truth_curves(series, kinematics), last_push_s=0.5)
    assert not verdict['recovered'] and verdict['criteria']['upright']
    assert not verdict['criteria']['at_rest'] and 'ends' in verdict['reasons'][0]


def test_a_fall_is_judged_a_fall(model, kinematics):
    """600 N forward on the held posture topples it (doc/design/mujoco.md: 325 N and more)."""
    d, series, _ = _run(model, 3.0, push=[600.0, 0.0, 0.0])
    verdict = tj.judge(tj.truth_curves(series, kinematics), last_push_s=0.1)
    assert not verdict['recovered'] and not verdict['criteria']['upright']
    assert verdict['figures']['fell_at_s'] is not None and 'fell at' in verdict['reasons'][0]


def test_a_leg_through_the_floor_is_not_only_the_soles(kinematics):
    """The waist upright and high enough, one leg stretched down through the floor."""
    series = tj.TruthSeries()
    joints = np.zeros(12)   # straight legs: the soles 0.77 m below the waist
    for k in range(10):
        series.add(BaseTruth(k * 0.01, np.array([0.0, 0.0, 0.6]), np.array([0, 0, 0, 1.0]),
                             np.zeros(3), np.zeros(3)), k * 0.01, joints, np.zeros(12))
    verdict = tj.judge(tj.truth_curves(series, kinematics), last_push_s=0.0)
    assert verdict['criteria']['upright'] and not verdict['criteria']['only_soles']
    assert verdict['figures']['lowest_non_sole_link'].endswith(('shank_link', 'ankle_pitch_link'))
