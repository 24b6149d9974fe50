# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Step parameterisation: eq. 30 elimination, ZMP reference shape, first-foot rule."""
from footstep_planner.lipm.singular_lq import SingularLQ
from footstep_planner.optimizer import problem as pb
from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
from footstep_planner.optimizer.steps import (first_foot, landing_samples, step_positions,
                                              zmp_reference)
from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

PLANNER = FootPlacementPlanner()
W = PLANNER.params['limits.nominal_width_m']


def _prepared(vel, com=(0.02, 0.0), zmp=(0.0, 0.0), feet=((0.0, W / 2), (0.0, -W / 2))):
    st_ = PlannerState(zmp=zmp, com=com, com_vel=vel, left_sole=feet[0], right_sole=feet[1],
                       time_s=0.0)
    return PLANNER.prepare(st_)


finite = st.floats(-1.0, 1.0)


@settings(max_examples=60, deadline=None)
@given(vx=finite, vy=finite, u=st.tuples(*[st.floats(0, 1)] * 3),
       disc=st.sampled_from(['euler', 'exact']))
def test_reference_satisfies_eq30_to_1e12(vx, vy, u, disc):
    planner = FootPlacementPlanner({'discretization': disc})
    s, side, origin, lo, hi = planner.prepare(PlannerState(
        zmp=(0.01, -0.02), com=(0.03, 0.01), com_vel=(vx, vy), left_sole=(0.0, W / 2),
        right_sole=(0.0, -W / 2), time_s=0.0))
    z = lo + (hi - lo) * np.asarray(u)
    prob = planner.problem
    ref = zmp_reference(prob, z, planner.n_samples)
    lq = SingularLQ(discretization=disc)
    xi = prob[[pb.XI0X, pb.XI0Y]]
    eta = prob[[pb.ETA0X, pb.ETA0Y]]
    x0, v0 = 0.5 * (xi + eta), 0.5 * lq.omega * (xi - eta)
    for axis in range(2):
        r = lq.nondivergence_residual(prob[pb.P0X + axis], x0[axis], v0[axis], ref[:, axis])
        assert abs(r) < 1e-12


def test_first_two_samples_are_the_initial_zmp_then_stance_foot():
    s, side, origin, lo, hi = _prepared((0.5, 0.0), zmp=(0.013, -0.004))
    prob = PLANNER.problem
    z = 0.5 * (lo + hi)
    ref = zmp_reference(prob, z, 300)
    np.testing.assert_allclose(ref[0], (prob[pb.P0X], prob[pb.P0Y]))
    np.testing.assert_allclose(ref[1], ref[0])
    np.testing.assert_allclose(ref[2], (prob[pb.BX], prob[pb.BY]))
    (k1, k2, k3), p1, p2, p3 = step_positions(prob, z)
    np.testing.assert_allclose(ref[k1], p1)
    np.testing.assert_allclose(ref[k2], p2)
    np.testing.assert_allclose(ref[k3], 0.5 * (np.asarray(p2) + p3))
    assert np.all(ref[k3:] == ref[-1])


@pytest.mark.parametrize('vy', [0.3, -0.3])
def test_third_step_closes_at_nominal_width_beside_second(vy):
    s, side, origin, lo, hi = _prepared((0.3, vy))
    (k1, k2, k3), p1, p2, p3 = step_positions(PLANNER.problem, 0.5 * (lo + hi))
    assert p3[0] == p2[0]
    sgn = 1.0 if side == 'left' else -1.0
    assert p3[1] - p2[1] == pytest.approx(sgn * W, abs=1e-15)
    assert k2 - k1 == k3 - k2 == round(PLANNER.params['planner.step_duration_s'] / 0.005)


def test_first_foot_is_on_the_side_the_dcm_moves_to():
    assert first_foot(-0.2, 0.09, -0.09) == 'right'
    assert first_foot(0.2, 0.09, -0.09) == 'left'
    assert first_foot(0.0, 0.09, -0.09, deadband_m=0.01) == 'left'   # forward push
    assert first_foot(-0.005, 0.09, -0.09, deadband_m=0.01) == 'left'
    # offset measured from the centre of the soles, not the world origin
    assert first_foot(1.05, 1.09, 0.91) == 'left'
    assert first_foot(0.95, 1.09, 0.91) == 'right'
    # a foot already in the air steps first whatever the DCM
    assert first_foot(0.3, 0.09, -0.09, left_contact=True, right_contact=False) == 'right'
    assert first_foot(-0.3, 0.09, -0.09, left_contact=False, right_contact=True) == 'left'


def test_search_box_spans_the_limits_and_its_first_samples_hit_them():
    for vy, side in ((0.3, 'left'), (-0.3, 'right')):
        s, got, origin, lo, hi = _prepared((0.2, vy))
        assert got == side
        p = PLANNER.params
        w_min = p['limits.sole_width_m'] + p['limits.min_inner_distance_m']
        sgn = 1.0 if side == 'left' else -1.0
        # DIRECT's first trisection samples 1/6 and 5/6 of each side: the limits
        at = lambda f: lo + f * (hi - lo)   # noqa: E731
        ys = sorted(sgn * v for v in (at(1 / 6)[1], at(5 / 6)[1]))
        assert ys == pytest.approx([w_min, p['limits.step_width_max_m']])
        assert at(5 / 6)[0] == pytest.approx(p['limits.step_length_max_m'])
        assert at(1 / 6)[0] == pytest.approx(-p['limits.step_length_max_m'])
        assert at(1 / 6)[2] == pytest.approx(p['planner.first_step_time_min_s'])
        assert at(5 / 6)[2] == pytest.approx(p['planner.first_step_time_max_s'])
    plain = FootPlacementPlanner({'planner.search_margin_fraction': 0.0})
    s, side, origin, lo, hi = plain.prepare(s)
    assert lo[2] == p['planner.first_step_time_min_s'] and hi[0] == p['limits.step_length_max_m']


def test_landing_samples_round_and_clamp():
    assert landing_samples(0.2, 0.005, 60, 300, 2) == (40, 100, 160)
    assert landing_samples(0.0, 0.005, 60, 300, 2) == (3, 63, 123)
    k1, k2, k3 = landing_samples(10.0, 0.005, 60, 300, 2)
    assert k3 == 299 and k2 - k1 == 60
