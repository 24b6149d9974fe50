# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Closed-form leg IK: round trips against Pinocchio forward kinematics, unreachable flagged."""
from footstep_planner.exceptions import InfeasibleTargetError
from footstep_planner.whole_body.leg_ik import IK_OK, IK_TOO_CLOSE, IK_TOO_FAR, LegIK
import hrp3l_description as hrp
from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pinocchio as pin
import pytest

MODEL = hrp.load_model()
DATA = MODEL.createData()
LOWER, UPPER, _ = hrp.joint_limits(MODEL)
SOLES = {'left': MODEL.getFrameId('l_sole'), 'right': MODEL.getFrameId('r_sole')}
COLS = {'left': slice(0, 6), 'right': slice(6, 12)}


def _random_configurations(n, seed):
    """Random waist poses and joint angles inside the URDF ranges."""
    rng = np.random.default_rng(seed)
    qs = np.empty((n, 19))
    for i in range(n):
        quat = pin.Quaternion(rng.normal(size=4)).normalized()
        qs[i, :3] = rng.uniform(-1.0, 1.0, 3)
        qs[i, 3:7] = quat.coeffs()
        qs[i, 7:] = rng.uniform(LOWER, UPPER)
    return qs


def _fk(qs, side):
    pos, rot = [], []
    for q in qs:
        pin.framesForwardKinematics(MODEL, DATA, q)
        pose = DATA.oMf[SOLES[side]]
        pos.append(pose.translation.copy())
        rot.append(pose.rotation.copy())
    return np.array(pos), np.array(rot)


def _waist(qs):
    return qs[:, :3], np.array([pin.Quaternion(q[3:7]).matrix() for q in qs])


@pytest.mark.parametrize('side', ['left', 'right'])
def test_round_trip_thousands_of_random_poses(side):
    qs = _random_configurations(3000, seed=1 if side == 'left' else 2)
    wp, wr = _waist(qs)
    sp, sr = _fk(qs, side)
    angles, status = LegIK(side).solve(wp, wr, sp, sr)
    assert np.all(status == IK_OK)
    # the solution is unique in the joint ranges: the same angles come back
    np.testing.assert_allclose(angles, qs[:, 7:][:, COLS[side]], atol=1e-9, rtol=0)
    # and they put the sole exactly on the target (Pinocchio FK of the IK answer)
    q2 = qs.copy()
    q2[:, 7:][:, COLS[side]] = angles
    sp2, sr2 = _fk(q2, side)
    np.testing.assert_allclose(sp2, sp, atol=1e-9, rtol=0)
    rot_err = [np.linalg.norm(pin.log3(a.T @ b)) for a, b in zip(sr2, sr)]
    assert max(rot_err) < 1e-9


@settings(max_examples=200, deadline=None)
@given(knee=st.floats(0.0, 2.6), yaw=st.floats(-0.78, 0.78), roll=st.floats(-0.43, 0.43),
       pitch=st.floats(-2.1, 0.69), a_pitch=st.floats(-1.3, 0.78), a_roll=st.floats(-0.6, 0.6))
def test_round_trip_property_including_straight_knee(knee, yaw, roll, pitch, a_pitch, a_roll):
    q = hrp.standing_configuration()
    q[7:13] = [yaw, roll, pitch, knee, a_pitch, a_roll]
    sp, sr = _fk(q[None], 'left')
    angles, status = LegIK('left').solve(q[:3], np.eye(3), sp[0], sr[0])
    assert status[0] == IK_OK and np.all(np.isfinite(angles))
    q2 = q.copy()
    q2[7:13] = angles[0]
    sp2, sr2 = _fk(q2[None], 'left')
    np.testing.assert_allclose(sp2, sp, atol=1e-9, rtol=0)
    assert np.linalg.norm(pin.log3(sr2[0].T @ sr[0])) < 1e-9


def test_unreachable_target_is_flagged_not_nan():
    q = hrp.standing_configuration()
    sole = np.array([0.0, hrp.HIP_OFFSET_Y_M, -0.3])  # 0.3 m below the floor: too far
    with pytest.raises(InfeasibleTargetError, match='frame 0.*beyond full leg extension'):
        LegIK('left').solve(q[:3], np.eye(3), sole, np.eye(3))
    angles, status = LegIK('left').solve(np.tile(q[:3], (3, 1)), np.eye(3)[None].repeat(3, 0),
                                         np.array([[0.0, 0.09, 0.0], sole, [0.0, 0.09, 0.0]]),
                                         np.eye(3)[None].repeat(3, 0), raise_on_unreachable=False)
    assert status.tolist() == [IK_OK, IK_TOO_FAR, IK_OK]
    assert np.all(np.isfinite(angles))
    assert angles[1, 3] == pytest.approx(0.0)  # the nearest pose: knee straight


def test_target_on_the_ankle_centre_is_flagged():
    hip = np.array([0.0, hrp.HIP_OFFSET_Y_M, hrp.HIP_OFFSET_Z_M])
    sole = hip - np.array([0.0, 0.0, hrp.ANKLE_HEIGHT_M])  # ankle centre on the hip centre
    angles, status = LegIK('left').solve(np.zeros(3), np.eye(3), sole, np.eye(3),
                                         raise_on_unreachable=False)
    assert status[0] == IK_TOO_CLOSE and np.all(np.isfinite(angles))


@pytest.mark.parametrize('bad, match', [
    ({'waist_pos': [np.nan, 0, 0]}, 'waist_pos contains non-finite'),
    ({'sole_rot': np.eye(2)}, 'sole_rot must have shape'),
])
def test_bad_input_is_a_clear_error(bad, match):
    args = {'waist_pos': np.zeros(3), 'waist_rot': np.eye(3), 'sole_pos': [0, 0.09, -0.5],
            'sole_rot': np.eye(3)}
    args.update(bad)
    with pytest.raises(ValueError, match=match):
        LegIK('left').solve(**args)


def test_frame_count_mismatch_and_side_checked():
    with pytest.raises(ValueError, match='frame counts differ'):
        LegIK('right').solve(np.zeros((2, 3)), np.eye(3), np.zeros((2, 3)),
                             np.eye(3)[None].repeat(2, 0))
    with pytest.raises(ValueError, match='side'):
        LegIK('middle')
