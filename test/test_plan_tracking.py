# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The measured motion against the plan (sim/plan_tracking.py), on hand-made samples."""
import math

from footstep_planner.sim.plan_tracking import edge_distance_m, PlanTracking
from footstep_planner.types import Footstep
from hypothesis import given, strategies as st
import numpy as np
import pytest

HALF = (0.12, 0.07)


class _Plan:
    """The fields of a RecoveryPlan the tracking reads."""

    def __init__(self, t0_s=10.0, dt_s=0.005, n=400, zmp=(0.0, 0.0), footsteps=()):
        self.t0_s, self.dt_s = t0_s, dt_s
        self.zmp_ref = np.tile(np.asarray(zmp, dtype=float), (n, 1))
        self.footsteps = tuple(footsteps)

    @property
    def n_samples(self):
        return self.zmp_ref.shape[0]


def _soles(left_xy=(0.0, 0.09), right_xy=(0.0, -0.09), yaw=0.0):
    c, s = math.cos(yaw), math.sin(yaw)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return {side: (np.array(xy), np.array(xy), rot, np.array(HALF))
            for side, xy in (('left', left_xy), ('right', right_xy))}


@given(st.floats(-0.3, 0.3), st.floats(-0.3, 0.3), st.floats(-math.pi, math.pi))
def test_the_edge_distance_is_the_distance_to_the_nearest_side_inside(x, y, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    rot = np.array([[c, -s], [s, c]])
    d = edge_distance_m(rot @ (x, y) + (1.0, 2.0), (1.0, 2.0), rot, HALF)
    inside = abs(x) <= HALF[0] and abs(y) <= HALF[1]
    assert (d >= 0.0) == inside
    if inside:
        assert d == pytest.approx(min(HALF[0] - abs(x), HALF[1] - abs(y)), abs=1e-12)


def test_nothing_counts_before_the_first_plan():
    tr = PlanTracking()
    tr.add(1.0, None, (0.5, 0.0), (0.5, 0.0), {'left': 300.0}, _soles())
    rep = tr.report()
    assert math.isnan(rep['trigger_s']) and rep['zmp']['samples'] == 0


def test_the_zmp_error_is_taken_over_the_window_after_the_trigger_only():
    tr, plan = PlanTracking(window_s=0.1), _Plan(zmp=(0.0, 0.0))
    for k in range(300):   # 0.3 s at 1 kHz, the measured ZMP 2 cm off, then 5 cm after 0.1 s
        t = 10.0 + 0.001 * k
        off = 0.02 if k <= 100 else 0.05
        tr.add(t, plan, (off, 0.0), (off, 0.0), {'left': 300.0, 'right': 300.0}, _soles())
    zmp = tr.report()['zmp']
    assert zmp['samples'] == 101
    assert zmp['rms_m'] == pytest.approx(0.02) and zmp['max_m'] == pytest.approx(0.02)


def test_a_landing_is_compared_with_the_nearest_planned_step_of_its_side():
    steps = [Footstep('left', 0.30, 0.09, 10.40), Footstep('right', 0.55, -0.09, 10.80),
             Footstep('left', 0.70, 0.09, 11.20)]
    tr, plan = PlanTracking(lift_s=0.02), _Plan(footsteps=steps)
    left = (0.0, 0.09)
    for k in range(700):
        t = 10.0 + 0.001 * k
        airborne = 0.1 <= t - 10.0 < 0.43      # the left foot lands 30 ms late, 2 cm short
        if not airborne and t - 10.0 >= 0.43:
            left = (0.28, 0.09)
        normal = {'right': 500.0} if airborne else {'left': 250.0, 'right': 250.0}
        tr.add(t, plan, (0.0, 0.0), (0.0, -0.09), normal, _soles(left_xy=left))
    rep = tr.report()
    assert len(rep['landings']) == 1
    land = rep['landings'][0]
    assert land['side'] == 'left' and land['error_m'] == pytest.approx(0.02)
    assert land['time_error_s'] == pytest.approx(0.03, abs=1.5e-3)


def test_a_flicker_of_the_contact_force_is_no_landing():
    tr, plan = PlanTracking(lift_s=0.02), _Plan(footsteps=[Footstep('left', 0.3, 0.09, 10.4)])
    for k in range(100):
        normal = {'right': 500.0} if 40 <= k < 50 else {'left': 250.0, 'right': 250.0}
        tr.add(10.0 + 0.001 * k, plan, (0.0, 0.0), (0.0, 0.0), normal, _soles())
    assert tr.report()['landings'] == []


def test_the_edge_share_counts_single_support_on_the_loaded_sole_only():
    tr, plan = PlanTracking(edge_m=0.01), _Plan()
    for k in range(100):   # single support on the right; the ZMP 5 mm from its toe for 30
        zmp = (0.115, -0.09) if k < 30 else (0.0, -0.09)
        tr.add(10.0 + 0.001 * k, plan, zmp, zmp, {'right': 500.0}, _soles())
    for k in range(100):   # double support never counts
        tr.add(10.1 + 0.001 * k, plan, (0.115, 0.0), (0.115, 0.0),
               {'left': 250.0, 'right': 250.0}, _soles())
    rep = tr.report()
    assert rep['single_support_samples'] == 100 and rep['edge_share'] == pytest.approx(0.3)
