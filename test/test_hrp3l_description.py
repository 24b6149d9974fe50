# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The HRP3L-JSK URDF: loads with Pinocchio, matches the paper's Table II, is physical."""
import os
import shutil
import xml.etree.ElementTree as ET

from footstep_planner import resources
import hrp3l_description as hrp
import numpy as np
import pinocchio as pin
import pytest


def test_structure(model):
    assert model.nq == 19 and model.nv == 18
    assert list(model.names)[2:] == list(hrp.JOINT_NAMES)
    assert model.frames[model.getFrameId('base_link')].parentJoint == 1  # the free flyer
    for frame in ('imu_link', 'lfsensor', 'rfsensor', 'l_sole', 'r_sole'):
        assert model.existFrame(frame), frame


def test_total_mass(model):
    assert pin.computeTotalMass(model) == pytest.approx(hrp.TOTAL_MASS_KG, abs=1e-9)


def test_com_height_and_soles_in_standing_posture(model):
    data = model.createData()
    q = hrp.standing_configuration()
    assert pin.isNormalized(model, q)
    com = pin.centerOfMass(model, data, q)
    assert com[2] == pytest.approx(hrp.NOMINAL_COM_HEIGHT_M, abs=1e-6)
    assert abs(com[0]) < 1e-6 and abs(com[1]) < 1e-9
    pin.framesForwardKinematics(model, data, q)
    for frame, side in (('l_sole', 1.0), ('r_sole', -1.0)):
        pose = data.oMf[model.getFrameId(frame)]
        np.testing.assert_allclose(pose.translation, [0.0, side * hrp.HIP_OFFSET_Y_M, 0.0],
                                   atol=1e-12)
        np.testing.assert_allclose(pose.rotation, np.eye(3), atol=1e-12)  # flat, REP-120


def test_link_lengths(model):
    data = model.createData()
    q = pin.neutral(model)
    rng = np.random.default_rng(1)
    q[7:] = rng.uniform(-0.5, 0.5, 12)
    pin.forwardKinematics(model, data, q)
    for side in 'lr':
        hip = data.oMi[model.getJointId(f'{side}_hip_pitch')].translation
        knee = data.oMi[model.getJointId(f'{side}_knee_pitch')].translation
        ankle = data.oMi[model.getJointId(f'{side}_ankle_pitch')].translation
        assert np.linalg.norm(knee - hip) == pytest.approx(hrp.THIGH_LENGTH_M, abs=1e-12)
        assert np.linalg.norm(ankle - knee) == pytest.approx(hrp.SHANK_LENGTH_M, abs=1e-12)
        for a, b in (('hip_yaw', 'hip_pitch'), ('ankle_pitch', 'ankle_roll')):
            pa = data.oMi[model.getJointId(f'{side}_{a}')].translation
            pb = data.oMi[model.getJointId(f'{side}_{b}')].translation
            assert np.linalg.norm(pa - pb) < 1e-12  # intersecting axes


def test_limits(model):
    lower, upper, velocity = hrp.joint_limits(model)
    assert np.all(lower < upper)
    np.testing.assert_allclose(velocity, np.deg2rad(1000.0), rtol=1e-4)
    np.testing.assert_allclose(model.effortLimit[6:], hrp.EFFORT_LIMIT_NM)
    stand = hrp.standing_leg_angles()
    assert np.all((lower < stand) & (stand < upper))
    # right leg mirrors the left in yaw and roll, equals it in pitch
    np.testing.assert_allclose(lower[6:8], -upper[0:2])
    np.testing.assert_allclose(lower[8:], lower[2:6])


def test_inertias_physical(model):
    for inertia in model.inertias[1:]:
        assert inertia.mass >= 0.0
        if inertia.mass == 0.0:   # a massless frame link carries no inertia
            continue
        eig = np.linalg.eigvalsh(inertia.inertia)
        assert np.all(eig > 0.0)
        a, b, c = eig                 # ascending: the one triangle inequality that can fail
        assert a + b >= c


def test_urdf_xml_declares_every_joint_limit():
    root = ET.parse(hrp.urdf_path()).getroot()
    revolute = [j for j in root.iter('joint') if j.get('type') == 'revolute']
    assert sorted(j.get('name') for j in revolute) == sorted(hrp.JOINT_NAMES)
    for j in revolute:
        lim = j.find('limit')
        assert float(lim.get('effort')) == 300.0


def test_found_from_an_install(tmp_path, monkeypatch):
    """With the source-tree copies hidden, the URDF comes from share/footstep_planner/urdf."""
    prefix = tmp_path / 'install'
    share = prefix / 'share' / 'footstep_planner' / 'urdf'
    share.mkdir(parents=True)
    shutil.copy(hrp.urdf_path(), share / hrp.URDF_FILE)
    marker = prefix / 'share' / 'ament_index' / 'resource_index' / 'packages'
    marker.mkdir(parents=True)
    (marker / 'footstep_planner').write_text('')
    monkeypatch.setattr(hrp, '_PACKAGE_URDF', tmp_path / 'missing' / hrp.URDF_FILE)
    monkeypatch.setattr(resources, '_SOURCE_ROOT', tmp_path / 'missing')
    monkeypatch.setenv('AMENT_PREFIX_PATH', str(prefix) + os.pathsep
                       + os.environ.get('AMENT_PREFIX_PATH', ''))
    assert hrp.urdf_path() == share / hrp.URDF_FILE
    assert pin.computeTotalMass(hrp.load_model()) == pytest.approx(53.0)


def test_missing_everywhere_is_a_clear_error(tmp_path, monkeypatch):
    monkeypatch.setattr(hrp, '_PACKAGE_URDF', tmp_path / 'missing' / hrp.URDF_FILE)
    monkeypatch.setattr(resources, '_SOURCE_ROOT', tmp_path / 'missing')
    monkeypatch.setenv('AMENT_PREFIX_PATH', str(tmp_path / 'nowhere'))
    with pytest.raises(FileNotFoundError, match='hrp3l_jsk.urdf'):
        hrp.urdf_path()


def test_hip_below_com_leaves_room_for_steps(model):
    data = model.createData()
    q = hrp.standing_configuration()
    pin.forwardKinematics(model, data, q)
    hip_z = data.oMi[model.getJointId('l_hip_pitch')].translation[2]
    assert hrp.NOMINAL_COM_HEIGHT_M - hip_z == pytest.approx(0.1, abs=0.005)
