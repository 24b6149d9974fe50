# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Feed-forward of the servo sag: command each joint past its target by torque / stiffness.

A position servo of stiffness ``kp`` holds a joint that must carry the static torque
``tau`` at ``tau / kp`` short of its target, so the robot stands lower and its COM off the
plan. The static torques follow from the joint rows of the floating base's equation of
motion at rest, ``tau = g(q) - sum_i J_i^T w_i``: the gravity torques ``g`` (Pinocchio's
``computeGeneralizedGravity``) less what the ground's wrenches ``w_i`` carry through the
sole frames' Jacobians ``J_i``. The wrenches are the ones the stabiliser *wants* (the
robot's weight shared between the soles, each at its desired centre of pressure), not the
measured ones: fed back, a foot that unloads would take its feed-forward with it and bend
the leg further, a loop that lifts the feet off the floor. The command is
``q_target + gain * tau / kp``, low-passed.
"""
from __future__ import annotations

import hrp3l_description as hrp
import numpy as np


class SagFeedForward:
    """
    Joint offsets (rad) that cancel the servos' static deflection under the wanted loads.

    Args:
        model: a Pinocchio model of ``hrp3l_description.load_model()``.
        servo_kp_nm_per_rad: the servos' stiffness (N m/rad).
        gain: the fraction of the deflection fed forward.
        filter_s: time constant (s) of the low-pass on the offsets (0: none).

    """

    def __init__(self, model, servo_kp_nm_per_rad: float, gain: float = 1.0,
                 filter_s: float = 0.02):
        import pinocchio as pin
        self._pin = pin
        self.model = model
        self.data = model.createData()
        self.kp = float(servo_kp_nm_per_rad)
        self.gain = float(gain)
        self.filter_s = float(filter_s)
        self._sole_ids = [model.getFrameId(f) for f in hrp.SOLE_FRAMES]
        self.weight_n = float(sum(i.mass for i in model.inertias)) * 9.80665
        self._q = np.zeros(model.nq)
        self.offset_rad = np.zeros(hrp.N_JOINTS)
        self.torque_nm = np.zeros(hrp.N_JOINTS)
        self._fresh = True

    def reset(self) -> None:
        """Start the low-pass afresh at the next update."""
        self._fresh = True

    def update(self, joints_rad, base_quat_xyzw, shares, cops_m, dt_s: float) -> np.ndarray:
        """
        Return the offsets (12,) rad to add to the joint targets.

        Args:
            joints_rad: joint positions (rad, ``JOINT_NAMES`` order) to hold.
            base_quat_xyzw: the waist's orientation (x, y, z, w), world.
            shares: each sole's share of the weight (2,), summing to 1 or 0.
            cops_m: each sole's centre of pressure (2, 2) m, sole frame.
            dt_s: time since the last update (s).

        Returns:
            ``gain * tau / kp`` low-passed (12,) rad (``self.offset_rad``).

        """
        pin, model, data = self._pin, self.model, self.data
        q = self._q
        q[3:7] = base_quat_xyzw
        q[7:] = joints_rad
        tau = pin.computeGeneralizedGravity(model, data, q)[6:].copy()
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        for fid, share, cop in zip(self._sole_ids, shares, cops_m):
            if share <= 0.0:
                continue
            fz = share * self.weight_n
            wrench = np.array([0.0, 0.0, fz, cop[1] * fz, -cop[0] * fz, 0.0])
            jac = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL)
            tau -= jac[:, 6:].T @ wrench
        self.torque_nm = tau
        target = self.gain * tau / self.kp
        if self._fresh or self.filter_s <= 0.0:
            self.offset_rad = target
            self._fresh = False
        else:
            self.offset_rad = self.offset_rad + min(1.0, dt_s / self.filter_s) * \
                (target - self.offset_rad)
        return self.offset_rad
