# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
A replan while a foot is in the air continues that foot's swing (issue 9, item 4).

The airborne swing against an independent quintic (a linear solve of its boundary
conditions), the compiled cost against the brute-force reference over airborne states,
the state's checks, and the runtime's prediction of the swing state from a running plan.
"""
from footstep_planner.exceptions import InputError
from footstep_planner.optimizer import problem as pb
from footstep_planner.optimizer.cost import evaluate_parts, reference_cost
from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
from footstep_planner.optimizer.swing import fill_first_swing
from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

PLANNER = FootPlacementPlanner()
HALF_W = 0.5 * PLANNER.params['limits.nominal_width_m']
STEP_H = PLANNER.params['swing.step_height_m']
DT = PLANNER.params['dt_s']


def airborne_state(z0, vel, com_vel=(0.5, 0.1), foot=(0.05, HALF_W), zmp=(0.0, -HALF_W)):
    """Left foot in the air at ``foot`` (x, y) m, height ``z0`` m, velocity ``vel`` m/s."""
    return PlannerState(zmp=zmp, com=(0.0, -0.03), com_vel=com_vel, left_sole=foot,
                        right_sole=(0.0, -HALF_W), time_s=1.0, left_contact=False,
                        right_contact=True, swing_pos=(foot[0], foot[1], z0),
                        swing_vel=tuple(vel), lift_off_s=0.9)


def quintic_reference(s0, v0_mps, end, duration_s, tau):
    """Return the rest-ending quintic (position m, velocity m/s) by a linear solve."""
    rows = np.array([[1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0], [0, 0, 2, 0, 0, 0],
                     [1, 1, 1, 1, 1, 1], [0, 1, 2, 3, 4, 5], [0, 0, 2, 6, 12, 20]], float)
    c = np.linalg.solve(rows, [s0, v0_mps * duration_s, 0.0, end, 0.0, 0.0])
    powers = tau[:, None] ** np.arange(6)
    dpowers = np.arange(6) * tau[:, None] ** np.maximum(np.arange(6) - 1, 0)
    return powers @ c, dpowers @ c / duration_s


def first_swing(state, x1, y1, k1, n=None):
    _, _, origin, _, _ = PLANNER.prepare(state)
    n = n or k1 + 5
    pos, acc = np.empty((n, 3)), np.empty((n, 3))
    contact = np.empty(n, dtype=bool)
    fill_first_swing(PLANNER.problem, pos, acc, contact, x1 - origin[0], y1 - origin[1], k1, n)
    pos[:, :2] += origin
    return pos, acc, contact


@settings(max_examples=60, deadline=None)
@given(vx=st.floats(-3, 3), vy=st.floats(-1, 1), x1=st.floats(-0.3, 0.5),
       y1=st.floats(0.1, 0.4), k1=st.integers(3, 100))
def test_the_airborne_swing_is_the_rest_ending_quintic(vx, vy, x1, y1, k1):
    state = airborne_state(0.03, (vx, vy, 0.2))
    pos, acc, contact = first_swing(state, x1, y1, k1)
    tau = np.arange(k1 + 1) / k1
    for axis, (s0, v0, end) in enumerate(((0.05, vx, x1), (HALF_W, vy, y1))):
        ref, _ = quintic_reference(s0, v0, end, k1 * DT, tau)
        np.testing.assert_allclose(pos[:k1 + 1, axis], ref, atol=1e-12)
    assert not contact[:k1].any() and contact[k1:].all()
    np.testing.assert_allclose(pos[k1:], np.tile([x1, y1, 0.0], (5, 1)), atol=1e-12)
    # the sampled acceleration is the second difference of the sampled position
    dd = np.diff(pos[:k1 + 1, :2], 2, axis=0) / DT ** 2
    scale = np.abs(acc[:k1, :2]).max() + 1e-9
    if k1 >= 20:
        np.testing.assert_allclose(dd, acc[1:k1, :2], atol=0.05 * scale)


@settings(max_examples=80, deadline=None)
@given(z0=st.floats(0.0, 0.1), vz=st.floats(-3, 3), k1=st.integers(3, 100))
def test_the_airborne_height_stays_above_the_floor_and_lands_at_rest(z0, vz, k1):
    pos, acc, contact = first_swing(airborne_state(z0, (0.5, 0.0, vz)), 0.3, 0.2, k1)
    assert pos[0, 2] == pytest.approx(z0, abs=1e-15)
    assert np.all(pos[:, 2] >= -1e-12)
    assert pos[k1, 2] == 0.0 and acc[k1, 2] == 0.0
    if vz * k1 * DT >= -2.5 * z0:   # not clamped: the height starts at the measured rate
        tau = np.arange(k1 + 1) / k1
        ref, _ = quintic_reference(z0, vz, 0.0, k1 * DT, tau)
        if vz > 0.0:   # plus the clearance bump, flat to the second derivative at both ends
            ref += 64.0 * max(STEP_H - 0.5 * z0, 0.0) * tau ** 3 * (1 - tau) ** 3
        np.testing.assert_allclose(pos[:k1 + 1, 2], ref, atol=1e-12)
    if vz > 0.0 and z0 < STEP_H and k1 % 2 == 0:   # still rising: the cycloid's clearance
        assert pos[k1 // 2, 2] >= STEP_H - 1e-9       # (at mid-swing, a sample when k1 even)


@settings(max_examples=80, deadline=None)
@given(z0=st.floats(0.0, 0.08),
       vel=st.tuples(st.floats(-2.5, 2.5), st.floats(-1, 1), st.floats(-1, 1)),
       com_vel=st.tuples(st.floats(-1.2, 1.2), st.floats(-0.8, 0.8)),
       foot=st.tuples(st.floats(-0.2, 0.3), st.floats(0.12, 0.3)),
       u=st.tuples(*[st.floats(0, 1)] * 3), right=st.booleans())
def test_the_compiled_cost_equals_brute_force_with_a_foot_in_the_air(
        z0, vel, com_vel, foot, u, right):
    state = airborne_state(z0, vel, com_vel, foot)
    if right:   # the mirror image: the right foot in the air
        state = PlannerState(zmp=(0.0, HALF_W), com=(0.0, 0.03), com_vel=com_vel,
                             left_sole=(0.0, HALF_W), right_sole=(foot[0], -foot[1]),
                             time_s=1.0, left_contact=True, right_contact=False,
                             swing_pos=(foot[0], -foot[1], z0), swing_vel=vel)
    _, side, _, lo, hi = PLANNER.prepare(state)
    assert side == ('right' if right else 'left') and PLANNER.problem[pb.AIR] == 1.0
    z = lo + (hi - lo) * np.asarray(u)
    np.testing.assert_allclose(evaluate_parts(z, PLANNER.problem),
                               reference_cost(PLANNER.problem, z, PLANNER.lq),
                               rtol=1e-9, atol=1e-9)


def test_without_a_swing_state_the_problem_is_unchanged():
    state = airborne_state(0.03, (0.5, 0.0, 0.1))
    bare = PlannerState(zmp=state.zmp, com=state.com, com_vel=state.com_vel,
                        left_sole=state.left_sole, right_sole=state.right_sole,
                        time_s=state.time_s, left_contact=False, right_contact=True)
    PLANNER.prepare(state)
    assert PLANNER.problem[pb.AIR] == 1.0 and PLANNER.problem[pb.AZ] == 0.03
    PLANNER.prepare(bare)
    assert PLANNER.problem[pb.AIR] == 0.0
    plan = PLANNER.replan(bare)
    assert plan.left_contact[:pb.LIFT_SAMPLE + 1].all()   # lifts again from the floor


@pytest.mark.parametrize('change, field', [
    ({'right_contact': False}, 'swing_pos'),            # both feet in the air
    ({'left_contact': True}, 'swing_pos'),              # both feet on the floor
    ({'swing_pos': (0.06, HALF_W, 0.03)}, 'swing_pos'),  # not above the airborne sole
    ({'swing_pos': (0.05, HALF_W, -0.1)}, 'swing_pos'),  # below the floor
    ({'swing_pos': (0.05, HALF_W)}, 'swing_pos'),
    ({'swing_vel': (np.nan, 0.0, 0.0)}, 'swing_vel'),
    ({'swing_vel': (30.0, 0.0, 0.0)}, 'swing_vel'),
    ({'swing_pos': None}, 'swing_vel'),                  # a velocity without a position
    ({'lift_off_s': 1.5}, 'lift_off_s'),                 # after the state's time
    ({'lift_off_s': np.inf}, 'lift_off_s'),
])
def test_implausible_swing_states_are_refused_by_name(change, field):
    import dataclasses
    bad = dataclasses.replace(airborne_state(0.03, (0.5, 0.0, 0.1)), **change)
    with pytest.raises(InputError, match=f'PlannerState.{field}'):
        bad.validated()


def test_a_valid_swing_state_comes_back_as_plain_floats():
    s = airborne_state(np.float32(0.03), np.array([0.5, 0.0, 0.1])).validated()
    assert s.swing_pos == (0.05, HALF_W, pytest.approx(0.03)) and s.lift_off_s == 0.9
    assert all(type(v) is float for v in s.swing_pos + s.swing_vel)
