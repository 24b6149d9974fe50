# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
What the mock's commanded joint motion asks of the floor: COM, its rates, multi-link ZMP.

The mock robot follows its joint commands: forward kinematics with the anchor sole fixed
(:mod:`~footstep_planner.bridge.drivers.mock.kinematics`) gives the commanded waist pose and COM.
Whether such a motion can be followed depends on where its ZMP lies, and that is the ZMP of
the whole multi-link motion, from the centroidal momentum rate (the formula of
``footstep_planner.whole_body.multilink_zmp``; the whole-body generator made *that* ZMP follow the
plan), not the LIPM ZMP of its COM, ``c - c''/omega^2``. The LIPM form ignores the legs'
angular momentum and that a swing leg accelerates far below the COM height: during a swing
it can lie outside the sole while the multi-link ZMP stays inside (the design note has the
figures of the paper's push). A mock that clips the LIPM form to the support polygon
therefore "tips over" on motions a real robot executes, and the DCM it then measures leaves
any plan.

Rates are backward differences on the bridge's (irregular) grid: velocities of the waist,
its orientation and the joints over the last period, the centroidal momentum ``h = [P, L]``
(``kinematics.frame_state``) with them, and its rate over the last two periods. A new
trajectory that starts at or before now makes the command jump (JointTrajectoryController
semantics), and so does a change of anchor sole when the contact poses disagree by a
fraction of a millimetre. A jump is not a motion - the physical COM does not teleport - and
its difference quotients are meaningless spikes (a 3 mm jump in 1 ms reads as 3000 m/s^2).
So a period that no real motion could produce (a joint faster than its velocity limit, or a
COM acceleration beyond ``max_com_acc_mps2``, far above what friction allows) is treated as
a discontinuity: the previous rates are held and the difference history restarts on the new
trajectory. Units: m, s, rad, kg, N.
"""
from __future__ import annotations

import math

from footstep_planner.whole_body.kinematics import frame_state, RobotKinematics, rotation_rate
import numpy as np


class CommandedMotion:
    """
    COM (3,) m, velocity, acceleration and multi-link ZMP (2,) m of the commanded motion.

    Updated once per control period by :meth:`update`. ``rest`` (2,) m is the multi-link
    ZMP minus the LIPM ZMP of the COM: the part of the floor's moment that the mock's
    point-mass LIPM cannot represent (legs' angular momentum, masses off the COM height);
    the balance loop adds it back.
    """

    def __init__(self, model, velocity_limit_radps, gravity_mps2: float, com_height_m: float,
                 max_com_acc_mps2: float = 30.0):
        self.kin = RobotKinematics(model)
        self._scratch = self.kin.scratch()
        self.mass_kg = self.kin.total_mass_kg
        self.gravity_mps2 = float(gravity_mps2)
        self.w2 = self.gravity_mps2 / float(com_height_m)
        self.vlim = np.asarray(velocity_limit_radps, dtype=np.float64)
        self.max_com_acc_mps2 = float(max_com_acc_mps2)
        self.com = np.zeros(3)
        self.vel = np.zeros(3)
        self.acc = np.zeros(3)
        self.zmp = np.zeros(2)
        self.rest = np.zeros(2)
        self.discontinuities = 0
        self._v, self._w = np.zeros(3), np.zeros(3)
        self._h = np.zeros(6)
        self._h_prev = np.zeros(6)
        self._dt_prev = 0.0
        self._valid = 0              # consecutive periods on one continuous command

    def reset(self, waist_p, waist_R, q) -> None:
        """Start at rest in this pose (the mock's initial posture)."""
        n = len(q)
        self._p_prev, self._R_prev = np.zeros(3), np.eye(3)
        self._q_prev, self._qd = np.zeros(n), np.zeros(n)
        self._p_prev[:], self._R_prev[:], self._q_prev[:] = waist_p, waist_R, q
        self._v[:] = 0.0
        self._w[:] = 0.0
        frame_state(self._p_prev, self._R_prev, self._q_prev, self._v, self._w, self._qd,
                    self.kin.arrays, self._scratch, self.com, self._h)
        self.vel[:] = 0.0
        self.acc[:] = 0.0
        self.zmp[:] = self.com[:2]
        self.rest[:] = 0.0
        self._valid = 2   # standing still is a continuous motion

    def update(self, waist_p, waist_R, q, dt_s: float) -> bool:
        """Take the commanded pose reached after ``dt_s`` (s); True if it was a discontinuity."""
        qd = self._qd
        np.subtract(q, self._q_prev, out=qd)
        qd /= dt_s
        jump = bool(np.any(np.abs(qd) > self.vlim))
        np.subtract(waist_p, self._p_prev, out=self._v)
        self._v /= dt_s
        rotation_rate(self._R_prev, waist_R, dt_s, self._w)
        self._h_prev[:] = self._h
        self._p_prev[:], self._R_prev[:], self._q_prev[:] = waist_p, waist_R, q
        frame_state(self._p_prev, self._R_prev, self._q_prev, self._v, self._w, qd,
                    self.kin.arrays, self._scratch, self.com, self._h)
        if not jump and self._valid >= 2:
            m = self.mass_kg
            span = 0.5 * (dt_s + (self._dt_prev or dt_s))
            ax = (self._h[0] - self._h_prev[0]) / (m * span)
            ay = (self._h[1] - self._h_prev[1]) / (m * span)
            jump = math.hypot(ax, ay) > self.max_com_acc_mps2
            if not jump:
                self._rates(span)
        if jump:
            # hold the rates; the COM is where the new command puts it
            self.discontinuities += 1
            self._valid = 1
            self.zmp[:] = self.com[:2] - self.acc[:2] / self.w2 + self.rest
        else:
            self.vel[:] = self._h[:3] / self.mass_kg
            if self._valid < 2:
                self._valid += 1
                self.zmp[:] = self.com[:2] - self.acc[:2] / self.w2 + self.rest
        self._dt_prev = dt_s
        return jump

    def _rates(self, span_s: float) -> None:
        """
        Return the acceleration and the multi-link ZMP from the momentum rate.

        ``multilink_zmp``'s formula (floor at z = 0) with the normal force taken as the
        weight, ``f_z = M g``: the mock's pendulum has a constant height, so the COM's
        vertical acceleration is outside its model, and keeping it in ``f_z`` would let a
        brief quiver of the interpolated command divide the moment by almost zero (the
        design note).
        """
        m, g = self.mass_kg, self.gravity_mps2
        h, hp = self._h, self._h_prev
        ax = (h[0] - hp[0]) / (m * span_s)
        ay = (h[1] - hp[1]) / (m * span_s)
        ldx = (h[3] - hp[3]) / span_s
        ldy = (h[4] - hp[4]) / span_s
        cx, cy, cz = self.com
        self.acc[0], self.acc[1] = ax, ay
        self.acc[2] = (h[2] - hp[2]) / (m * span_s)
        # p = c - (c_z c'' + Ldot_perp / m) / g; rest = p - (c - c''/omega^2)
        self.rest[0] = ax * (1.0 / self.w2 - cz / g) - ldy / (m * g)
        self.rest[1] = ay * (1.0 / self.w2 - cz / g) + ldx / (m * g)
        self.zmp[0] = cx - ax / self.w2 + self.rest[0]
        self.zmp[1] = cy - ay / self.w2 + self.rest[1]
