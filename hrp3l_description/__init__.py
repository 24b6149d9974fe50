# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
HRP3L-JSK robot description: the URDF and a small API around it (paper Table II).

The robot is a legs-only biped: a waist (``base_link``, carrying ``imu_link``) and two
6-joint legs (hip yaw, hip roll, hip pitch, knee pitch, ankle pitch, ankle roll), a 6-axis
force-sensor frame at each ankle (``lfsensor``, ``rfsensor``) and REP-120 sole frames
(``l_sole``, ``r_sole``: x forward, z up, origin on the sole surface below the ankle).
Figures taken from the paper and figures assumed are listed in README.md beside this file.

All lengths in m, masses in kg, angles in rad. Pinocchio order of the configuration of
``load_model()``: ``[x, y, z, qx, qy, qz, qw]`` of the free-flyer waist, then the 12 joints
in ``JOINT_NAMES`` order (left leg, then right leg).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

URDF_FILE = 'hrp3l_jsk.urdf'
_PACKAGE_URDF = Path(__file__).resolve().parent / 'urdf' / URDF_FILE

# --- from the paper (Table II, section V)
TOTAL_MASS_KG = 53.0
N_JOINTS = 12
THIGH_LENGTH_M = 0.3            # "link length 0.3 m": hip pitch axis to knee axis
SHANK_LENGTH_M = 0.3            # knee axis to ankle pitch axis
NOMINAL_COM_HEIGHT_M = 0.62     # COM above the floor in the nominal standing posture
VELOCITY_LIMIT_RADPS = 17.453   # 1000 deg/s
EFFORT_LIMIT_NM = 300.0

# --- our assumptions (README.md)
ANKLE_HEIGHT_M = 0.08           # ankle axes above the sole surface
HIP_OFFSET_Y_M = 0.09           # hip joint centre from the waist origin, sideways
HIP_OFFSET_Z_M = -0.09          # hip joint centre from the waist origin, vertically
FORCE_SENSOR_OFFSET_Z_M = -0.035  # force-sensor frame below the ankle axes
FOOT_LENGTH_M = 0.22
FOOT_WIDTH_M = 0.12
FOOT_CENTER_X_M = 0.02          # sole rectangle centre ahead of the ankle
STANDING_HIP_PITCH_RAD = -0.75
STANDING_KNEE_PITCH_RAD = 1.50
STANDING_ANKLE_PITCH_RAD = -0.75

LEG_JOINTS = ('hip_yaw', 'hip_roll', 'hip_pitch', 'knee_pitch', 'ankle_pitch', 'ankle_roll')
LEFT_LEG_JOINTS = tuple(f'l_{j}' for j in LEG_JOINTS)
RIGHT_LEG_JOINTS = tuple(f'r_{j}' for j in LEG_JOINTS)
JOINT_NAMES = LEFT_LEG_JOINTS + RIGHT_LEG_JOINTS
BASE_LINK = 'base_link'
IMU_FRAME = 'imu_link'
SOLE_FRAMES = ('l_sole', 'r_sole')
FORCE_SENSOR_FRAMES = ('lfsensor', 'rfsensor')


def urdf_path() -> Path:
    """
    Return the path of ``hrp3l_jsk.urdf``.

    Beside this module (source tree, or package data of an install), else
    ``share/footstep_planner/urdf/`` of an ament install.

    Raises:
        FileNotFoundError: in neither place; the message names every place looked at.

    """
    if _PACKAGE_URDF.exists():
        return _PACKAGE_URDF
    looked = [str(_PACKAGE_URDF)]
    try:  # an ament install keeps a copy under the package's share folder
        from ament_index_python.packages import get_package_share_directory
        installed = Path(get_package_share_directory('footstep_planner')) / 'urdf' / URDF_FILE
        looked.append(str(installed))
        if installed.exists():
            return installed
    except Exception:  # no ament index here, or the package is not installed in it
        looked.append('the ament index (not set, or footstep_planner not in it)')
    raise FileNotFoundError(f"{URDF_FILE} not found; looked in: {', '.join(looked)}")


def load_model():
    """Build a fresh ``pinocchio.Model`` of the robot with a free-flyer root at ``base_link``."""
    import pinocchio as pin
    return pin.buildModelFromUrdf(str(urdf_path()), pin.JointModelFreeFlyer())


def standing_leg_angles() -> np.ndarray:
    """
    Return the 12 joint angles (rad, ``JOINT_NAMES`` order) of the nominal standing posture.

    Knees well bent (hip about 0.1 m below the COM, room for long recovery steps), shank and
    thigh symmetric so the ankle is straight below the hip.
    """
    leg = np.array([0.0, 0.0, STANDING_HIP_PITCH_RAD, STANDING_KNEE_PITCH_RAD,
                    STANDING_ANKLE_PITCH_RAD, 0.0])
    return np.concatenate([leg, leg])


def standing_waist_height_m() -> float:
    """Return the waist (base_link origin) height above the floor (m) in the standing posture."""
    vertical = (THIGH_LENGTH_M * np.cos(STANDING_HIP_PITCH_RAD)
                + SHANK_LENGTH_M * np.cos(STANDING_HIP_PITCH_RAD + STANDING_KNEE_PITCH_RAD))
    return float(vertical + ANKLE_HEIGHT_M - HIP_OFFSET_Z_M)


def standing_configuration() -> np.ndarray:
    """
    Return the nominal standing configuration (19,) in Pinocchio order.

    Waist upright at ``standing_waist_height_m()`` (m) above the world origin, soles flat on
    z = 0 at y = +-HIP_OFFSET_Y_M, COM at ``NOMINAL_COM_HEIGHT_M`` straight above the origin.
    """
    q = np.zeros(7 + N_JOINTS)
    q[2] = standing_waist_height_m()
    q[6] = 1.0
    q[7:] = standing_leg_angles()
    return q


def joint_limits(model=None):
    """
    Return the joint limits read from the URDF through Pinocchio.

    Args:
        model: a model of :func:`load_model` (default: a fresh one).

    Returns:
        ``(lower, upper, velocity)`` arrays (12,) in rad and rad/s, ``JOINT_NAMES`` order.

    """
    model = model if model is not None else load_model()
    lower = np.empty(N_JOINTS)
    upper = np.empty(N_JOINTS)
    velocity = np.empty(N_JOINTS)
    for i, name in enumerate(JOINT_NAMES):
        jid = model.getJointId(name)
        iq, iv = model.joints[jid].idx_q, model.joints[jid].idx_v
        lower[i] = model.lowerPositionLimit[iq]
        upper[i] = model.upperPositionLimit[iq]
        velocity[i] = model.velocityLimit[iv]
    return lower, upper, velocity


__all__ = [
    'ANKLE_HEIGHT_M', 'BASE_LINK', 'EFFORT_LIMIT_NM', 'FOOT_CENTER_X_M', 'FOOT_LENGTH_M',
    'FOOT_WIDTH_M', 'FORCE_SENSOR_FRAMES', 'FORCE_SENSOR_OFFSET_Z_M', 'HIP_OFFSET_Y_M',
    'HIP_OFFSET_Z_M', 'IMU_FRAME', 'JOINT_NAMES', 'LEFT_LEG_JOINTS', 'LEG_JOINTS', 'N_JOINTS',
    'NOMINAL_COM_HEIGHT_M', 'RIGHT_LEG_JOINTS', 'SHANK_LENGTH_M', 'SOLE_FRAMES', 'THIGH_LENGTH_M',
    'TOTAL_MASS_KG', 'URDF_FILE', 'VELOCITY_LIMIT_RADPS', 'joint_limits', 'load_model',
    'standing_configuration', 'standing_leg_angles', 'standing_waist_height_m', 'urdf_path',
]
