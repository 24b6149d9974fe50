# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The simulated robot's sensors: ankle force/torque sensors and the waist IMU.

MuJoCo's ``force`` / ``torque`` sensors at a site report the wrench the parent body exerts
on the site's body, in the site frame, about the site. The ankle sensor's site is on the
foot (the child of the ankle roll joint) at the ``lfsensor`` / ``rfsensor`` pose, so the
foot's own weight sits between that wrench and the ground. The project's convention is the
wrench the *ground* exerts on the foot; the static balance of the foot gives it:
``f_ground = -f_parent - m_foot g`` and ``tau_ground = -tau_parent - (c_foot - o) x m_foot g``
(the foot's inertial forces, felt in swing, are not compensated, as on a calibrated real
sensor). The IMU is MuJoCo's ``framequat``, ``gyro`` and ``accelerometer`` at ``imu_link``:
orientation (x, y, z, w), angular velocity (rad/s) and specific force (m/s^2, +g up at rest)
in the IMU frame. :func:`contact_wrenches` reads MuJoCo's own contact forces, the truth the
sensors are judged against.
"""
from __future__ import annotations

from footstep_planner.bridge.drivers.mujoco.model import FOOT_BODIES, FORCE_SITES, IMU_SITE
import hrp3l_description as hrp
import numpy as np

SIDES = ('left', 'right')


def _cross(a, b) -> np.ndarray:
    # np.cross is slow on single 3-vectors (doc/design/mujoco.md)
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def add_sensors(spec) -> None:
    """
    Add the ankle force/torque sensors and the IMU to a spec from ``model.build_spec``.

    Args:
        spec: the ``mujoco.MjSpec`` to extend (its sites must exist).

    """
    import mujoco
    kinds = mujoco.mjtSensor
    wanted = [(f'{site}_force', kinds.mjSENS_FORCE, site) for site in FORCE_SITES]
    wanted += [(f'{site}_torque', kinds.mjSENS_TORQUE, site) for site in FORCE_SITES]
    wanted += [('imu_quat', kinds.mjSENS_FRAMEQUAT, IMU_SITE),
               ('imu_gyro', kinds.mjSENS_GYRO, IMU_SITE),
               ('imu_acc', kinds.mjSENS_ACCELEROMETER, IMU_SITE)]
    for name, kind, site in wanted:
        sensor = spec.add_sensor()
        sensor.name = name
        sensor.type = kind
        sensor.objtype = mujoco.mjtObj.mjOBJ_SITE
        sensor.objname = site


class SensorReader:
    """
    Read the sensors of a compiled model out of ``MjData`` (after ``mj_forward``).

    Args:
        model: the ``mujoco.MjModel`` built with :func:`add_sensors`.

    """

    def __init__(self, model):
        import mujoco
        self.model = model
        gravity = np.asarray(model.opt.gravity, dtype=np.float64)

        def slot(name):
            sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, name)
            adr = int(model.sensor_adr[sid])
            return slice(adr, adr + int(model.sensor_dim[sid]))

        self._force = [slot(f'{s}_force') for s in FORCE_SITES]
        self._torque = [slot(f'{s}_torque') for s in FORCE_SITES]
        self._quat, self._gyro, self._acc = slot('imu_quat'), slot('imu_gyro'), slot('imu_acc')
        self._sites = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, s)
                       for s in FORCE_SITES]
        self._feet = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, b)
                      for b in FOOT_BODIES]
        self._foot_weight_n = [model.body_mass[b] * gravity for b in self._feet]

    def ground_wrench(self, data, index: int) -> tuple:
        """
        Return the wrench the ground exerts on foot ``index`` (0 left, 1 right).

        Returns:
            ``(force (3,) N, torque (3,) N m)`` in the sensor frame, about its origin.

        """
        rot = data.site_xmat[self._sites[index]].reshape(3, 3)
        origin = data.site_xpos[self._sites[index]]
        weight = self._foot_weight_n[index]
        lever = data.xipos[self._feet[index]] - origin
        force_w = -(rot @ data.sensordata[self._force[index]]) - weight
        torque_w = -(rot @ data.sensordata[self._torque[index]]) - _cross(lever, weight)
        return rot.T @ force_w, rot.T @ torque_w

    def imu(self, data) -> tuple:
        """
        Return the IMU's reading.

        Returns:
            ``(quaternion x, y, z, w (4,), gyro (3,) rad/s, specific force (3,) m/s^2)``.

        """
        w, x, y, z = data.sensordata[self._quat]
        return (np.array([x, y, z, w]), data.sensordata[self._gyro].copy(),
                data.sensordata[self._acc].copy())


def contact_wrenches(model, data) -> dict:
    """
    Sum MuJoCo's contact forces on each sole box, the ground truth for the sensors.

    Args:
        model: the compiled model.
        data: its ``MjData`` after ``mj_forward`` (or a step).

    Returns:
        ``{side: (force (3,) N, moment (3,) N m about the world origin)}``, world frame, for
        the soles touching the floor.

    """
    import mujoco
    boxes = {mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f'{s}_box'): side
             for s, side in zip(hrp.SOLE_FRAMES, SIDES)}
    out: dict = {}
    local = np.zeros(6)
    for i in range(data.ncon):
        contact = data.contact[i]
        side = boxes.get(contact.geom2, boxes.get(contact.geom1))
        if side is None:
            continue
        mujoco.mj_contactForce(model, data, i, local)
        # local[:3] is the force geom1 exerts on geom2, in the contact frame (rows = axes)
        force = contact.frame.reshape(3, 3).T @ local[:3]
        if contact.geom1 in boxes:
            force = -force
        f_sum, m_sum = out.get(side, (np.zeros(3), np.zeros(3)))
        out[side] = (f_sum + force, m_sum + _cross(contact.pos, force))
    return out


def zmp_of_wrenches(wrenches: dict) -> np.ndarray:
    """
    Return the ZMP (2,) m on the floor z = 0 of world wrenches about the origin.

    Args:
        wrenches: ``{side: (force (3,) N, moment (3,) N m about the world origin)}``.

    Raises:
        ValueError: nothing pushes on the floor.

    """
    force = sum((f for f, _ in wrenches.values()), np.zeros(3))
    moment = sum((m for _, m in wrenches.values()), np.zeros(3))
    if force[2] <= 1e-6:
        raise ValueError('no vertical contact force: the ZMP is undefined')
    return np.array([-moment[1] / force[2], moment[0] / force[2]])
