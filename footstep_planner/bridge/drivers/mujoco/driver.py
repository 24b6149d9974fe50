# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``MujocoDriver``: HRP3L-JSK as a rigid-body simulation in MuJoCo (``driver: mujoco``).

Per control period the driver runs these steps (SI units: m, s, rad, N):

1. servos: the joint targets, clipped to the joint range, are followed by MuJoCo position
   servos (stiffness, damping, the URDF's 300 N m effort limit). MuJoCo has no joint
   velocity limit, so the driver enforces the URDF's 1000 deg/s in the command path: the
   servo setpoint moves towards the target by at most ``velocity_limit * h`` per physics
   step ``h``; a step change of the target becomes a ramp at the limit speed;
2. pushes: an external force on the waist at ``push_height_m`` above the floor (the paper's
   0.803 m), given to MuJoCo as a force at the waist's COM plus the moment
   ``(p_push - c_waist) x F``;
3. physics: ``mj_step`` at ``timestep_s`` (sub-steps when the period is longer), then
   ``mj_forward`` so the sensors read the state the joints read;
4. estimate: :class:`~footstep_planner.bridge.estimator.KinematicEstimator` turns the
   sensors (not the simulator's state) into the COM state and the ZMP for
   ``read_estimate()``.

Optionally, between the commands and the servos (both off by default): an
:class:`~footstep_planner.bridge.drivers.stabilizer.EntryBlend` that fades out the jump
into a new trajectory (``entry_blend_s``), and the
:class:`~footstep_planner.bridge.drivers.stabilizer.Stabilizer` (``stabilizer``), run once
per control period on the blended command and the last period's sensors.

While disabled the servos hold the posture they had when power was cut (a braked robot:
the simulation cannot stand limp), and commands are ignored. ``ground_truth()`` gives the
simulator's own state, for judging the estimate only.
"""
from __future__ import annotations

from dataclasses import dataclass
import math

from footstep_planner.bridge.drivers.base import DriverError, MotorDriver
from footstep_planner.bridge.drivers.mock.driver import Push
from footstep_planner.bridge.drivers.mujoco import model as mjmodel
from footstep_planner.bridge.drivers.mujoco.sensors import (add_sensors, contact_wrenches,
                                                            SensorReader, SIDES, zmp_of_wrenches)
from footstep_planner.bridge.drivers.stabilizer import EntryBlend, Stabilizer, StabilizerParams
from footstep_planner.bridge.estimator import KinematicEstimator
from footstep_planner.types import ImuSample, JointStateSample, WrenchSample
import hrp3l_description as hrp
import numpy as np

#: the paper's push: on the waist, this high above the floor (m)
PUSH_HEIGHT_M = 0.803
#: simulated before time 0, servos holding the standing posture, so the soles settle (s)
SETTLE_S = 3.0


@dataclass(frozen=True)
class GroundTruth:
    """
    The simulator's state of the robot, world frame, for judging estimates only.

    ``base_position`` (3,) m and ``base_quat_xyzw`` (4,) of ``base_link``; its linear (m/s)
    and angular (rad/s) velocity; the whole robot's COM (3,) m and its velocity (3,) m/s;
    the ZMP (2,) m of MuJoCo's contact forces (NaN off the floor).
    """

    stamp_s: float
    base_position: np.ndarray
    base_quat_xyzw: np.ndarray
    base_linear_velocity: np.ndarray
    base_angular_velocity: np.ndarray
    com: np.ndarray
    com_velocity: np.ndarray
    zmp: np.ndarray


class MujocoDriver(MotorDriver):
    """
    HRP3L-JSK in MuJoCo, standing upright in ``standing_configuration()`` when built.

    Args:
        timestep_s: MuJoCo's physics step (s); the control period is cut into such steps.
        friction: sliding friction coefficient of the soles on the floor.
        servo_kp_nm_per_rad: position servo stiffness (N m / rad).
        servo_kv_nms_per_rad: position servo damping (N m s / rad).
        armature_kgm2: reflected rotor inertia of each joint (kg m^2).
        sole_length_m: sole box length (m), as the planner's ``limits.sole_length_m``.
        sole_width_m: sole box width (m), as the planner's ``limits.sole_width_m``.
        push_height_m: height above the floor (m, standing) where pushes act on the waist.
        contact_threshold_n: the estimator's contact threshold on a sensor's normal force (N).
        fall_height_m: the robot has fallen when its waist is lower than this (m).
        model: a Pinocchio model of ``hrp3l_description.load_model()`` for the estimator.
        stabilizer: the stabiliser's gains (``StabilizerParams``), or None to run without.
        entry_blend_s: how long a jump into a new trajectory takes to fade out (s); 0 off.
        slip_ratio: the estimator's friction ratio (tangential / normal force, -) beyond
            which a loaded foot may slide and does not hold the waist (``inf``: never).
        impact_hold_s: how long (s) after a touchdown the estimator carries the COM
            velocity by the sensed forces rather than the jolted joint velocities; 0 never.
        velocity_innovation_mps2: the estimator's largest COM acceleration (m/s^2) the
            ankle sensors may miss (``KinematicEstimator``); ``inf``: no limit.

    Raises:
        DriverError: a parameter out of range.

    """

    def __init__(self, timestep_s: float = 0.001, friction: float = 0.8,
                 servo_kp_nm_per_rad: float = 6000.0, servo_kv_nms_per_rad: float = 60.0,
                 armature_kgm2: float = 0.1, sole_length_m: float = hrp.FOOT_LENGTH_M,
                 sole_width_m: float = hrp.FOOT_WIDTH_M, push_height_m: float = PUSH_HEIGHT_M,
                 contact_threshold_n: float = 30.0, fall_height_m: float = 0.35, model=None,
                 stabilizer: StabilizerParams | None = None, entry_blend_s: float = 0.0,
                 slip_ratio: float = 0.7, impact_hold_s: float = 0.0,
                 velocity_innovation_mps2: float = math.inf):
        _check_positive(timestep_s=timestep_s, friction=friction, sole_width_m=sole_width_m,
                        servo_kp_nm_per_rad=servo_kp_nm_per_rad, sole_length_m=sole_length_m,
                        push_height_m=push_height_m, contact_threshold_n=contact_threshold_n,
                        fall_height_m=fall_height_m)
        if friction < 0.8:
            raise DriverError(f'MujocoDriver: friction must be >= 0.8, got {friction!r}')
        import mujoco
        self._mj = mujoco
        options = mjmodel.ModelOptions(
            timestep_s=timestep_s, friction=friction, servo_kp_nm_per_rad=servo_kp_nm_per_rad,
            servo_kv_nms_per_rad=servo_kv_nms_per_rad, armature_kgm2=armature_kgm2,
            sole_length_m=sole_length_m, sole_width_m=sole_width_m)
        spec = mjmodel.build_spec(options)
        add_sensors(spec)
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        self.joint_names = hrp.JOINT_NAMES
        self.timestep_s = float(timestep_s)
        self.fall_height_m = float(fall_height_m)
        self._qadr = mjmodel.joint_qpos_addresses(self.model)
        self._dadr = mjmodel.joint_dof_addresses(self.model)
        self._act = mjmodel.actuator_ids(self.model)
        self._base = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, hrp.BASE_LINK)
        self.sensors = SensorReader(self.model)
        try:
            self.estimator = KinematicEstimator(contact_threshold_n, model=model,
                                                slip_ratio=slip_ratio,
                                                impact_hold_s=impact_hold_s,
                                                velocity_innovation_mps2=velocity_innovation_mps2)
        except ValueError as exc:
            raise DriverError(f'MujocoDriver: {exc}') from exc
        lower, upper, velocity = hrp.joint_limits(self.estimator.model)
        self.lower, self.upper, self.velocity_limit_radps = lower, upper, velocity
        try:
            self.blend = EntryBlend(entry_blend_s) if entry_blend_s != 0.0 else None
            self.stabilizer = None if stabilizer is None else Stabilizer(
                stabilizer, self.estimator.model, sole_length_m, sole_width_m)
        except ValueError as exc:
            raise DriverError(f'MujocoDriver: {exc}') from exc
        self._reset(push_height_m)

    def _reset(self, push_height_m: float) -> None:
        """Stand the robot in the standing posture, servos braked there, and read it."""
        mj, data = self._mj, self.data
        data.qpos[:] = mjmodel.standing_qpos(self.model)
        data.qvel[:] = 0.0
        self.time_s = 0.0
        self.setpoint = data.qpos[self._qadr].copy()
        self.target = self.setpoint.copy()
        self.command = self.setpoint.copy()
        self._enabled = False
        self._pushes: list = []
        self.rate_limited_steps = 0
        data.ctrl[self._act] = self.setpoint
        for _ in range(int(round(SETTLE_S / self.timestep_s))):
            mj.mj_step(self.model, data)  # into the contacts' equilibrium: no drop at t = 0
        mj.mj_forward(self.model, data)
        # the push point, fixed on the waist: below (or above) its COM, at push_height_m
        rot = data.xmat[self._base].reshape(3, 3)
        point_w = data.xipos[self._base].copy()
        point_w[2] = push_height_m
        self._push_point_b = rot.T @ (point_w - data.xpos[self._base])
        self._estimate = self._read_and_estimate()

    # --- servo power and commands -------------------------------------------------------
    def enable(self) -> None:
        self.setpoint = self.data.qpos[self._qadr].copy()  # hold where it is: no jump
        self.target = self.setpoint.copy()
        self.command = self.setpoint.copy()
        if self.blend is not None:
            self.blend.reset(self.command)
        if self.stabilizer is not None:
            self.stabilizer.reset()
        self._enabled = True

    def disable(self) -> None:
        self.setpoint = self.data.qpos[self._qadr].copy()  # braked where power was cut
        self.target = self.setpoint.copy()
        self.command = self.setpoint.copy()
        self._enabled = False

    @property
    def enabled(self) -> bool:
        return self._enabled

    def write_positions(self, positions_rad) -> None:
        """
        Set the joint position targets (rad, ``joint_names`` order); ignored while disabled.

        Raises:
            DriverError: a non-finite command or one of the wrong length.

        """
        q = self._checked_command(positions_rad)
        if self._enabled:
            np.clip(q, self.lower, self.upper, out=self.command)
            if self.blend is not None:
                self.blend.write(self.command, self.time_s)
            if self.stabilizer is None and self.blend is None:
                self.target[:] = self.command

    def apply_push(self, force_n, duration_s: float, profile: str = 'half_sine') -> None:
        """
        Push the waist at ``push_height_m``, starting now; pushes add up.

        Args:
            force_n: 2 or 3 numbers (N, world frame); a 2-vector has no vertical part.
            duration_s: how long the push lasts (s).
            profile: ``'half_sine'`` (``force_n`` is the peak) or ``'constant'``.

        Raises:
            DriverError: a force, duration or profile that is not valid.

        """
        self._pushes.append(Push(force_n, duration_s, profile, self.time_s))

    # --- the control period ---------------------------------------------------------------
    def step(self, dt_s: float) -> None:
        """
        Advance the simulation by ``dt_s`` (s) with the current targets, then estimate.

        Raises:
            DriverError: ``dt_s`` not finite and > 0.

        """
        if not (math.isfinite(dt_s) and dt_s > 0.0):
            raise DriverError(f'step: dt_s must be finite and > 0, got {dt_s!r}')
        mj, model, data = self._mj, self.model, self.data
        if self._enabled and (self.stabilizer is not None or self.blend is not None):
            self._stabilised_target(dt_s)
        n = max(1, math.ceil(dt_s / self.timestep_s - 1e-9))
        h = dt_s / n
        model.opt.timestep = h
        for k in range(n):
            if k > 0:
                mj.mj_step1(model, data)  # the first sub-step's were left by mj_forward
            self._advance_setpoint(h)
            data.ctrl[self._act] = self.setpoint
            self._apply_pushes(h)
            mj.mj_step2(model, data)
            self.time_s += h
        mj.mj_forward(model, data)
        self._pushes = [p for p in self._pushes if not p.done(self.time_s)]
        self._estimate = self._read_and_estimate()

    def _read_and_estimate(self) -> tuple:
        """Read the sensors (kept for the stabiliser) and run the estimator on them."""
        self._readings = (self.read_joints(), self.read_wrenches(), self.read_imu())
        return self.estimator.update(*self._readings)

    def _stabilised_target(self, dt_s: float) -> None:
        """Set the servo target: the blended command, through the stabiliser if there is one."""
        command = self.command if self.blend is None else self.blend.output(self.time_s)
        if self.stabilizer is not None:
            _, wrenches, imu = self._readings
            command = self.stabilizer.update(command, wrenches, imu, self.estimator, dt_s)
        np.clip(command, self.lower, self.upper, out=self.target)

    def _advance_setpoint(self, h_s: float) -> None:
        """Move the servo setpoint towards the target at no more than the velocity limit."""
        step = self.velocity_limit_radps * h_s
        error = self.target - self.setpoint
        if np.any(np.abs(error) > step):
            self.rate_limited_steps += 1
            error = np.clip(error, -step, step)
        self.setpoint += error

    def _apply_pushes(self, h_s: float) -> None:
        """Set the pushes' force and moment on the waist for the sub-step ``h_s`` (s)."""
        data = self.data
        frc = data.xfrc_applied[self._base]
        if not self._pushes:
            frc[:] = 0.0
            return
        force = sum((p.force_at(self.time_s + 0.5 * h_s) for p in self._pushes), np.zeros(3))
        rot = data.xmat[self._base].reshape(3, 3)
        point = data.xpos[self._base] + rot @ self._push_point_b
        frc[:3] = force
        frc[3:] = np.cross(point - data.xipos[self._base], force)

    # --- sensors ------------------------------------------------------------------------
    def read_joints(self) -> JointStateSample:
        data = self.data
        return JointStateSample(self.time_s, self.joint_names, data.qpos[self._qadr].copy(),
                                data.qvel[self._dadr].copy())

    def read_wrenches(self) -> tuple:
        out = []
        for i, frame in enumerate(hrp.FORCE_SENSOR_FRAMES):
            force, torque = self.sensors.ground_wrench(self.data, i)
            out.append(WrenchSample(self.time_s, frame, force, torque))
        return tuple(out)

    def read_imu(self) -> ImuSample:
        quat, gyro, specific_force = self.sensors.imu(self.data)
        return ImuSample(self.time_s, hrp.IMU_FRAME, quat, gyro, specific_force)

    def read_estimate(self) -> tuple:
        """Return ``(ComState, ZmpSample)`` of the sensor-based estimator (world frame)."""
        return self._estimate

    # --- the simulator's truth, for judging ---------------------------------------------
    def ground_truth(self) -> GroundTruth:
        """Return the simulator's state of the robot (never used by the estimator)."""
        mj, data, b = self._mj, self.data, self._base
        mj.mj_subtreeVel(self.model, data)
        rot = data.xmat[b].reshape(3, 3)
        w, x, y, z = data.qpos[3:7]
        try:
            zmp = zmp_of_wrenches(contact_wrenches(self.model, data))
        except ValueError:  # no contact, or contacts that carry no weight
            zmp = np.full(2, np.nan)
        return GroundTruth(self.time_s, data.qpos[0:3].copy(), np.array([x, y, z, w]),
                           data.qvel[0:3].copy(), rot @ data.qvel[3:6],
                           data.subtree_com[b].copy(), data.subtree_linvel[b].copy(), zmp)

    @property
    def fallen(self) -> bool:
        """Whether the waist is lower than ``fall_height_m``."""
        return bool(self.data.qpos[2] < self.fall_height_m)

    def status(self) -> dict:
        est = self.estimator
        out = {'fallen': self.fallen, 'sim_time_s': self.time_s,
               'active_pushes': len(self._pushes), 'rate_limited_steps': self.rate_limited_steps}
        for side, contact, sole in zip(SIDES, est.in_contact, est.sole_position):
            out[f'{side}_contact'] = bool(contact)
            out[f'{side}_sole_x'] = float(sole[0])
            out[f'{side}_sole_y'] = float(sole[1])
        return out


def _check_positive(**values) -> None:
    for name, v in values.items():
        if not (math.isfinite(v) and v > 0.0):
            raise DriverError(f'MujocoDriver: {name} must be finite and > 0, got {v!r}')
