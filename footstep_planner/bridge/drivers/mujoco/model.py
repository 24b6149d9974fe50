# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The HRP3L-JSK MuJoCo model, generated at run time from the project's URDF.

``build_model`` reads ``hrp3l_description.urdf_path()`` into a ``mujoco.MjSpec`` and adds
what the URDF lacks for rigid-body simulation: a free joint on ``base_link`` (else MuJoCo
welds the waist to the world), the static frames kept as bodies (``fusestatic`` off, so the
sole, force-sensor and IMU frames survive), a floor, one collision box per sole (the only
geometry that touches the floor), position servos on the 12 joints with the URDF's effort
limit, joint armature, and sites for the IMU and the ankle force/torque sensors. World
frame: REP-103, z up, the floor at z = 0. Lengths in m, masses in kg, forces in N.
"""
from __future__ import annotations

from dataclasses import dataclass

import hrp3l_description as hrp
import numpy as np

#: the sole boxes' thickness (m): only their bottom face touches the floor
SOLE_BOX_THICKNESS_M = 0.02
#: the MuJoCo compiler options the URDF needs, inserted as the URDF's ``<mujoco>`` element
_URDF_COMPILER = '<mujoco><compiler fusestatic="false" discardvisual="true"/></mujoco>'
#: collision bits: the floor collides with the soles, the soles not with each other
_FLOOR_BITS = (1, 1)    # (contype, conaffinity)
_SOLE_BITS = (2, 1)
#: names of the sites the driver reads
IMU_SITE = 'imu'
FORCE_SITES = ('l_ft', 'r_ft')
FOOT_BODIES = ('l_foot_link', 'r_foot_link')


@dataclass(frozen=True)
class ModelOptions:
    """
    What the generated model is made of (SI units; defaults: the feasibility study's).

    ``timestep_s`` is MuJoCo's integration step; ``servo_kp_nm_per_rad`` and
    ``servo_kv_nms_per_rad`` the position servos' stiffness and damping; ``armature_kgm2``
    the reflected rotor inertia added to each joint; the sole box is
    ``sole_length_m`` x ``sole_width_m`` centred ``sole_center_x_m`` ahead of the ankle.
    """

    timestep_s: float = 0.001
    friction: float = 0.8
    servo_kp_nm_per_rad: float = 6000.0
    servo_kv_nms_per_rad: float = 60.0
    effort_limit_nm: float = hrp.EFFORT_LIMIT_NM
    armature_kgm2: float = 0.1
    sole_length_m: float = hrp.FOOT_LENGTH_M
    sole_width_m: float = hrp.FOOT_WIDTH_M
    sole_center_x_m: float = hrp.FOOT_CENTER_X_M
    gravity_mps2: float = 9.80665


def urdf_spec():
    """
    Return the URDF parsed into a ``mujoco.MjSpec`` with the static frames kept as bodies.

    Returns:
        mujoco.MjSpec: the robot as the URDF describes it, waist not yet free.

    """
    import mujoco
    text = hrp.urdf_path().read_text()
    head = '<robot name="hrp3l_jsk">'
    if head not in text:
        raise ValueError(f'{hrp.urdf_path()}: no {head} element to add the compiler options to')
    return mujoco.MjSpec.from_string(text.replace(head, head + _URDF_COMPILER, 1))


def _add_floor_and_options(spec, opt: ModelOptions) -> None:
    """Add the floor plane and set the integrator, the time step and gravity."""
    import mujoco
    spec.option.timestep = opt.timestep_s
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.gravity = [0.0, 0.0, -opt.gravity_mps2]
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    floor = spec.worldbody.add_geom()
    floor.name = 'floor'
    floor.type = mujoco.mjtGeom.mjGEOM_PLANE
    floor.size = [0.0, 0.0, 1.0]     # infinite plane (rendering grid spacing 1 m)
    floor.contype, floor.conaffinity = _FLOOR_BITS
    floor.friction = [opt.friction, 0.005, 0.0001]


def _add_soles(spec, opt: ModelOptions) -> None:
    """Add a massless collision box under each REP-120 sole frame, bottom face at z = 0."""
    import mujoco
    for sole in hrp.SOLE_FRAMES:
        box = spec.body(sole).add_geom()
        box.name = f'{sole}_box'
        box.type = mujoco.mjtGeom.mjGEOM_BOX
        box.size = [0.5 * opt.sole_length_m, 0.5 * opt.sole_width_m,
                    0.5 * SOLE_BOX_THICKNESS_M]
        box.pos = [opt.sole_center_x_m, 0.0, 0.5 * SOLE_BOX_THICKNESS_M]
        box.mass = 0.0
        box.contype, box.conaffinity = _SOLE_BITS
        box.friction = [opt.friction, 0.005, 0.0001]


def _add_servos(spec, opt: ModelOptions) -> None:
    """Add armature and a force-limited position servo to each of the 12 joints."""
    import mujoco
    for name in hrp.JOINT_NAMES:
        joint = spec.joint(name)
        joint.armature = opt.armature_kgm2
        act = spec.add_actuator()
        act.name = name
        act.target = name
        act.trntype = mujoco.mjtTrn.mjTRN_JOINT
        act.set_to_position(kp=opt.servo_kp_nm_per_rad, kv=opt.servo_kv_nms_per_rad)
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [-opt.effort_limit_nm, opt.effort_limit_nm]


def _add_sensor_sites(spec) -> None:
    """
    Add the IMU site on ``imu_link`` and a force/torque site on each foot body.

    The force sites sit on the foot links (the child of the ankle roll joint) at the pose of
    ``lfsensor`` / ``rfsensor``: MuJoCo reports a body's interaction with its parent, and the
    sensor frames are massless static bodies with nothing of their own to measure.
    """
    spec.body(hrp.IMU_FRAME).add_site().name = IMU_SITE
    for foot, frame, site in zip(FOOT_BODIES, hrp.FORCE_SENSOR_FRAMES, FORCE_SITES):
        sensor_body = spec.body(frame)
        added = spec.body(foot).add_site()
        added.name = site
        added.pos = list(sensor_body.pos)
        added.quat = list(sensor_body.quat)


def build_spec(options: ModelOptions | None = None):
    """
    Build the simulation spec of HRP3L-JSK from its URDF (not compiled).

    Args:
        options: what the model is made of; the defaults when None.

    Returns:
        mujoco.MjSpec: the robot with a free waist, floor, soles, servos and sensor sites.

    """
    opt = options if options is not None else ModelOptions()
    spec = urdf_spec()
    spec.body(hrp.BASE_LINK).add_freejoint().name = 'root'
    _add_floor_and_options(spec, opt)
    _add_soles(spec, opt)
    _add_servos(spec, opt)
    _add_sensor_sites(spec)
    return spec


def build_model(options: ModelOptions | None = None):
    """
    Compile the HRP3L-JSK simulation model.

    Args:
        options: what the model is made of; the defaults when None.

    Returns:
        mujoco.MjModel: the compiled model.

    """
    return build_spec(options).compile()


def standing_qpos(model) -> np.ndarray:
    """
    Return MuJoCo's ``qpos`` of ``hrp3l_description.standing_configuration()``.

    Args:
        model: a model from :func:`build_model`.

    Returns:
        (nq,) array: waist position (m) and quaternion (w, x, y, z), then the joint angles
        (rad) at their MuJoCo addresses.

    """
    q_pin = hrp.standing_configuration()
    return qpos_from_pinocchio(model, q_pin)


def qpos_from_pinocchio(model, q_pin) -> np.ndarray:
    """
    Convert a Pinocchio configuration of ``hrp3l_description.load_model()`` to ``qpos``.

    Args:
        model: a model from :func:`build_model`.
        q_pin: (19,) waist position (m), quaternion (x, y, z, w), 12 joints (rad).

    Returns:
        (nq,) array in MuJoCo's layout (quaternion w, x, y, z; joints by name).

    """
    q_pin = np.asarray(q_pin, dtype=np.float64)
    qpos = np.zeros(model.nq)
    qpos[0:3] = q_pin[0:3]
    qpos[3] = q_pin[6]
    qpos[4:7] = q_pin[3:6]
    qpos[joint_qpos_addresses(model)] = q_pin[7:]
    return qpos


def joint_qpos_addresses(model) -> np.ndarray:
    """Return the ``qpos`` indices (12,) of the joints in ``JOINT_NAMES`` order."""
    import mujoco
    return np.array([model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)]
                     for n in hrp.JOINT_NAMES])


def joint_dof_addresses(model) -> np.ndarray:
    """Return the ``qvel`` indices (12,) of the joints in ``JOINT_NAMES`` order."""
    import mujoco
    return np.array([model.jnt_dofadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)]
                     for n in hrp.JOINT_NAMES])


def actuator_ids(model) -> np.ndarray:
    """Return the actuator indices (12,) of the servos in ``JOINT_NAMES`` order."""
    import mujoco
    return np.array([mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, n)
                     for n in hrp.JOINT_NAMES])
