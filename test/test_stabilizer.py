# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The whole stabiliser without a simulator: what it adds to the commanded joints, and why."""

from footstep_planner.bridge.drivers.stabilizer import Stabilizer, StabilizerParams
from footstep_planner.bridge.drivers.stabilizer.gravity import SagFeedForward
import hrp3l_description as hrp
import numpy as np
import pytest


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
