# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""AnchoredKinematics: world placement from the anchor sole, landing and lift-off."""
from footstep_planner.bridge.drivers.mock.kinematics import AnchoredKinematics
import hrp3l_description as hrp
import numpy as np
import pinocchio as pin
import pytest


def test_standing_matches_pinocchio_on_the_standing_configuration(model):
    kin = AnchoredKinematics(model=model)
    data = model.createData()
    q = hrp.standing_configuration()
    pin.framesForwardKinematics(model, data, q)
    np.testing.assert_allclose(kin.com, pin.centerOfMass(model, data, q), atol=1e-12)
    for side, frame in zip(('left', 'right'), hrp.SOLE_FRAMES):
        np.testing.assert_allclose(kin.sole[side].translation,
                                   data.oMf[model.getFrameId(frame)].translation, atol=1e-12)
    assert kin.in_contact == {'left': True, 'right': True}
    assert len(kin.soles_in_contact()) == 2


def lifted(side_offset, dz):
    # hip, knee, ankle pitch of one leg: a symmetric bend shortens it, the sole stays flat
    q = hrp.standing_leg_angles()
    q[side_offset + 2] -= dz
    q[side_offset + 3] += 2 * dz
    q[side_offset + 4] -= dz
    return q


def test_lift_off_and_landing_of_the_free_sole(model):
    kin = AnchoredKinematics(contact_height_m=0.005, model=model)
    com0 = kin.com.copy()
    assert kin.update(lifted(6, 0.1))              # the right leg shortens: lift-off
    assert kin.in_contact == {'left': True, 'right': False} and kin.anchor == 'left'
    assert kin.sole['right'].translation[2] > 0.005
    np.testing.assert_allclose(kin.sole['left'].translation, [0.0, 0.09, 0.0], atol=1e-12)
    assert kin.com[2] == pytest.approx(com0[2], abs=0.05)
    assert kin.update(hrp.standing_leg_angles())   # back down: it lands
    assert kin.in_contact == {'left': True, 'right': True}
    np.testing.assert_allclose(kin.contact_pose['right'].translation, [0.0, -0.09, 0.0],
                               atol=1e-9)


def test_the_anchor_passes_to_the_other_sole_when_it_lifts(model):
    kin = AnchoredKinematics(contact_height_m=0.005, model=model)
    assert kin.update(lifted(0, 0.1))               # the left (anchor) leg shortens
    assert kin.anchor == 'right' and kin.in_contact == {'left': False, 'right': True}
    np.testing.assert_allclose(kin.sole['right'].translation, [0.0, -0.09, 0.0], atol=1e-12)
    assert kin.sole['left'].translation[2] > 0.005
    assert not kin.update(lifted(0, 0.1))           # nothing changes: no event
