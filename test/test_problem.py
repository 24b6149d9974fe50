# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The packed problem array: constants, tables and state where the kernels read them."""
import math

from footstep_planner.lipm.singular_lq import SingularLQ
from footstep_planner.optimizer import problem as pb
from footstep_planner.optimizer.params import resolve_planner_params
import numpy as np


def test_layout_and_tables():
    params = resolve_planner_params({'planner.horizon_samples': 400})
    lq = SingularLQ(discretization='euler')
    prob = pb.new_problem(params, lq.omega, lq.lam, lq.mu)
    assert prob.size == pb.problem_size(400)
    o_rho, o_mu, o_rev, _ = pb.table_offsets(400)
    m = np.arange(401)
    np.testing.assert_allclose(prob[o_rho:o_rho + 401], lq.rho ** m, rtol=1e-13)
    np.testing.assert_allclose(prob[o_mu:o_mu + 401], lq.mu ** m, rtol=1e-12)
    np.testing.assert_allclose(prob[o_rev:o_rev + 401], lq.rho ** (400 - m), rtol=1e-13)
    for length in (1, 2, 7, 60, 400):
        row = pb.trig_row(400, length)
        ang = 2 * np.pi * np.arange(length) / length
        np.testing.assert_allclose(prob[row:row + length], np.cos(ang), atol=1e-15)
        np.testing.assert_allclose(prob[row + length:row + 2 * length], np.sin(ang), atol=1e-15)
    assert pb.trig_row(400, 400) + 800 == pb.scratch_offset(400)
    assert prob[pb.N_SWING] == round(params['planner.step_duration_s'] / 0.005)
    assert prob[pb.W_MIN] == params['limits.sole_width_m'] + params['limits.min_inner_distance_m']
    h = 0.62 - params['limits.hip_below_com_m'] - params['limits.ankle_height_m']
    assert math.isclose(prob[pb.HLEG2], h * h)
    reach = params['limits.leg_reach_ratio'] * (params['limits.thigh_length_m']
                                                + params['limits.shank_length_m'])
    assert math.isclose(prob[pb.REACH], reach)
    # the header names are distinct slots below the tables
    slots = [v for k, v in vars(pb).items() if k.isupper() and k not in
             ('HEADER', 'LIFT_SAMPLE', 'RHO_POW')]
    assert len(set(slots)) == len(slots) and max(slots) < pb.HEADER == pb.RHO_POW


def test_set_state_writes_in_place():
    params = resolve_planner_params({})
    prob = pb.new_problem(params, 4.0, 1.02, 0.98)
    before = prob[pb.HEADER:].copy()
    pb.set_state(prob, (1, 2), (3, 4), (5, 6), (7, 8), (9, 10), False, 0.1, 0.4)
    assert list(prob[:10]) == list(range(1, 11)) and prob[pb.SGN] == -1.0
    assert prob[pb.T1_MIN] == 0.1 and prob[pb.T1_MAX] == 0.4
    np.testing.assert_array_equal(prob[pb.HEADER:], before)
