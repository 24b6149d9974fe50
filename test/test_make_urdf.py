# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The URDF generator: the file in the tree is its output; the solved waist COM is right."""
import hrp3l_description as hrp
from hrp3l_description import make_urdf
import numpy as np
import pinocchio as pin
import pytest


def test_urdf_file_is_what_the_generator_writes():
    assert hrp.urdf_path().read_text() == make_urdf.urdf_text()


def test_main_writes_a_loadable_urdf(tmp_path):
    path = tmp_path / 'robot.urdf'
    assert make_urdf.main([str(path)]) == 0
    model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    data = model.createData()
    com = pin.centerOfMass(model, data, hrp.standing_configuration())
    np.testing.assert_allclose(com, [0.0, 0.0, hrp.NOMINAL_COM_HEIGHT_M], atol=1e-9)


def test_leg_masses_add_up():
    legs = 2 * sum(link[1] for link in make_urdf.LEG_LINKS)
    assert legs + make_urdf.WAIST_MASS_KG == pytest.approx(hrp.TOTAL_MASS_KG)
