# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The moving horizon: a walk regenerated at every landing stays bounded and on command."""
import math

from footstep_planner.exceptions import InputError
from footstep_planner.lipm.prediction import lipm_forward
from footstep_planner.walking import kernels as kn
from footstep_planner.walking.footsteps import relative, SolePose, VelocityCommand
from footstep_planner.walking.horizon import Walker
from footstep_planner.walking.pattern import WalkingState
import numpy as np
import pytest

H = 0.09


def standing():
    return WalkingState(0.0, (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), SolePose(0.0, H, 0.0),
                        SolePose(0.0, -H, 0.0))


def walk(walker, t_end_s, stop_at_s=math.inf, tick_s=0.001):
    """Tick ``walker`` to ``t_end_s`` (s); return the samples and the eq. 30 shifts (m)."""
    samples, shifts = [], []
    for i in range(int(round(t_end_s / tick_s))):
        t = i * tick_s
        if t >= stop_at_s:
            walker.request_stop()
        before = walker.regenerations
        samples.append(walker.tick(t))
        if walker.regenerations != before:
            shifts.append(float(np.max(np.abs(walker.pattern.zmp_shift_m))))
    return samples, shifts


def test_a_long_turning_walk_stays_bounded_and_its_com_follows_the_pendulum():
    walker = Walker()
    walker.start(standing(), VelocityCommand(0.2, 0.0, 0.3))
    samples, shifts = walk(walker, 12.0)
    assert len(shifts) == 14            # one regeneration per landing: 1.4, 2.2 .. 11.8 s
    # the pattern's own state: only the preview's truncation is left for eq. 30
    assert max(shifts[1:]) < 2e-3
    for s in samples:
        mid = 0.5 * (np.array(s.left[:2]) + np.array(s.right[:2]))
        assert np.hypot(*(np.array(s.com) - mid)) < 0.15
        assert np.hypot(*(np.array(s.com) - np.array(s.zmp))) < 0.15
    # across each regeneration the COM is the continuous LIPM driven by the ZMP samples
    pat = walker.pattern
    k = 60
    zmp = [((pat.table[j, kn.ZX], pat.table[j, kn.ZY]), pat.dt_s) for j in range(k)]
    com, vel = lipm_forward(pat.table[0, kn.CX:kn.CY + 1], pat.table[0, kn.VX:kn.VY + 1],
                            zmp, walker.generator.lq.omega)
    assert com == pytest.approx(tuple(pat.table[k, kn.CX:kn.CY + 1]), abs=1e-10)
    assert vel == pytest.approx(tuple(pat.table[k, kn.VX:kn.VY + 1]), abs=1e-9)


def test_the_walked_heading_is_the_commanded_yaw_rate_times_the_walking_time():
    walker = Walker()
    walker.start(standing(), VelocityCommand(0.1, 0.0, 0.3))
    walk(walker, 6.0)
    period = walker.generator.period_s
    first_lift = 0.8
    assert len(walker.steps) >= 4
    for s in walker.steps:   # every step of the current horizon, lifted or not
        n = round((s.t_lift_s - first_lift) / period) + 1
        assert s.yaw_rad == pytest.approx(0.3 * n * period, abs=1e-9)


def test_a_new_command_acts_from_the_next_landing_on():
    walker = Walker()
    walker.start(standing(), VelocityCommand(0.2, 0.0, 0.0))
    walk(walker, 1.5)
    old = {round(s.t_lift_s, 6): s for s in walker.steps}
    walker.set_command(VelocityCommand(-0.1, 0.0, 0.0))
    for i in range(1500, 2201):
        sample = walker.tick(i * 0.001)
    # the step that lifted at 1.6 s (before the next landing) lands where it was planned
    committed = old[1.6]
    assert sample.right[:2] == pytest.approx((committed.x, committed.y), abs=1e-12)
    new = {round(s.t_lift_s, 6): s for s in walker.steps}
    later = [t for t in new if t in old]
    assert later and min(later) == pytest.approx(2.4)
    assert all(new[t].x < old[t].x for t in later)


def test_stop_closes_the_feet_and_the_walker_stands_again():
    walker = Walker()
    walker.start(standing(), VelocityCommand(0.2, 0.05, 0.0))
    samples, _ = walk(walker, 8.0, stop_at_s=2.0)
    assert walker.mode == 'standing'
    last = samples[-1]
    assert last.left_contact and last.right_contact
    dx, dy, dyaw = relative(SolePose(last.right[0], last.right[1], last.right[3]),
                            SolePose(last.left[0], last.left[1], last.left[3]))
    assert (dx, dy, dyaw) == pytest.approx((0.0, walker.limits.nominal_width_m, 0.0),
                                           abs=1e-9)
    centre = 0.5 * (np.array(last.left[:2]) + np.array(last.right[:2]))
    assert np.hypot(*(np.array(last.zmp) - centre)) < 1e-9
    assert np.hypot(*(np.array(last.com) - centre)) < 0.01
    with pytest.raises(InputError):
        Walker().tick(0.0)


def test_a_goal_list_is_walked_and_ends_standing_on_it():
    walker = Walker({'walking.preview_horizon_s': 4.0})
    goals = [('left', SolePose(0.2, 0.1, 0.1)), ('right', SolePose(0.35, -0.05, 0.2)),
             ('left', SolePose(0.5, 0.17, 0.2))]
    walker.start(standing(), goals=goals)
    samples, _ = walk(walker, 7.0)
    steps = walker.goal_steps
    assert [s.side for s in steps] == ['left', 'right', 'left', 'right']
    for s, (side, pose) in zip(steps, goals):
        assert (s.side, s.x, s.y, s.yaw_rad) == pytest.approx((side, *pose), abs=1e-12)
    last = samples[-1]
    assert last.left[:2] == pytest.approx((0.5, 0.17), abs=1e-12)
    assert walker.mode == 'standing'
    walker.start(standing(), VelocityCommand())
    with pytest.raises(InputError):   # already walking
        walker.start(standing(), VelocityCommand())


def test_regenerating_every_sample_continues_the_same_walk():
    """A regeneration from the pattern's own state continues its reference (eq. 30 ~0)."""
    per_step, per_sample = Walker(), Walker()
    for w in (per_step, per_sample):
        w.start(standing(), VelocityCommand(0.2, 0.0, 0.3))
    gap, shifts = 0.0, []
    for i in range(6000):
        t = i * 0.001
        a = per_step.tick(t)
        pat = per_sample.pattern
        if i % 5 == 0 and t < per_sample.next_regeneration_s - 1e-9:
            per_sample.regenerate(pat.state_at(int(round((t - pat.t0_s) / pat.dt_s))))
            shifts.append(float(np.max(np.abs(per_sample.pattern.zmp_shift_m))))
        b = per_sample.tick(t)
        gap = max(gap, math.hypot(a.com[0] - b.com[0], a.com[1] - b.com[1]))
    assert len(shifts) > 1000
    assert max(shifts[1:]) < 1e-4      # 3 s preview: the tail's truncation only
    assert gap < 1e-3
