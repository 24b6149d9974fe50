# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
A state estimator from the robot's own sensors: COM and ZMP without the simulator's truth.

For any driver that reads joint encoders, ankle force/torque sensors and a waist IMU (the
MuJoCo robot, later the real one). Each update runs these steps:

1. contact: a foot is in contact when its sensor's normal force exceeds a threshold;
2. attitude: roll and pitch of the waist from the IMU orientation; the heading from the
   stance soles' known heading through the leg kinematics at the first update, then turned
   with the IMU's yaw (a sole may turn as it slides; a gyro's drift over a push recovery's
   seconds is far smaller);
3. position: the stance sole is flat on the floor at a known place (where it landed), so
   the waist sits where the leg kinematics from that sole put it (both soles: the mean);
4. velocity: the stance sole does not move, so the waist's linear velocity is what cancels
   the sole's velocity from the IMU's angular rate and the joint velocities;
5. COM position and velocity by the kinematics of ``hrp3l_description.load_model()``
   (Pinocchio), and the ZMP from the ankle wrenches (the point where their horizontal
   moment vanishes, the paper's measured ZMP);
6. a sole that touches down is placed flat on the floor where the estimate puts it.

Slip and flight (the leg-kinematics-plus-IMU idea of Bloesch et al. 2013, "State estimation
for legged robots", reduced to its switch: a foot whose contact cannot be trusted gets an
unbounded position noise, so the kinematics re-place it instead of it holding the waist):

- a loaded foot whose sensor reads a tangential force beyond ``slip_ratio`` times its normal
  force is at its friction cone's edge: it may slide, so it is not an anchor; while it stays
  in contact its sole is re-placed every update where the kinematics put it;
- with no anchored foot (all sliding, or none in contact: *flight*, ``flight``), the COM
  moves by its momentum: from the last estimate, accelerated by the ground's forces that
  the ankle sensors read, over the mass, and gravity (in flight the ballistic parabola);
  the waist follows through the kinematics, the heading turned by the IMU's yaw;
- a sole landing after a flight is placed where that estimate puts it.

Impacts: at a touchdown the joints' velocities jolt for a few milliseconds (the sole stops,
the servos take the shock), and the kinematic COM velocity of step 4 is off by 0.3-0.9 m/s
(doc/design/mujoco_recovery.md). For ``impact_hold_s`` after a touchdown the COM velocity
is carried by Newton instead (the last estimate, accelerated by the ankle sensors' forces
over the mass and gravity, as in flight), its position still from the kinematics; the
planner's trigger reads the velocity through the DCM.

Velocity innovation limit: with a finite ``velocity_innovation_mps2`` the kinematic COM
velocity corrects Newton's prediction (the last estimate, accelerated by the sensed forces
and gravity) by at most that acceleration times the period: the COM's velocity cannot jump,
only an acceleration the ankle sensors do not see (a push) moves it off Newton, so a jolt
of the joints at an impact is cut to a few centimetres per second while the motion the
forces explain is followed without lag (a complementary filter with a slew limit).

World frame: REP-103, floor at z = 0. SI units throughout (m, m/s, rad, N).
"""
from __future__ import annotations

import math

from footstep_planner.types import ComState, ImuSample, JointStateSample, ZmpSample
import hrp3l_description as hrp
import numpy as np

SIDES = ('left', 'right')
#: standard gravity (m/s^2), what the accelerometer's specific force reads at rest
GRAVITY_MPS2 = 9.80665


def _yaw(rot) -> float:
    """Return the heading (rad) of a rotation matrix's x axis in the floor plane."""
    return math.atan2(rot[1, 0], rot[0, 0])


def _rot_z(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _quat_xyzw_to_matrix(q) -> np.ndarray:
    x, y, z, w = (float(v) for v in q)
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def _cross(a, b) -> np.ndarray:
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


class KinematicEstimator:
    """
    COM and ZMP of the biped from encoders, ankle force sensors and the IMU.

    Starts standing: both soles on the floor where ``hrp3l_description.standing_configuration()``
    puts them.

    Args:
        contact_threshold_n: a sole whose sensor reads more normal force (N) is in contact.
        model: a Pinocchio model of ``hrp3l_description.load_model()`` (loaded if None).
        slip_ratio: a loaded foot whose tangential over normal force (-) exceeds this may
            slide and does not hold the waist; ``inf`` trusts every loaded foot (the
            estimator before slip handling).
        impact_hold_s: for this long (s) after a touchdown the COM velocity comes from the
            sensors' forces (Newton), not from the jolted joint velocities; 0: never.
        velocity_innovation_mps2: the largest COM acceleration (m/s^2) the ankle sensors
            may miss: the kinematic velocity moves Newton's prediction by at most this
            times the period; ``inf``: the kinematic velocity as it is.

    Raises:
        ValueError: a contact threshold that is not finite and > 0 N, a slip ratio <= 0, a
            negative impact hold, a velocity innovation limit that is not > 0.

    """

    def __init__(self, contact_threshold_n: float = 30.0, model=None,
                 slip_ratio: float = 0.7, impact_hold_s: float = 0.0,
                 velocity_innovation_mps2: float = math.inf):
        import pinocchio as pin
        if not (math.isfinite(contact_threshold_n) and contact_threshold_n > 0.0):
            raise ValueError(f'contact_threshold_n must be finite and > 0 N, got '
                             f'{contact_threshold_n!r}')
        if not slip_ratio > 0.0:
            raise ValueError(f'slip_ratio must be > 0, got {slip_ratio!r}')
        if not (math.isfinite(impact_hold_s) and impact_hold_s >= 0.0):
            raise ValueError(f'impact_hold_s must be finite and >= 0 s, got {impact_hold_s!r}')
        if not velocity_innovation_mps2 > 0.0:
            raise ValueError(f'velocity_innovation_mps2 must be > 0, got '
                             f'{velocity_innovation_mps2!r}')
        self.velocity_innovation_mps2 = float(velocity_innovation_mps2)
        self.limited_updates = 0          # updates whose kinematic velocity was limited
        self.slip_ratio = float(slip_ratio)
        self.impact_hold_s = float(impact_hold_s)
        self.impact_updates = 0           # updates whose velocity Newton carried (impacts)
        self._touchdown_s = -math.inf     # the last touchdown's stamp (s)
        self._pin = pin
        self.model = model if model is not None else hrp.load_model()
        self.data = self.model.createData()
        self.contact_threshold_n = float(contact_threshold_n)
        fid = self.model.getFrameId
        self._sole_ids = [fid(f) for f in hrp.SOLE_FRAMES]
        self._sensor_ids = [fid(f) for f in hrp.FORCE_SENSOR_FRAMES]
        self._imu_id = fid(hrp.IMU_FRAME)
        self._q = hrp.standing_configuration()
        self._v = np.zeros(self.model.nv)
        self._relative(hrp.standing_leg_angles(), np.zeros(hrp.N_JOINTS), np.zeros(3))
        # the sole plane in the force-sensor frame (both on the rigid foot): z = this (m)
        p_sensor, r_sensor = self._rel_sensor[0]
        self._sole_z_in_sensor_m = float((r_sensor.T @ (self._rel_sole[0][0] - p_sensor))[2])
        # standing: the waist of standing_configuration() is upright at the origin's x, y
        self.base_rotation = np.eye(3)
        sole_z_m = 0.5 * (self._rel_sole[0][0][2] + self._rel_sole[1][0][2])
        self.base_position = np.array([0.0, 0.0, -sole_z_m])
        self.sole_position = [self.base_position + p for p, _ in self._rel_sole]
        self.sole_yaw = [_yaw(r) for _, r in self._rel_sole]
        for p in self.sole_position:
            p[2] = 0.0
        self.in_contact = [True, True]
        self.anchored = [True, True]      # in contact and trusted not to slide
        self.flight = False               # no foot on the floor
        self.slip_updates = 0             # updates with a loaded foot that may slide
        self.flight_updates = 0           # updates with no foot on the floor
        self.base_velocity = np.zeros(3)  # the waist origin's (m/s, world)
        self._stamp_s = math.nan
        self._yaw_offset = math.nan       # the waist's heading less the IMU's (rad)
        self._mass_kg = float(self._pin.computeTotalMass(self.model))
        self.com = self.base_position + self._com_rel
        self.com_velocity = np.zeros(3)
        self.zmp = self.com[:2].copy()

    def _relative(self, joints, joint_velocities, gyro_base) -> None:
        """Run the leg kinematics with the waist at the origin (the waist frame's view)."""
        pin = self._pin
        q, v = self._q, self._v
        q[:6] = 0.0
        q[6] = 1.0
        q[7:] = joints
        v[:3] = 0.0
        v[3:6] = gyro_base
        v[6:] = joint_velocities
        self._com_rel = pin.centerOfMass(self.model, self.data, q, v, False).copy()
        self._vcom_rel = self.data.vcom[0].copy()
        pin.updateFramePlacements(self.model, self.data)
        oMf = self.data.oMf
        self._rel_sole = [(oMf[i].translation.copy(), oMf[i].rotation.copy())
                          for i in self._sole_ids]
        self._rel_sensor = [(oMf[i].translation.copy(), oMf[i].rotation.copy())
                            for i in self._sensor_ids]
        self._imu_in_base = oMf[self._imu_id].rotation.copy()

    def update(self, joints: JointStateSample, wrenches, imu: ImuSample) -> tuple:
        """
        Estimate the COM state and the ZMP from one set of sensor readings.

        Args:
            joints: encoder positions (rad) and velocities (rad/s), ``JOINT_NAMES`` order.
            wrenches: ``(left, right)`` WrenchSample, the ground on each foot, sensor frames.
            imu: the waist IMU sample (orientation x, y, z, w; gyro rad/s, IMU frame).

        Returns:
            ``(ComState, ZmpSample)`` stamped with the joints' stamp (s), world frame.

        """
        contact = [float(w.force[2]) > self.contact_threshold_n for w in wrenches]
        sliding = [contact[i] and self._at_friction_edge(wrenches[i]) for i in range(2)]
        dt_s = joints.stamp_s - self._stamp_s if math.isfinite(self._stamp_s) else 0.0
        self._stamp_s = joints.stamp_s
        gyro_base = self._imu_in_base @ np.asarray(imu.angular_velocity, dtype=np.float64)
        self._relative(joints.positions, joints.velocities, gyro_base)
        anchors = [i for i in range(2) if contact[i] and self.in_contact[i] and not sliding[i]]
        self.anchored = [i in anchors for i in range(2)]
        self.flight = not any(contact)
        self.slip_updates += any(sliding)
        self.flight_updates += self.flight
        if any(contact[i] and not self.in_contact[i] for i in range(2)):
            self._touchdown_s = joints.stamp_s
        if anchors:
            velocity = self.com_velocity
            self._place_base(imu.orientation_xyzw, anchors)
            self._com_from_base(wrenches, anchors)
            predicted = velocity + self._acceleration(wrenches, contact) * dt_s
            if joints.stamp_s - self._touchdown_s < self.impact_hold_s:
                self.impact_updates += 1
                self.com_velocity = predicted
            else:
                self._limit_innovation(predicted, dt_s)
        else:
            self._dead_reckon(imu, wrenches, contact, max(dt_s, 0.0))
        self._zmp_from_wrenches(wrenches, contact)
        self._touchdowns(contact, anchors)
        stamp = joints.stamp_s
        return (ComState(stamp, self.com.copy(), self.com_velocity.copy()),
                ZmpSample(stamp, np.array([self.zmp[0], self.zmp[1], 0.0])))

    def _limit_innovation(self, predicted, dt_s: float) -> None:
        """Move Newton's ``predicted`` velocity (m/s) toward the kinematic one, rate-limited."""
        if not math.isfinite(self.velocity_innovation_mps2):
            return
        innovation = self.com_velocity - predicted
        limit = self.velocity_innovation_mps2 * max(dt_s, 0.0)
        size = float(np.linalg.norm(innovation))
        if size > limit:
            self.limited_updates += 1
            innovation = innovation * (limit / size)
        self.com_velocity = predicted + innovation

    def _at_friction_edge(self, wrench) -> bool:
        """Return whether a foot's tangential force exceeds ``slip_ratio`` of its normal one."""
        f = wrench.force
        return math.hypot(float(f[0]), float(f[1])) > self.slip_ratio * float(f[2])

    def _tilt_and_imu_yaw(self, imu_quat_xyzw) -> tuple:
        """Return the waist's tilt (heading removed) and the IMU's own heading (rad)."""
        rot_imu = _quat_xyzw_to_matrix(imu_quat_xyzw) @ self._imu_in_base.T
        yaw = _yaw(rot_imu)
        return _rot_z(-yaw) @ rot_imu, yaw

    def _dead_reckon(self, imu, wrenches, contact: list, dt_s: float) -> None:
        """
        Move the COM by its momentum when no foot holds the waist (sliding or flight).

        Newton on the whole robot: the COM accelerates by the ground's forces on the feet
        that touch (their sensors, rotated to the world) over the mass, plus gravity; in
        flight that is the ballistic parabola. The waist follows the COM through the
        kinematics, its attitude from the IMU, the heading turned by the IMU's yaw. (The
        accelerometer is not integrated: in MuJoCo's implicit integration of the servo
        damping its reading departs from the motion by up to 0.5 m/s^2 while the legs
        move; doc/design/mujoco_recovery.md.)
        """
        tilt, imu_yaw = self._tilt_and_imu_yaw(imu.orientation_xyzw)
        self.com_velocity = self.com_velocity + self._acceleration(wrenches, contact) * dt_s
        self.com = self.com + self.com_velocity * dt_s
        if not math.isfinite(self._yaw_offset):
            self._yaw_offset = _yaw(self.base_rotation) - imu_yaw
        self.base_rotation = _rot_z(imu_yaw + self._yaw_offset) @ tilt
        self.base_position = self.com - self.base_rotation @ self._com_rel
        self.base_velocity = self.com_velocity - self.base_rotation @ self._vcom_rel

    def _acceleration(self, wrenches, contact: list) -> np.ndarray:
        """Return the COM's acceleration (3,) m/s^2: the feet's sensed forces / mass + gravity."""
        force = np.zeros(3)
        for i in range(2):
            if contact[i]:
                force += self.base_rotation @ self._rel_sensor[i][1] @ np.asarray(
                    wrenches[i].force, dtype=np.float64)
        accel = force / self._mass_kg
        accel[2] -= GRAVITY_MPS2
        return accel

    def _place_base(self, imu_quat_xyzw, stance: list) -> None:
        """Place the waist: attitude from the IMU and the stance soles, then position (2-3)."""
        tilt, imu_yaw = self._tilt_and_imu_yaw(imu_quat_xyzw)
        if not math.isfinite(self._yaw_offset):
            # heading, once: a turn about the vertical adds to every heading, so the waist's
            # is what turns the tilted waist's view of the stance sole onto the sole's known
            # heading; then the IMU's heading change (a sole may turn as it slides)
            yaws = [self.sole_yaw[i] - _yaw(tilt @ self._rel_sole[i][1]) for i in stance]
            yaw = math.atan2(sum(math.sin(a) for a in yaws), sum(math.cos(a) for a in yaws))
            self._yaw_offset = yaw - imu_yaw
        self.base_rotation = _rot_z(imu_yaw + self._yaw_offset) @ tilt
        positions = [self.sole_position[i] - self.base_rotation @ self._rel_sole[i][0]
                     for i in stance]
        self.base_position = sum(positions) / len(positions)

    def _com_from_base(self, wrenches, stance: list) -> None:
        """Set the COM state from the waist and its velocity from the stance soles (4-5)."""
        rot = self.base_rotation
        self.com = self.base_position + rot @ self._com_rel
        pin = self._pin
        frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        # with the waist's linear velocity zero, the point of a stance sole under its centre
        # of pressure would move at u (waist frame); a sole rocks about that point rather
        # than about its origin, so it is the point held still: the waist moves at -u
        # (the mean over the stance soles, weighted by their normal forces)
        drift = np.zeros(3)
        total_n = 0.0
        for i in stance:
            vel = pin.getFrameVelocity(self.model, self.data, self._sole_ids[i], frame)
            lever = self._cop_rel(i, wrenches[i]) - self._rel_sole[i][0]
            weight_n = float(wrenches[i].force[2])
            drift += weight_n * (vel.linear + _cross(vel.angular, lever))
            total_n += weight_n
        self.base_velocity = -rot @ (drift / total_n)
        self.com_velocity = rot @ self._vcom_rel + self.base_velocity

    def _cop_rel(self, i: int, wrench) -> np.ndarray:
        """Return foot ``i``'s centre of pressure on its sole plane (m, waist frame)."""
        f, tau = wrench.force, wrench.torque
        d = self._sole_z_in_sensor_m
        cop_s = np.array([(d * f[0] - tau[1]) / f[2], (tau[0] + d * f[1]) / f[2], d])
        p_rel, r_rel = self._rel_sensor[i]
        return p_rel + r_rel @ cop_s

    def _zmp_from_wrenches(self, wrenches, contact: list) -> None:
        """Set the ZMP: the point of z = 0 where the feet's horizontal moment vanishes (5)."""
        force = np.zeros(3)
        moment = np.zeros(3)
        for i, wrench in enumerate(wrenches):
            if not contact[i]:
                continue
            p_rel, r_rel = self._rel_sensor[i]
            rot = self.base_rotation @ r_rel
            origin = self.base_position + self.base_rotation @ p_rel
            f = rot @ np.asarray(wrench.force, dtype=np.float64)
            force += f
            moment += rot @ np.asarray(wrench.torque, dtype=np.float64) + _cross(origin, f)
        if force[2] > 1e-6:
            self.zmp = np.array([-moment[1] / force[2], moment[0] / force[2]])
        else:
            self.zmp = self.com[:2].copy()  # nothing on the floor: the ZMP is undefined

    def _touchdowns(self, contact: list, anchors: list) -> None:
        """
        Place the soles that do not hold the waist where the estimate puts them (step 6).

        A sole that lands (after a step or a flight) and one that may slide while in
        contact are re-placed flat on the floor where the kinematics from the estimated
        waist put them; an anchored sole stays where it is.
        """
        for i in range(2):
            if contact[i] and i not in anchors:
                p_rel, r_rel = self._rel_sole[i]
                self.sole_position[i] = self.base_position + self.base_rotation @ p_rel
                self.sole_position[i][2] = 0.0
                self.sole_yaw[i] = _yaw(self.base_rotation @ r_rel)
            self.in_contact[i] = contact[i]
