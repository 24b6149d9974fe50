# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The MuJoCo model generated from the URDF against Pinocchio's model of the same URDF."""
from footstep_planner.bridge.drivers.mujoco import model as mjmodel
import hrp3l_description as hrp
import mujoco
import numpy as np
import pinocchio as pin
import pytest


@pytest.fixture(scope='module')
def models():
    return mjmodel.build_model(), hrp.load_model()


def _random_configurations(pin_model, count: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    lower, upper, _ = hrp.joint_limits(pin_model)
    for _ in range(count):
        q = np.empty(7 + hrp.N_JOINTS)
        q[:3] = rng.uniform(-1.0, 1.0, 3)
        quat = rng.standard_normal(4)
        q[3:7] = quat / np.linalg.norm(quat)
        q[7:] = rng.uniform(lower, upper)
        yield q


def _body(model, name):
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)


def test_mass_and_com_agree_with_pinocchio_over_random_configurations(models):
    mj_model, pin_model = models
    data, pin_data = mujoco.MjData(mj_model), pin_model.createData()
    assert mujoco.mj_getTotalmass(mj_model) == pytest.approx(hrp.TOTAL_MASS_KG, abs=1e-12)
    base = _body(mj_model, hrp.BASE_LINK)
    for q in _random_configurations(pin_model, 21):
        data.qpos[:] = mjmodel.qpos_from_pinocchio(mj_model, q)
        mujoco.mj_kinematics(mj_model, data)
        mujoco.mj_comPos(mj_model, data)
        com = pin.centerOfMass(pin_model, pin_data, q)
        np.testing.assert_allclose(data.subtree_com[base], com, atol=1e-12)


@pytest.mark.parametrize('frame', hrp.SOLE_FRAMES + hrp.FORCE_SENSOR_FRAMES + (hrp.IMU_FRAME,))
def test_frames_agree_with_pinocchio_over_random_configurations(models, frame):
    mj_model, pin_model = models
    data, pin_data = mujoco.MjData(mj_model), pin_model.createData()
    body, fid = _body(mj_model, frame), pin_model.getFrameId(frame)
    for q in _random_configurations(pin_model, 21, seed=1):
        data.qpos[:] = mjmodel.qpos_from_pinocchio(mj_model, q)
        mujoco.mj_kinematics(mj_model, data)
        pin.framesForwardKinematics(pin_model, pin_data, q)
        pose = pin_data.oMf[fid]
        np.testing.assert_allclose(data.xpos[body], pose.translation, atol=1e-12)
        np.testing.assert_allclose(data.xmat[body].reshape(3, 3), pose.rotation, atol=1e-12)


def test_force_sensor_sites_sit_on_the_feet_at_the_sensor_frames(models):
    mj_model, _ = models
    data = mujoco.MjData(mj_model)
    data.qpos[:] = mjmodel.standing_qpos(mj_model)
    mujoco.mj_kinematics(mj_model, data)
    for site, foot, frame in zip(mjmodel.FORCE_SITES, mjmodel.FOOT_BODIES,
                                 hrp.FORCE_SENSOR_FRAMES):
        sid = mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_SITE, site)
        assert mj_model.site_bodyid[sid] == _body(mj_model, foot)
        np.testing.assert_allclose(data.site_xpos[sid], data.xpos[_body(mj_model, frame)],
                                   atol=1e-12)


def test_standing_soles_sit_on_the_floor_and_only_they_collide(models):
    mj_model, _ = models
    data = mujoco.MjData(mj_model)
    data.qpos[:] = mjmodel.standing_qpos(mj_model)
    mujoco.mj_forward(mj_model, data)
    colliding = []
    for g in range(mj_model.ngeom):
        name = mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_GEOM, g)
        if mj_model.geom_contype[g] or mj_model.geom_conaffinity[g]:
            colliding.append(name)
        assert mj_model.geom_friction[g][0] >= 0.8
    assert sorted(colliding) == ['floor', 'l_sole_box', 'r_sole_box']
    for sole in hrp.SOLE_FRAMES:
        gid = mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_GEOM, f'{sole}_box')
        half = mj_model.geom_size[gid]
        np.testing.assert_allclose(2.0 * half[:2], [hrp.FOOT_LENGTH_M, hrp.FOOT_WIDTH_M])
        centre = data.geom_xpos[gid]
        assert centre[2] - half[2] == pytest.approx(0.0, abs=1e-12)  # bottom face at z = 0
        sole = data.xpos[_body(mj_model, sole)]
        assert centre[0] - sole[0] == pytest.approx(hrp.FOOT_CENTER_X_M, abs=1e-12)
        # the two soles do not collide with each other
        assert (mj_model.geom_contype[gid] & mj_model.geom_conaffinity[gid]) == 0


def test_servos_armature_and_time_step(models):
    mj_model, _ = models
    assert mj_model.opt.timestep <= 0.001
    ids = mjmodel.actuator_ids(mj_model)
    np.testing.assert_allclose(mj_model.actuator_forcerange[ids],
                               [[-hrp.EFFORT_LIMIT_NM, hrp.EFFORT_LIMIT_NM]] * hrp.N_JOINTS)
    np.testing.assert_allclose(mj_model.actuator_gainprm[ids, 0], 6000.0)
    np.testing.assert_allclose(mj_model.dof_armature[mjmodel.joint_dof_addresses(mj_model)], 0.1)


def test_options_reshape_the_soles_and_the_friction():
    opt = mjmodel.ModelOptions(sole_length_m=0.25, sole_width_m=0.1, friction=1.1)
    m = mjmodel.build_model(opt)
    gid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, 'l_sole_box')
    np.testing.assert_allclose(2.0 * m.geom_size[gid][:2], [0.25, 0.1])
    assert m.geom_friction[gid][0] == pytest.approx(1.1)
