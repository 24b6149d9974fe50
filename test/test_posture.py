# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Per-frame posture: waist from the COM, both legs by IK, COM alignment by Newton steps."""
from footstep_planner.whole_body.kinematics import RobotKinematics
from footstep_planner.whole_body.leg_ik import IK_OK, IK_TOO_FAR
from footstep_planner.whole_body.posture import BodyModel, leg_parameters, pose_frames
import hrp3l_description as hrp
import numpy as np
import pinocchio as pin
import pytest

MODEL = hrp.load_model()
KIN = RobotKinematics(MODEL)


def _trajectory(n, left, right, z=None):
    eye = np.tile(np.eye(3), (n, 1, 1))
    z = np.full(n, hrp.standing_waist_height_m()) if z is None else z
    return (z, eye, np.tile(left, (n, 1)), eye, np.tile(right, (n, 1)), eye, np.ones(n))


def _run(com, offset, traj, passes, gain=1.37):
    n = com.shape[1]
    base_p, q = np.zeros((n, 3)), np.zeros((n, 12))
    status = np.zeros((n, 2), dtype=np.int64)
    body = BodyModel(KIN.arrays, KIN.scratch(), leg_parameters(), passes, gain)
    fails = pose_frames(0, n, com, offset, traj, body, passes, base_p, q, status)
    return fails, base_p, q, status


def test_standing_com_gives_the_standing_posture():
    y = hrp.HIP_OFFSET_Y_M
    traj = _trajectory(1, [0.0, y, 0.0], [0.0, -y, 0.0])
    fails, base_p, q, status = _run(np.zeros((2, 1)), np.zeros((2, 1)), traj, 0)
    assert fails == 0 and np.all(status == IK_OK)
    np.testing.assert_allclose(q[0], hrp.standing_leg_angles(), atol=1e-12)
    np.testing.assert_allclose(base_p[0], hrp.standing_configuration()[:3], atol=1e-12)


@pytest.mark.parametrize('target', [(0.04, 0.0), (-0.03, 0.05), (0.02, -0.06)])
def test_com_passes_put_the_multilink_com_on_the_target(target):
    """Newton steps on the waist offset: the Pinocchio COM of the result is on the target."""
    y = hrp.HIP_OFFSET_Y_M
    traj = _trajectory(1, [0.0, y, 0.0], [0.05, -y - 0.02, 0.0])
    com = np.array(target, dtype=float)[:, None]
    data = MODEL.createData()
    errors = []
    for passes in (0, 1, 4):
        offset = np.zeros((2, 1))
        _, base_p, q, _ = _run(com, offset, traj, passes)
        c = pin.centerOfMass(MODEL, data, np.r_[base_p[0], 0, 0, 0, 1, q[0]])
        errors.append(np.linalg.norm(c[:2] - com[:, 0]))
        np.testing.assert_allclose(base_p[0, :2], com[:, 0] + offset[:, 0], atol=1e-12)
    assert errors[2] < 1e-5 < errors[0]
    assert errors[1] < 0.2 * errors[0]


def test_unreachable_frames_are_counted():
    y = hrp.HIP_OFFSET_Y_M
    traj = _trajectory(3, [0.0, y, 0.0], [0.0, -y, 0.0], z=np.array([0.6, 2.0, 0.6]))
    fails, _, q, status = _run(np.zeros((2, 3)), np.zeros((2, 3)), traj, 2)
    assert fails == 2 and status[1].tolist() == [IK_TOO_FAR, IK_TOO_FAR]
    assert status[0].tolist() == [IK_OK, IK_OK] and np.all(np.isfinite(q))
