# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The planner's sole rectangle about its centre, ``limits.sole_center_x_m`` ahead of the frame."""
from pathlib import Path

from footstep_planner.config import load_param_file
from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
import hrp3l_description as hrp
import numpy as np
import pytest

C = hrp.FOOT_CENTER_X_M
H = 0.09   # half the nominal width (m)
MUJOCO_YAML = Path(__file__).resolve().parents[1] / 'config' / 'planner_mujoco.yaml'


@pytest.fixture(scope='module')
def planners():
    """Return ``(frame-centred, centre-offset)`` planners, compiled."""
    plain = FootPlacementPlanner()
    offset = FootPlacementPlanner({'limits.sole_center_x_m': C})
    plain.warm_up()
    offset.warm_up()
    return plain, offset


def _state(vel, sole_x=0.0, zmp_x=0.0, com_x=0.0, contacts=(True, True), swing=None):
    return PlannerState(zmp=(zmp_x, 0.0), com=(com_x, 0.0), com_vel=vel,
                        left_sole=(sole_x, H), right_sole=(sole_x, -H), time_s=1.0,
                        left_contact=contacts[0], right_contact=contacts[1],
                        swing_pos=swing)


def test_a_step_plan_is_the_centred_plan_moved_back_to_the_sole_frames(planners):
    plain, offset = planners
    for vel, contacts, swing in (((0.6, 0.2), (True, True), None),
                                 ((-0.6, -0.1), (True, True), None),
                                 ((0.4, 0.1), (True, False), (C, -H, 0.03))):
        centred = plain.replan(_state(vel, sole_x=C, contacts=contacts, swing=swing))
        frame = offset.replan(_state(vel, contacts=contacts,
                                     swing=None if swing is None else (0.0,) + swing[1:]))
        assert len(frame.footsteps) == 3
        for f, c in zip(frame.footsteps, centred.footsteps):
            assert (f.side, f.t_land_s) == (c.side, c.t_land_s)
            assert f.x == pytest.approx(c.x - C, abs=1e-12) and f.y == pytest.approx(c.y)
        np.testing.assert_allclose(frame.zmp_ref, centred.zmp_ref, atol=1e-12)
        np.testing.assert_allclose(frame.com, centred.com, atol=1e-12)
        for a, b in ((frame.left_sole, centred.left_sole), (frame.right_sole, centred.right_sole)):
            np.testing.assert_allclose(a[:, 0], b[:, 0] - C, atol=1e-12)
            np.testing.assert_allclose(a[:, 1:], b[:, 1:], atol=1e-12)
        # the sole trajectories start at the state's sole frames
        assert frame.left_sole[0, 0] == pytest.approx(0.0, abs=1e-12)


def test_the_plan_ends_with_the_com_over_the_real_support_centre(planners):
    _, offset = planners
    plan = offset.replan(_state((0.6, 0.1)))
    last, other = plan.footsteps[2], plan.footsteps[1]
    centre_of_frames = 0.5 * np.array([last.x + other.x, last.y + other.y])
    np.testing.assert_allclose(plan.com[-1], centre_of_frames + (C, 0.0), atol=1e-6)


def _zero_step_or_not(planner, dcm_x: float) -> bool:
    """Return whether a state with the ZMP at 0 and its DCM at ``dcm_x`` (m) gets no step."""
    omega = planner.omega
    com_x = 0.5 * dcm_x
    return not planner.replan(_state((omega * (dcm_x - com_x), 0.0), com_x=com_x)).footsteps


def test_the_zero_step_support_is_the_real_sole_not_one_centred_on_the_frame(planners):
    plain, offset = planners
    # both see a small push as supported, in both directions
    for planner in planners:
        assert _zero_step_or_not(planner, 0.01) and _zero_step_or_not(planner, -0.01)
    # where the frame-centred rectangle and the real one disagree the offset planner
    # follows the real sole: more room ahead (the toe at +0.13 m), less behind (the heel
    # at -0.09 m); find a DCM each way where the two answers differ
    forward = [x for x in np.arange(0.0, 0.3, 0.005) if _zero_step_or_not(offset, x)
               and not _zero_step_or_not(plain, x)]
    backward = [x for x in np.arange(-0.3, 0.0, 0.005) if _zero_step_or_not(plain, x)
                and not _zero_step_or_not(offset, x)]
    assert forward and backward
    assert not [x for x in np.arange(0.0, 0.3, 0.005) if _zero_step_or_not(plain, x)
                and not _zero_step_or_not(offset, x)]
    assert not [x for x in np.arange(-0.3, 0.0, 0.005) if _zero_step_or_not(offset, x)
                and not _zero_step_or_not(plain, x)]


def test_the_offset_is_a_declared_parameter_off_by_default():
    assert load_param_file(MUJOCO_YAML)['limits.sole_center_x_m'] == 0.0
    assert FootPlacementPlanner().params['limits.sole_center_x_m'] == 0.0
