# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``MockDriver``: a simulated HRP3L-JSK standing in for the robot in tests and the demo.

What it models, per control period (all SI: m, s, rad, N):

- servos: each joint follows its position target through a first-order lag
  ``q' = (q_cmd - q) / tau`` (integrated exactly over each sub-step);
- where the robot is: forward kinematics of the *commanded* joints with the anchor sole
  fixed on the floor (:mod:`~footstep_planner.bridge.drivers.mock.kinematics`) gives the commanded
  COM ``c`` and the soles in contact, which change when a swing sole lands or lifts;
- balance: the COM is a continuous LIPM (RK4, the maths of ``footstep_planner.lipm.simulator``
  on scalars: :mod:`~footstep_planner.bridge.drivers.mock.balance`), the paper's eq. 1
  ``x'' = (g / z_h)(x - p)`` with ``omega^2 = g / z_h``, whose ZMP is the ZMP of the
  commanded motion corrected by the DCM stabiliser towards the commanded COM,
  ``p = p_cmd + (1 + k/omega)(xi - xi_cmd)`` with ``xi = x + x'/omega`` (the design note,
  "Closing the loop"), and clipped to the support polygon of the soles in contact; an
  external push acts on the COM. ``p_cmd`` is the multi-link ZMP of the commanded motion
  (:mod:`~footstep_planner.bridge.drivers.mock.motion`: the LIPM form ``c - c''/omega^2`` is
  far off while a leg swings), and the pendulum carries the commanded motion's
  non-LIPM rest ``r = p_cmd - (c - c''/omega^2)``: ``x'' = omega^2 (x - (p - r)) + F/m``,
  so that with ``xi = xi_cmd`` and ``p = p_cmd`` the COM follows the commanded one
  exactly, and a deviation ``x - c`` obeys the LIPM with the stabiliser's ZMP offset.
  Standing with no plan, the commanded motion is the held posture, so the same loop
  holds it;
- falling: when the COM is more than ``fall_distance_m`` outside the support polygon the
  robot is declared fallen and the simulation stops (it would only diverge further);
- sensors: joint positions and velocities, ankle force sensors consistent with the ZMP
  and the weight (:mod:`~footstep_planner.bridge.drivers.mock.sensors`), the waist IMU, and, for
  the robot's state estimator, the COM state and the ZMP.
"""
from __future__ import annotations

import math

from footstep_planner.bridge.drivers.base import DriverError, MotorDriver, PUSH_PROFILES
from footstep_planner.bridge.drivers.mock.balance import ScalarBalance
from footstep_planner.bridge.drivers.mock.kinematics import AnchoredKinematics, SIDES
from footstep_planner.bridge.drivers.mock.motion import CommandedMotion
from footstep_planner.bridge.drivers.mock.sensors import (imu_reading, split_ground_reaction,
                                                          wrench_in_sensor_frame)
from footstep_planner.lipm.simulator import support_polygon
from footstep_planner.types import ComState, ImuSample, JointStateSample, WrenchSample, ZmpSample
import hrp3l_description as hrp
import numpy as np


class Push:
    """
    An external force (3,) N on the COM from ``start_s`` for ``duration_s`` seconds.

    ``half_sine`` (peak ``force_n``, impulse ``2 F T / pi``) or ``constant``.
    """

    def __init__(self, force_n, duration_s: float, profile: str, start_s: float):
        force = np.asarray(force_n, dtype=np.float64).reshape(-1)
        if force.shape not in ((2,), (3,)) or not np.isfinite(force).all():
            raise DriverError(f'push force must be 2 or 3 finite numbers (N), got {force_n!r}')
        if not (math.isfinite(duration_s) and duration_s > 0.0):
            raise DriverError(f'push duration must be finite and > 0 s, got {duration_s!r}')
        if profile not in PUSH_PROFILES:
            raise DriverError(f"push profile '{profile}' is not one of {PUSH_PROFILES}")
        self.force_n = np.zeros(3)
        self.force_n[:force.size] = force
        self.duration_s = float(duration_s)
        self.profile = profile
        self.start_s = float(start_s)

    def force_at(self, t_s: float) -> np.ndarray:
        u = (t_s - self.start_s) / self.duration_s
        if not 0.0 <= u < 1.0:
            return np.zeros(3)
        return self.force_n * (math.sin(math.pi * u) if self.profile == 'half_sine' else 1.0)

    def done(self, t_s: float) -> bool:
        return t_s >= self.start_s + self.duration_s


class MockDriver(MotorDriver):
    """
    Simulated HRP3L-JSK (paper Table II: 53 kg, 12 leg joints) behind the driver interface.

    It starts upright with both soles on the floor in
    ``hrp3l_description.standing_configuration()``.
    """

    def __init__(self, servo_time_constant_s: float = 0.01, stabilizer_gain_per_s: float = 2.0,
                 stabilizer_max_offset_m=(0.08, 0.04), contact_height_m: float = 0.005,
                 fall_distance_m: float = 0.3, gravity_mps2: float = 9.80665,
                 max_substep_s: float = 0.001, model=None):
        for name, v in (('servo_time_constant_s', servo_time_constant_s),
                        ('contact_height_m', contact_height_m),
                        ('fall_distance_m', fall_distance_m), ('max_substep_s', max_substep_s)):
            if not (math.isfinite(v) and v > 0.0):
                raise DriverError(f'MockDriver: {name} must be finite and > 0, got {v!r}')
        self.joint_names = hrp.JOINT_NAMES
        self.kin = AnchoredKinematics(contact_height_m, model=model)
        self.mass_kg = float(sum(i.mass for i in self.kin.model.inertias))
        self.gravity_mps2 = float(gravity_mps2)
        self.com_height_m = float(self.kin.com[2])
        self.tau_s = float(servo_time_constant_s)
        self.fall_distance_m = float(fall_distance_m)
        self.max_substep_s = float(max_substep_s)
        self.lower, self.upper, _ = hrp.joint_limits(self.kin.model)
        self.omega = math.sqrt(self.gravity_mps2 / self.com_height_m)
        self.balance = ScalarBalance(self.omega, self.mass_kg, stabilizer_gain_per_s,
                                     stabilizer_max_offset_m, com_xy=self.kin.com[:2])
        self.time_s = 0.0
        self.q = hrp.standing_leg_angles()
        self.dq = np.zeros(hrp.N_JOINTS)
        self.q_target = self.q.copy()
        self._enabled = False
        self._pushes: list = []
        self.fallen = False
        self.zmp_saturated = False
        self.zmp = self.kin.com[:2].copy()
        self.motion = CommandedMotion(self.kin.model, hrp.joint_limits(self.kin.model)[2],
                                      self.gravity_mps2, self.com_height_m)
        self.motion.reset(self.kin.waist.translation, self.kin.waist.rotation, self.q_target)
        self._rest = (0.0, 0.0)
        self._set_polygon()
        self._imu_rot_prev = self.kin.imu.rotation.copy()
        self._imu_dt = 0.0

    # --- servo power and commands -------------------------------------------------------
    def enable(self) -> None:
        self.q_target = self.q.copy()  # hold where the joints are: no jump on power-up
        self._enabled = True

    def disable(self) -> None:
        self._enabled = False

    @property
    def enabled(self) -> bool:
        return self._enabled

    def write_positions(self, positions_rad) -> None:
        q = self._checked_command(positions_rad)
        if self._enabled:
            np.clip(q, self.lower, self.upper, out=self.q_target)  # the joint's mechanical stop

    def apply_push(self, force_n, duration_s: float, profile: str = 'half_sine') -> None:
        """
        Push the COM with ``force_n`` for ``duration_s`` (s), starting now; pushes add up.

        ``force_n``: 2 or 3 numbers (N, world); z is ignored by the constant-height LIPM.
        """
        self._pushes.append(Push(force_n, duration_s, profile, self.time_s))

    # --- simulation ---------------------------------------------------------------------
    def step(self, dt_s: float) -> None:
        """
        Advance ``dt_s`` (s) with the current targets (held over the step).

        In sub-steps of at most ``max_substep_s``, so an irregular control period stays
        accurate.
        """
        if not (math.isfinite(dt_s) and dt_s > 0.0):
            raise DriverError(f'step: dt_s must be finite and > 0, got {dt_s!r}')
        if not self._enabled:
            self.q_target = self.q.copy()  # limp servos: nothing is commanded
        if self.kin.update(self.q_target):
            self._set_polygon()
        mo = self.motion
        mo.update(self.kin.waist.translation, self.kin.waist.rotation, self.q_target, dt_s)
        c, v, p = mo.com, mo.vel, mo.zmp
        cmd = (float(c[0]), float(c[1]), float(v[0]), float(v[1]), float(p[0]), float(p[1]))
        self._rest = (float(mo.rest[0]), float(mo.rest[1]))
        n = max(1, math.ceil(dt_s / self.max_substep_s - 1e-9))
        h = dt_s / n
        lag = 1.0 - math.exp(-h / self.tau_s)
        for _ in range(n):
            q_prev = self.q.copy()
            self.q += lag * (self.q_target - self.q)
            self.dq = (self.q - q_prev) / h
            if not self.fallen:
                self._balance_substep(h, cmd)
            self.time_s += h
        self._pushes = [p for p in self._pushes if not p.done(self.time_s)]
        self._imu_dt += dt_s  # since the last IMU read (the bridge may read less often)

    # the commanded motion as the tests and tools read it
    @property
    def com_cmd(self) -> np.ndarray:
        return self.motion.com

    @property
    def com_vel_cmd(self) -> np.ndarray:
        return self.motion.vel

    def _set_polygon(self) -> None:
        self._polygon = support_polygon(self.kin.soles_in_contact(), hrp.FOOT_LENGTH_M,
                                        hrp.FOOT_WIDTH_M)
        self.balance.set_polygon(self._polygon)
        self._centres = {s: self.kin.contact_pose[s].act(
            np.array([hrp.FOOT_CENTER_X_M, 0.0, 0.0]))[:2] for s in SIDES
            if self.kin.in_contact[s]}

    def _balance_substep(self, h: float, cmd: tuple) -> None:
        bal = self.balance
        px, py, self.zmp_saturated = bal.zmp(*cmd)
        self.zmp[0], self.zmp[1] = px, py
        fx = fy = 0.0
        for push in self._pushes:
            f = push.force_at(self.time_s + 0.5 * h)  # midpoint: the impulse is exact to O(h^2)
            fx += f[0]
            fy += f[1]
        rx, ry = self._rest   # the motion's own non-LIPM moment (see the module doc)
        bal.step(px - rx, py - ry, fx, fy, h)
        if bal.distance_outside(bal.x, bal.y) > self.fall_distance_m:
            self.fallen = True
            bal.vx = bal.vy = bal.ax = bal.ay = 0.0

    # --- sensors ------------------------------------------------------------------------
    def read_joints(self) -> JointStateSample:
        return JointStateSample(self.time_s, self.joint_names, self.q.copy(), self.dq.copy())

    def ground_reaction(self) -> dict:
        """Return ``{side: (force (3,) N, cop (3,) m)}`` (world) of the soles in contact."""
        total = np.zeros(3)
        if not self.fallen:
            b = self.balance
            lipm_zmp = self.zmp - np.asarray(self._rest)
            total[:2] = self.mass_kg * self.omega ** 2 * (np.array([b.x, b.y]) - lipm_zmp)
        total[2] = self.mass_kg * self.gravity_mps2
        return split_ground_reaction(self.zmp, total, self._centres)

    def read_wrenches(self) -> tuple:
        shares = self.ground_reaction()
        out = []
        for side, frame in zip(SIDES, hrp.FORCE_SENSOR_FRAMES):
            if side in shares:
                f, tau = wrench_in_sensor_frame(shares[side][0], shares[side][1],
                                                self.kin.sensor_pose(side))
            else:  # a swing foot: the (massless) foot carries nothing
                f, tau = np.zeros(3), np.zeros(3)
            out.append(WrenchSample(self.time_s, frame, f, tau))
        return tuple(out)

    def read_imu(self) -> ImuSample:
        rot = self.kin.imu.rotation
        acc = np.zeros(3)
        acc[0], acc[1] = self.balance.ax, self.balance.ay
        quat, gyro, specific_force = imu_reading(self._imu_rot_prev, rot, acc, self._imu_dt,
                                                 self.gravity_mps2)
        self._imu_rot_prev = rot.copy()
        self._imu_dt = 0.0
        return ImuSample(self.time_s, hrp.IMU_FRAME, quat, gyro, specific_force)

    def read_estimate(self) -> tuple:
        b = self.balance
        com = np.array([b.x, b.y, self.com_cmd[2]])
        vel = np.array([b.vx, b.vy, self.com_vel_cmd[2]])
        return (ComState(self.time_s, com, vel),
                ZmpSample(self.time_s, np.array([self.zmp[0], self.zmp[1], 0.0])))

    def support_polygon(self) -> np.ndarray:
        """Return the counter-clockwise corners (K, 2) m of the current support polygon."""
        return self._polygon.copy()

    def status(self) -> dict:
        return {'fallen': self.fallen, 'zmp_saturated': self.zmp_saturated,
                'left_contact': self.kin.in_contact['left'],
                'right_contact': self.kin.in_contact['right'],
                'anchor': self.kin.anchor, 'sim_time_s': self.time_s,
                # where the soles are (m, world): the support a test checks recovery on
                'left_sole_x': float(self.kin.sole['left'].translation[0]),
                'left_sole_y': float(self.kin.sole['left'].translation[1]),
                'right_sole_x': float(self.kin.sole['right'].translation[0]),
                'right_sole_y': float(self.kin.sole['right'].translation[1]),
                'active_pushes': len(self._pushes)}
