# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The swing foot placed in the world relative to the stance sole (stabilizer/swing.py)."""

import math

from footstep_planner.bridge.drivers.stabilizer import Stabilizer, StabilizerParams
from footstep_planner.bridge.drivers.stabilizer.swing import commanded_heights
import hrp3l_description as hrp
import numpy as np


class _Sample:
    def __init__(self, **kw):
        self.__dict__.update(kw)


def _lifted_left(lift_rad: float = 0.3) -> np.ndarray:
    """Return the standing joints with the left knee bent further: the left sole lifted."""
    q = hrp.standing_leg_angles().copy()
    q[2] -= lift_rad           # hip pitch
    q[3] += 2.0 * lift_rad     # knee
    q[4] -= lift_rad           # ankle pitch: the sole stays parallel
    return q


def _rot_y(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _frames(model, joints, base_p, base_r) -> list:
    """Return the sole frames' (position, rotation) in the world for a waist pose."""
    import pinocchio as pin
    data = model.createData()
    q = hrp.standing_configuration()
    q[:3] = base_p
    q[3:7] = pin.Quaternion(base_r).coeffs()
    q[7:] = joints
    pin.framesForwardKinematics(model, data, q)
    out = []
    for f in hrp.SOLE_FRAMES:
        m = data.oMf[model.getFrameId(f)]
        out.append((m.translation.copy(), m.rotation.copy()))
    return out


def _tilted_stance(model, joints, pitch_rad: float):
    """
    Return an estimator stand-in: the right sole flat under the upright waist, the waist pitched.

    As when the stance ankle gives (servo sag, compliance) and the waist leans over a flat
    stance foot: the joints' view of the swing sole turns with the waist.
    """
    base_p = np.zeros(3)
    right = _frames(model, joints, base_p, np.eye(3))[1][0]
    base_p[2] = -right[2]
    return _Sample(sole_position=[np.zeros(3), np.array([right[0], right[1], 0.0])],
                   sole_yaw=[0.0, 0.0], base_position=base_p, base_rotation=_rot_y(pitch_rad),
                   com=np.array([0.0, 0.0, 0.6]), com_velocity=np.zeros(3))


def test_commanded_heights_name_the_lifted_sole(model):
    stab = Stabilizer(StabilizerParams(), model)
    stab.reference.update(_lifted_left(), 1e-3)
    left, right = commanded_heights(stab.reference.sole_rel)
    assert left > 0.05 and abs(right + left) < 0.02


def test_a_tilted_waist_swings_the_foot_where_the_plan_has_it_relative_to_the_stance(model):
    stab = Stabilizer(StabilizerParams(swing_blend_s=0.0, gravity_gain=0.0), model)
    q = _lifted_left()
    stab.reference.update(q, 1e-3)
    ps, rs = stab.reference.sole_rel[1]
    pl, rl = stab.reference.sole_rel[0]
    planned = rs.T @ (pl - ps)  # the left sole seen from the right one, as commanded
    pitch = math.radians(6.0)
    est = _tilted_stance(model, q, pitch)
    stab.swing.update(stab.reference.sole_rel, est, [False, True], 1e-3)
    assert stab.swing.weight[0] == 1.0 and stab.swing.weight[1] == 0.0
    out = q + stab._leg_corrections(est)
    lifted_before = _frames(model, q, est.base_position, est.base_rotation)[0]
    lifted_after = _frames(model, out, est.base_position, est.base_rotation)[0]
    want = est.sole_position[1] + planned
    # without the placement the tilted waist swings the foot 6 deg about the hip: centimetres
    assert np.linalg.norm(lifted_before[0] - want) > 0.02
    np.testing.assert_allclose(lifted_after[0], want, atol=1e-6)
    np.testing.assert_allclose(lifted_after[1], np.eye(3), atol=1e-6)   # flat on the floor
    # the stance leg is the stabiliser's alone
    np.testing.assert_allclose(out[6:], q[6:], atol=1e-9)


def test_the_placement_fades_out_once_the_foot_is_loaded(model):
    stab = Stabilizer(StabilizerParams(swing_blend_s=0.0, landing_release_s=0.1), model)
    q = _lifted_left()
    stab.reference.update(q, 1e-3)
    est = _tilted_stance(model, q, math.radians(6.0))
    stab.swing.update(stab.reference.sole_rel, est, [False, True], 1e-3)
    weights = []
    for _ in range(120):
        stab.swing.update(stab.reference.sole_rel, est, [True, True], 1e-3)
        weights.append(stab.swing.weight[0])
    assert 0.4 < weights[49] < 0.6 and weights[-1] == 0.0
    assert all(a >= b for a, b in zip(weights, weights[1:]))
