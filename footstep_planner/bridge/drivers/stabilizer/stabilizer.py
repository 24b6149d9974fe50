# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``Stabilizer``: the commanded joints in, the joints for the servos out, once per period.

It sits where hrpsys-base's Stabilizer sits on a position-controlled robot: after the
trajectory, before the servos, at the control rate. Each :meth:`Stabilizer.update` runs:

1. reference: the commanded COM, DCM and ZMP off the commanded joints (:mod:`.reference`),
   placed on the soles where the estimator has them;
2. measurement: the estimated COM and DCM (``KinematicEstimator``), each foot's centre of
   pressure from its ankle sensor, the measured ZMP, the trunk tilt from the IMU;
3. desired ZMP: DCM feedback, split between the supporting feet, each foot's share
   clipped into its sole (:mod:`.feedback`);
4. corrections: ankle damping control for each foot's centre of pressure, foot force
   difference control in double support, the waist shifted to bring the COM onto the
   plan, the waist turned to hold the trunk's commanded attitude;
5. leg IK (``whole_body.leg_ik``) of the corrected waist and sole poses, added to the
   commanded joints as the difference to the IK of the uncorrected poses;
6. the servo-sag feed-forward (:mod:`.gravity`).

Frames: world (REP-103, floor z = 0) for the measured quantities, the commanded waist's
frame for the IK; SI units (m, s, rad, N).
"""
from __future__ import annotations

import math

from footstep_planner.bridge.drivers.stabilizer.feedback import (ankle_rates, clip_to_sole,
                                                                 desired_zmp, distribute,
                                                                 leaky_step)
from footstep_planner.bridge.drivers.stabilizer.gravity import SagFeedForward
from footstep_planner.bridge.drivers.stabilizer.params import StabilizerParams
from footstep_planner.bridge.drivers.stabilizer.reference import Reference, tilt_of
from footstep_planner.bridge.drivers.stabilizer.swing import SwingPlacement
from footstep_planner.whole_body.leg_ik import IK_OK, leg_ik_kernel
import hrp3l_description as hrp
import numpy as np


def _rot_z(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rot_xy(roll: float, pitch: float) -> np.ndarray:
    """Return ``Rx(roll) Ry(pitch)``."""
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    return np.array([[cp, 0.0, sp], [sr * sp, cr, -sr * cp], [-cr * sp, sr, cr * cp]])


class Stabilizer:
    """
    DCM/ZMP feedback through the ankles and the waist, trunk attitude, sag feed-forward.

    Args:
        params: the gains (:class:`StabilizerParams`).
        model: a Pinocchio model of ``hrp3l_description.load_model()``.
        sole_length_m: sole length (m), as the planner's ``limits.sole_length_m``.
        sole_width_m: sole width (m), as the planner's ``limits.sole_width_m``.

    Raises:
        ValueError: a gain out of its range.

    """

    def __init__(self, params: StabilizerParams, model, sole_length_m: float = hrp.FOOT_LENGTH_M,
                 sole_width_m: float = hrp.FOOT_WIDTH_M):
        self.params = params.checked()
        p = self.params
        self.reference = Reference(model, p.reference_filter_s)
        self.sag = SagFeedForward(model, p.servo_kp_nm_per_rad, p.gravity_gain,
                                  p.gravity_filter_s)
        self.swing = SwingPlacement(p.swing_height_m, p.swing_blend_s, p.landing_release_s)
        self._half = (0.5 * float(sole_length_m), 0.5 * float(sole_width_m))
        self._sensor_in_sole = _sensor_in_sole(model)
        sign = (1.0, -1.0)
        self._hip = [np.array([0.0, s * hrp.HIP_OFFSET_Y_M, hrp.HIP_OFFSET_Z_M]) for s in sign]
        self._ik = np.empty(6)
        self.ik_failures = 0
        self.reset()

    def reset(self) -> None:
        """Zero every correction (the servos come on, or the stabiliser is switched in)."""
        self.ankle_rad = np.zeros((2, 2))        # per foot: sole roll, pitch (rad)
        self.height_difference_m = np.zeros(1)   # left lower by half, right higher by half
        self.waist_shift_m = np.zeros(2)         # world x, y (m)
        self.waist_tilt_rad = np.zeros(2)        # world roll, pitch (rad)
        self.zmp_desired = np.zeros(2)
        self.zmp_measured = np.zeros(2)
        self.dcm_error = np.zeros(2)
        self.share = np.full(2, 0.5)             # each sole's desired share of the weight
        self.cop_desired = np.zeros((2, 2))      # each sole's desired CoP (m, sole frame)
        self.reference.reset()
        self.sag.reset()
        self.swing.reset()

    def update(self, command_rad, wrenches, imu, estimator, dt_s: float) -> np.ndarray:
        """
        Return the joint targets for the servos for one control period.

        Args:
            command_rad: the commanded joints (12,) rad, ``JOINT_NAMES`` order.
            wrenches: ``(left, right)`` WrenchSample, the ground on each foot, sensor frames.
            imu: the waist ImuSample (its orientation, x, y, z, w).
            estimator: the ``KinematicEstimator`` updated with these readings.
            dt_s: the control period (s).

        Returns:
            joint targets (12,) rad: the command with the corrections and the feed-forward.

        """
        p = self.params
        command = np.asarray(command_rad, dtype=np.float64)
        self.reference.update(command, dt_s)
        normal = np.array([max(float(w.force[2]), 0.0) for w in wrenches])
        supporting = [bool(n > p.contact_force_n) for n in normal]
        weights = normal / normal.sum() if normal.sum() > 1e-6 else np.full(2, 0.5)
        frames = [(np.asarray(estimator.sole_position[i])[:2], _rot_z(estimator.sole_yaw[i]))
                  for i in range(2)]
        cops = [self._cop(w) for w in wrenches]
        self._feedback(estimator, frames, weights, supporting, cops, normal, dt_s)
        if p.swing_world_weight > 0.0:
            self.swing.update(self.reference.sole_rel, estimator, supporting, dt_s)
        self._attitude(estimator, weights, dt_s)
        out = command + self._leg_corrections(estimator)
        out += self.sag.update(command, imu.orientation_xyzw, self.share, self.cop_desired,
                               dt_s)
        return out

    # --- steps 1-4 -------------------------------------------------------------------------
    def _feedback(self, estimator, frames, weights, supporting, cops, normal, dt_s) -> None:
        """Run the DCM feedback, its distribution and the ankle, force and waist laws."""
        p = self.params
        omega, com_ref, dcm_ref, zmp_ref = self._reference_in_world(frames, weights)
        com = np.asarray(estimator.com)[:2]
        dcm = com + np.asarray(estimator.com_velocity)[:2] / omega
        self.dcm_error = dcm - dcm_ref
        self.zmp_measured = sum(w * (o + r[:2, :2] @ c)
                                for w, (o, r), c in zip(weights, frames, cops))
        wanted = desired_zmp(zmp_ref, dcm_ref, dcm, omega, p.dcm_gain_per_s)
        self._ankles(wanted, frames, supporting, cops, normal, dt_s)
        force_rate = 0.0
        if supporting[0] and supporting[1]:
            wanted_difference = (self.share[0] - self.share[1]) * normal.sum()
            force_rate = p.force_difference_gain_m_per_ns * (wanted_difference
                                                             - (normal[0] - normal[1]))
        leaky_step(self.height_difference_m, force_rate, p.force_difference_return_s,
                   p.force_difference_limit_m, dt_s)
        # the part of the DCM feedback the soles cannot take moves the waist instead
        waist_rate = p.com_gain_per_s * (com_ref - com) \
            - p.com_admittance_per_s * (wanted - self.zmp_measured)
        speed = float(np.hypot(*waist_rate))
        if speed > p.waist_rate_limit_mps:
            waist_rate *= p.waist_rate_limit_mps / speed
        leaky_step(self.waist_shift_m, waist_rate, p.waist_return_s, p.waist_limit_m, dt_s)

    def _reference_in_world(self, frames, weights) -> tuple:
        """Return ``(omega 1/s, COM, DCM, ZMP (2,) m)`` commanded, on the measured soles."""
        ref = self.reference

        def placed(local):
            return sum(w * (o + r[:2, :2] @ v[:2]) for w, (o, r), v in zip(weights, frames, local))

        return (float(weights @ ref.omega), placed(ref.com_from_sole), placed(ref.dcm()),
                placed(ref.zmp))

    def _ankles(self, wanted, frames, supporting, cops, normal, dt_s: float) -> None:
        """Split the desired ZMP between the soles and run each ankle's damping control."""
        p = self.params
        share, cop_d = distribute(wanted, [o + r[:2, :2] @ (hrp.FOOT_CENTER_X_M, 0.0)
                                           for o, r in frames], supporting)
        realised = np.zeros(2)
        rates = np.zeros((2, 2))
        for i, (o, r) in enumerate(frames):
            local = clip_to_sole(r[:2, :2].T @ (cop_d[i] - o), *self._half,
                                 hrp.FOOT_CENTER_X_M, p.zmp_margin_m)
            self.cop_desired[i] = local
            realised += share[i] * (o + r[:2, :2] @ local)
            if supporting[i]:
                rates[i] = ankle_rates(local, cops[i], normal[i], p.ankle_damping_nms_per_rad)
            else:  # an unloaded foot lands flat: its stance correction fades fast
                self.ankle_rad[i] *= math.exp(-dt_s / p.unloaded_ankle_return_s)
        self.share = share
        self.zmp_desired = realised if share.sum() > 0.0 else np.asarray(wanted)
        leaky_step(self.ankle_rad, rates, p.ankle_return_s, p.ankle_limit_rad, dt_s)

    def _attitude(self, estimator, weights, dt_s: float) -> None:
        """Turn the waist against the trunk's tilt error (IMU, via the estimator's attitude)."""
        p, ref = self.params, self.reference
        tilt_ref = weights[0] * ref.waist_tilt(0) + weights[1] * ref.waist_tilt(1)
        error = tilt_of(np.asarray(estimator.base_rotation)) - tilt_ref
        leaky_step(self.waist_tilt_rad, -p.attitude_gain_per_s * error, p.attitude_return_s,
                   p.attitude_limit_rad, dt_s)

    def _cop(self, wrench) -> np.ndarray:
        """Return a foot's centre of pressure (2,) m in its sole frame (its sole's origin at 0)."""
        rot, pos = self._sensor_in_sole
        f = rot @ np.asarray(wrench.force, dtype=np.float64)
        tau = rot @ np.asarray(wrench.torque, dtype=np.float64) + _cross(pos, f)
        if f[2] < 1.0:
            return np.array([hrp.FOOT_CENTER_X_M, 0.0])
        return np.array([-tau[1] / f[2], tau[0] / f[2]])

    # --- step 5 ----------------------------------------------------------------------------
    def _leg_corrections(self, estimator) -> np.ndarray:
        """Return the joint changes (12,) rad that realise the corrected waist and soles."""
        ref = self.reference
        heading = _rot_z(_yaw(np.asarray(estimator.base_rotation)))
        shift = heading.T @ np.array([self.waist_shift_m[0], self.waist_shift_m[1], 0.0])
        turn = heading.T @ _rot_xy(*self.waist_tilt_rad) @ heading
        heights = (-0.5 * self.height_difference_m[0], 0.5 * self.height_difference_m[0])
        delta = np.zeros(hrp.N_JOINTS)
        for i, (sole_p, sole_r) in enumerate(ref.sole_rel):
            ankle = sole_p + sole_r[:, 2] * hrp.ANKLE_HEIGHT_M
            new_r = sole_r @ _rot_xy(*self.ankle_rad[i])
            new_p = ankle - new_r[:, 2] * hrp.ANKLE_HEIGHT_M + sole_r[:, 2] * heights[i]
            base = self._solve(i, np.zeros(3), np.eye(3), sole_p, sole_r)
            moved = self._solve(i, shift, turn, new_p, new_r)
            if base is None or moved is None:
                self.ik_failures += 1
                continue
            delta[6 * i:6 * i + 6] = moved - base
            w = self.params.swing_world_weight * self.swing.weight[i]
            placed = None if w <= 0.0 else self._solve(i, np.zeros(3), np.eye(3),
                                                       *self.swing.target[i])
            if placed is not None:
                # the swing sole where the world placement has it (:mod:`.swing`)
                delta[6 * i:6 * i + 6] += w * (placed - moved)
            elif w > 0.0:
                self.ik_failures += 1
        return delta

    def _solve(self, i: int, waist_p, waist_r, sole_p, sole_r):
        """Return leg ``i``'s angles (6,) rad for the waist and sole poses, None if unreachable."""
        hip = waist_p + waist_r @ self._hip[i]
        status = leg_ik_kernel(hip, np.ascontiguousarray(waist_r), sole_p,
                               np.ascontiguousarray(sole_r), hrp.THIGH_LENGTH_M,
                               hrp.SHANK_LENGTH_M, hrp.ANKLE_HEIGHT_M, self._ik)
        return self._ik.copy() if status == IK_OK else None


def _cross(a, b) -> np.ndarray:
    # np.cross is slow on single 3-vectors (doc/design/mujoco.md)
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def _yaw(rot) -> float:
    return math.atan2(rot[1, 0], rot[0, 0])


def _sensor_in_sole(model) -> tuple:
    """Return the force-sensor frame's ``(rotation, position)`` in the sole frame (rigid)."""
    import pinocchio as pin
    data = model.createData()
    q = hrp.standing_configuration()
    pin.framesForwardKinematics(model, data, q)
    sole = data.oMf[model.getFrameId(hrp.SOLE_FRAMES[0])]
    sensor = data.oMf[model.getFrameId(hrp.FORCE_SENSOR_FRAMES[0])]
    rel = sole.inverse() * sensor
    return rel.rotation.copy(), rel.translation.copy()
