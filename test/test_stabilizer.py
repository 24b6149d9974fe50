# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The stabiliser's parts without a simulator: gains, entry blend, control laws, reference, IK."""
import math

from footstep_planner.bridge.drivers.stabilizer import EntryBlend
from footstep_planner.bridge.drivers.stabilizer import feedback as fb
from footstep_planner.bridge.drivers.stabilizer import param_specs, Stabilizer, StabilizerParams
from footstep_planner.bridge.drivers.stabilizer.gravity import SagFeedForward
from footstep_planner.bridge.drivers.stabilizer.params import _TABLE
from footstep_planner.bridge.drivers.stabilizer.reference import Reference
from footstep_planner.config import ConfigurationError
import hrp3l_description as hrp
import numpy as np
import pytest


@pytest.fixture(scope='module')
def model():
    return hrp.load_model()


# --- gains -----------------------------------------------------------------------------------
def test_the_named_tuple_and_the_param_specs_share_one_table():
    defaults = StabilizerParams()
    assert StabilizerParams._fields == tuple(row[0] for row in _TABLE)
    for name, default, _, low, high in _TABLE:
        assert getattr(defaults, name) == default
        assert low <= default <= high
    specs = param_specs()
    assert [s.name for s in specs] == [f'stabilizer.{row[0]}' for row in _TABLE]
    for spec in specs:
        assert spec.description.endswith('.') and spec.description.count('. ') == 0
        assert spec.validate(spec.default) == spec.default
    with pytest.raises(ConfigurationError):
        specs[0].validate(-1.0)


def test_gains_out_of_range_are_refused():
    assert StabilizerParams().checked() == StabilizerParams()
    with pytest.raises(ValueError, match='ankle_damping'):
        StabilizerParams(ankle_damping_nms_per_rad=0.0).checked()
    with pytest.raises(ValueError, match='dcm_gain'):
        StabilizerParams(dcm_gain_per_s=math.nan).checked()


# --- entry blend -----------------------------------------------------------------------------
def _ramp(t):
    return np.array([0.1 * t, -0.2 * t])


def test_a_smooth_trajectory_passes_through_unchanged():
    blend = EntryBlend(0.05)
    blend.reset(_ramp(0.0))
    for k in range(1, 200):
        t = k * 0.001
        blend.write(_ramp(t), t)
        np.testing.assert_allclose(blend.output(t), _ramp(t), atol=1e-15)
    assert blend.blends == 0


def test_a_jump_fades_out_over_the_duration_with_no_step():
    blend = EntryBlend(0.05)
    blend.reset(np.zeros(2))
    for k in range(1, 11):
        blend.write(np.zeros(2), k * 1e-3)
    t_jump = 0.011
    target = np.array([0.2, -0.1])
    blend.write(target, t_jump)
    assert blend.blends == 1
    np.testing.assert_allclose(blend.output(t_jump), 0.0, atol=1e-15)  # no step
    np.testing.assert_allclose(blend.output(t_jump + 0.025), 0.5 * target, atol=1e-12)
    np.testing.assert_allclose(blend.output(t_jump + 0.05), target, atol=1e-15)
    assert blend.blending(t_jump + 0.049) and not blend.blending(t_jump + 0.05)
    outputs = [blend.output(t_jump + k * 1e-3) for k in range(51)]
    steps = np.abs(np.diff(outputs, axis=0)).max(axis=0)
    # the half cosine's steepest step is pi/2 times the mean one
    assert np.all(steps <= np.abs(target) * math.pi / 2 / 50 * 1.01)


def test_a_jump_during_a_blend_starts_from_the_output():
    blend = EntryBlend(0.05)
    blend.reset(np.zeros(1))
    blend.write(np.ones(1), 0.001)
    before = blend.output(0.02)
    blend.write(-np.ones(1), 0.02)
    assert blend.blends == 2
    np.testing.assert_allclose(blend.output(0.02), before, atol=1e-15)
    np.testing.assert_allclose(blend.output(0.07), -1.0)


def test_without_duration_the_target_switches_at_once():
    blend = EntryBlend(0.0)
    blend.reset(np.zeros(1))
    blend.write(np.ones(1), 0.001)
    assert blend.output(0.001)[0] == 1.0 and blend.blends == 0
    with pytest.raises(ValueError):
        EntryBlend(-0.1)
    with pytest.raises(ValueError):
        EntryBlend(0.05, jump_rad=0.0)


# --- control laws ----------------------------------------------------------------------------
def test_dcm_feedback_moves_the_zmp_by_one_plus_k_over_omega_times_the_error():
    zmp = fb.desired_zmp([0.01, 0.0], [0.02, 0.0], [0.03, -0.01], 4.0, 2.0)
    np.testing.assert_allclose(zmp, [0.01 + 1.5 * 0.01, -1.5 * 0.01])
    np.testing.assert_allclose(fb.desired_zmp([0.0, 0.0], [0.1, 0.1], [0.1, 0.1], 4.0, 9.0),
                               0.0)


def test_distribution_keeps_the_zmp_and_splits_the_force_along_the_feet():
    centres = np.array([[0.02, 0.09], [0.02, -0.09]])
    for p in ([0.02, 0.0], [0.05, 0.045], [-0.01, -0.06]):
        share, cop = fb.distribute(p, centres, (True, True))
        assert share.sum() == pytest.approx(1.0)
        np.testing.assert_allclose(share @ cop, p, atol=1e-15)
    share, _ = fb.distribute([0.0, 0.09], centres, (True, True))
    np.testing.assert_allclose(share, [1.0, 0.0])
    share, cop = fb.distribute([0.05, -0.1], centres, (False, True))
    np.testing.assert_allclose(share, [0.0, 1.0])
    np.testing.assert_allclose(cop[1], [0.05, -0.1])
    share, cop = fb.distribute([0.05, -0.1], centres, (False, False))
    assert share.sum() == 0.0
    np.testing.assert_allclose(cop, centres)


def test_a_centre_of_pressure_is_clipped_into_the_sole_less_the_margin():
    clipped = fb.clip_to_sole([0.5, -0.5], 0.11, 0.06, 0.02, 0.01)
    np.testing.assert_allclose(clipped, [0.02 + 0.10, -0.05])
    np.testing.assert_allclose(fb.clip_to_sole([0.0, 0.01], 0.11, 0.06, 0.02, 0.01),
                               [0.0, 0.01])


def test_leaky_integrators_integrate_decay_and_clip():
    x = np.zeros(2)
    for _ in range(1000):
        fb.leaky_step(x, [1.0, -100.0], 1e9, 0.5, 1e-3)
    np.testing.assert_allclose(x, [0.5, -0.5])  # 1.0 integrated, clipped at 0.5
    y = np.array([1.0])
    fb.leaky_step(y, 0.0, 0.5, 10.0, 0.5)
    assert y[0] == pytest.approx(math.exp(-1.0))


def test_ankle_rates_press_the_toe_to_move_the_cop_forward():
    roll_rate, pitch_rate = fb.ankle_rates([0.03, 0.0], [0.0, 0.0], 300.0, 150.0)
    assert pitch_rate == pytest.approx(300.0 * 0.03 / 150.0) and roll_rate == 0.0
    roll_rate, pitch_rate = fb.ankle_rates([0.0, 0.02], [0.0, 0.0], 300.0, 150.0)
    assert roll_rate == pytest.approx(-300.0 * 0.02 / 150.0) and pitch_rate == 0.0
    assert np.all(fb.ankle_rates([0.1, 0.1], [0.0, 0.0], -5.0, 150.0) == 0.0)


# --- reference -------------------------------------------------------------------------------
def test_reference_at_rest_puts_the_zmp_and_dcm_under_the_com(model):
    ref = Reference(model, 0.0)
    q = hrp.standing_leg_angles()
    for _ in range(5):
        ref.update(q, 1e-3)
    for i in range(2):
        np.testing.assert_allclose(ref.zmp[i], ref.com_from_sole[i, :2], atol=1e-12)
        np.testing.assert_allclose(ref.dcm()[i], ref.com_from_sole[i, :2], atol=1e-12)
        np.testing.assert_allclose(ref.waist_tilt(i), 0.0, atol=1e-12)
    # standing: the COM sits over the sole frames' middle, the nominal height up
    assert abs(ref.com_from_sole[0, 0]) < 0.01 and ref.com_from_sole[0, 1] == \
        pytest.approx(-hrp.HIP_OFFSET_Y_M, abs=0.01)
    assert ref.com_from_sole[0, 2] == pytest.approx(hrp.NOMINAL_COM_HEIGHT_M, abs=0.01)


def test_reference_of_a_steady_sway_has_its_dcm_ahead_by_v_over_omega(model):
    ref = Reference(model, 0.0)
    q0 = hrp.standing_leg_angles()
    dt, rate = 1e-3, 0.2          # hip and ankle rolls turning at 0.2 rad/s, opposite
    for k in range(20):
        q = q0.copy()
        for leg in (0, 6):
            q[leg + 1] += rate * k * dt
            q[leg + 5] -= rate * k * dt
        ref.update(q, dt)
    v = ref.velocity[0]
    assert abs(v[1]) > 0.05
    np.testing.assert_allclose(ref.dcm()[0], ref.com_from_sole[0, :2] + v[:2] / ref.omega[0])


# --- the whole stabiliser --------------------------------------------------------------------
class _Sample:
    def __init__(self, **kw):
        self.__dict__.update(kw)


def _standing_inputs(stab):
    """Return sensor samples and an estimator stand-in of the robot standing at rest."""
    weight = stab.sag.weight_n
    wrench = _Sample(force=np.array([0.0, 0.0, 0.5 * weight]), torque=np.zeros(3))
    ref = stab.reference
    ref.update(hrp.standing_leg_angles(), 1e-3)
    com_rel = ref.com_rel
    soles = [p for p, _ in ref.sole_rel]
    est = _Sample(sole_position=[s - com_rel for s in soles], sole_yaw=[0.0, 0.0],
                  com=np.zeros(3), com_velocity=np.zeros(3), base_rotation=np.eye(3))
    est.com[2] = -soles[0][2] + com_rel[2]
    imu = _Sample(orientation_xyzw=np.array([0.0, 0.0, 0.0, 1.0]))
    return (wrench, wrench), imu, est


def test_with_nothing_to_correct_only_the_sag_feed_forward_is_added(model):
    stab = Stabilizer(StabilizerParams(gravity_gain=0.0), model)
    wrenches, imu, est = _standing_inputs(stab)
    stab.reset()
    q = hrp.standing_leg_angles()
    out = stab.update(q, wrenches, imu, est, 1e-3)
    np.testing.assert_allclose(out, q, atol=1e-6)
    assert stab.ik_failures == 0


def test_a_waist_shift_moves_the_waist_over_the_soles_by_that_much(model):
    import pinocchio as pin
    stab = Stabilizer(StabilizerParams(), model)
    wrenches, imu, est = _standing_inputs(stab)
    stab.reset()
    stab.waist_shift_m[:] = (0.02, -0.01)
    q = hrp.standing_leg_angles()
    out = q + stab._leg_corrections(est)
    data = model.createData()
    frames = []
    for angles in (q, out):
        cfg = hrp.standing_configuration()
        cfg[:3], cfg[3:7] = 0.0, (0.0, 0.0, 0.0, 1.0)
        cfg[7:] = angles
        pin.framesForwardKinematics(model, data, cfg)
        frames.append([data.oMf[model.getFrameId(f)].copy() for f in hrp.SOLE_FRAMES])
    for before, after in zip(*frames):
        # the soles move by minus the shift in the waist's frame, and stay flat
        np.testing.assert_allclose(after.translation - before.translation, [-0.02, 0.01, 0.0],
                                   atol=1e-9)
        np.testing.assert_allclose(after.rotation, before.rotation, atol=1e-9)


def test_the_sag_feed_forward_bends_the_loaded_knees_further(model):
    sag = SagFeedForward(model, 6000.0, 1.0, 0.0)
    q = hrp.standing_leg_angles()
    both = sag.update(q, (0.0, 0.0, 0.0, 1.0), (0.5, 0.5), np.zeros((2, 2)), 1e-3).copy()
    left_only = sag.update(q, (0.0, 0.0, 0.0, 1.0), (1.0, 0.0), np.zeros((2, 2)), 1e-3)
    knee = hrp.JOINT_NAMES.index('l_knee_pitch')
    # the weight bends the knee: the servo must be asked for less bend than it holds
    assert both[knee] < 0.0 and both[knee] == pytest.approx(both[knee + 6])
    assert left_only[knee] == pytest.approx(2.0 * both[knee], rel=0.1)
    # the hanging leg only carries its own shank and foot, the other way
    assert 0.0 < left_only[knee + 6] < 0.25 * abs(both[knee])
