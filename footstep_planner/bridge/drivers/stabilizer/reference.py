# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The commanded COM, DCM and ZMP, read off the commanded joint positions.

The planner sends joint trajectories only; what it meant for the COM follows from them by
forward kinematics (``hrp3l_description.load_model()``, Pinocchio). Everything is kept
relative to each sole, in the sole's frame, so that placing a sole where the estimator
says it is places the reference there too, and a foot that lands off its plan moves the
reference with it. Per sole ``i`` and control period:

1. ``r_i``: the commanded COM seen from sole ``i`` (m, sole frame), by forward kinematics
   with the waist at the origin;
2. its rate and acceleration by finite differences over the period;
3. the LIPM's ZMP ``r_i - r_i''/omega^2`` with ``omega = sqrt(g / z)`` (paper eq. 1, the
   linear inverted pendulum), low-passed: the finite differences of a 1 kHz trajectory
   carry its interpolation's kinks;
4. the DCM ``r_i + r_i'/omega`` (the divergent component of motion, as
   ``lipm.simulator.LipmState.dcm``).
"""
from __future__ import annotations

import math

import hrp3l_description as hrp
import numpy as np

GRAVITY_MPS2 = 9.80665


class Reference:
    """
    Forward kinematics of the commanded joints, relative to each sole.

    Args:
        model: a Pinocchio model of ``hrp3l_description.load_model()``.
        filter_s: time constant (s) of the low-pass on the reference ZMP (0: none).

    """

    def __init__(self, model, filter_s: float = 0.01):
        import pinocchio as pin
        self._pin = pin
        self.model = model
        self.data = model.createData()
        self.filter_s = float(filter_s)
        self._sole_ids = [model.getFrameId(f) for f in hrp.SOLE_FRAMES]
        self._q = np.zeros(model.nq)
        self._q[6] = 1.0
        self.com_rel = np.zeros(3)                     # COM in the waist frame (m)
        self.sole_rel = [(np.zeros(3), np.eye(3))] * 2  # sole poses in the waist frame
        self.com_from_sole = np.zeros((2, 3))          # r_i (m, sole frame)
        self.velocity = np.zeros((2, 3))               # r_i' (m/s)
        self.zmp = np.zeros((2, 2))                    # LIPM ZMP per sole (m, sole frame)
        self.omega = np.full(2, math.sqrt(GRAVITY_MPS2 / hrp.NOMINAL_COM_HEIGHT_M))
        self._fresh = True

    def reset(self) -> None:
        """Forget the history: the next update starts at rest."""
        self._fresh = True

    def update(self, joints_rad, dt_s: float) -> None:
        """
        Read the commanded COM, its rate and the LIPM ZMP off one set of joint targets.

        Args:
            joints_rad: commanded joint positions (rad, ``JOINT_NAMES`` order).
            dt_s: time since the last update (s).

        """
        pin, data = self._pin, self.data
        self._q[7:] = joints_rad
        self.com_rel = pin.centerOfMass(self.model, data, self._q, False).copy()
        pin.updateFramePlacements(self.model, data)
        self.sole_rel = [(data.oMf[i].translation.copy(), data.oMf[i].rotation.copy())
                         for i in self._sole_ids]
        r = np.array([rot.T @ (self.com_rel - p) for p, rot in self.sole_rel])
        if self._fresh:
            self._start(r)
            return
        velocity = (r - self.com_from_sole) / dt_s
        accel = (velocity - self.velocity) / dt_s
        self.omega = np.sqrt(GRAVITY_MPS2 / np.maximum(r[:, 2], 0.1))
        zmp = r[:, :2] - accel[:, :2] / (self.omega[:, None] ** 2)
        a = 1.0 if self.filter_s <= 0.0 else min(1.0, dt_s / self.filter_s)
        self.zmp += a * (zmp - self.zmp)
        self.com_from_sole, self.velocity = r, velocity

    def _start(self, r: np.ndarray) -> None:
        """Take ``r`` at rest: no rate, the ZMP under the COM."""
        self.com_from_sole = r
        self.velocity = np.zeros((2, 3))
        self.omega = np.sqrt(GRAVITY_MPS2 / np.maximum(r[:, 2], 0.1))
        self.zmp = r[:, :2].copy()
        self._fresh = False

    def dcm(self) -> np.ndarray:
        """Return the commanded DCM (2, 2) seen from each sole (m, sole frame)."""
        return self.com_from_sole[:, :2] + self.velocity[:, :2] / self.omega[:, None]

    def waist_tilt(self, i: int) -> np.ndarray:
        """Return the commanded waist roll and pitch (rad) seen from sole ``i``."""
        return tilt_of(self.sole_rel[i][1].T)


def tilt_of(rot) -> np.ndarray:
    """Return the roll and pitch (rad) of a rotation, its heading removed (Z-Y-X angles)."""
    pitch = math.asin(max(-1.0, min(1.0, -rot[2, 0])))
    roll = math.atan2(rot[2, 1], rot[2, 2])
    return np.array([roll, pitch])
