# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The walking pattern against independent references.

The COM against the continuous LIPM ``x'' = omega^2 (x - p)`` integrated by scipy under
the pattern's reference ZMP; eq. 30's residual of the emitted reference; the soles'
contacts, landings and yaw against the footsteps.
"""
import math

from footstep_planner.walking import kernels as kn
from footstep_planner.walking.footsteps import (closing_landing, first_side, other_side, schedule,
                                                SolePose, velocity_poses, VelocityCommand)
from footstep_planner.walking.horizon import Walker
from footstep_planner.walking.pattern import WalkingPatternGenerator, WalkingState
from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
from scipy.integrate import solve_ivp

GEN = WalkingPatternGenerator()
EULER = WalkingPatternGenerator({'discretization': 'euler'})
LONG = WalkingPatternGenerator({'walking.preview_horizon_s': 6.0})
LEFT, RIGHT = SolePose(0.0, 0.09, 0.0), SolePose(0.0, -0.09, 0.0)


def walk_steps(gen, cmd, n, t_first_lift=0.8, stop=True, feet=None):
    from footstep_planner.walking.footsteps import step_limits
    lim = step_limits(gen.params)
    feet = feet or {'left': LEFT, 'right': RIGHT}
    side = first_side(cmd)
    poses = velocity_poses(feet, side, cmd, n, gen.period_s, lim)
    if stop:
        last_side, last = poses[-1]
        poses.append((other_side(last_side), closing_landing(last, other_side(last_side), lim)))
    return schedule(poses, t_first_lift, gen.swing_s, gen.period_s)


def standing(t=0.0, com=(0.0, 0.0), vel=(0.0, 0.0), zmp=(0.0, 0.0)):
    return WalkingState(t, zmp, com, vel, LEFT, RIGHT)


def lipm_reference(pattern, axis, omega, t_end_s):
    """Return the continuous LIPM's COM, by scipy under the pattern's ZMP samples (ZOH)."""
    zmp = pattern.table[:, kn.ZX + axis]
    x = np.array([pattern.table[0, kn.CX + axis], pattern.table[0, kn.VX + axis]])
    out = [x[0]]
    for k in range(int(round(t_end_s / pattern.dt_s))):
        p = zmp[k]
        sol = solve_ivp(lambda t, s: [s[1], omega ** 2 * (s[0] - p)], (0.0, pattern.dt_s), x,
                        rtol=1e-12, atol=1e-14, method='DOP853')
        x = sol.y[:, -1]
        out.append(x[0])
    return np.array(out)


@pytest.mark.parametrize('axis', [0, 1])
def test_com_follows_the_continuous_lipm_under_the_reference_zmp(axis):
    pattern = GEN.generate(standing(com=(0.01, -0.005), vel=(0.05, 0.02)),
                           walk_steps(GEN, VelocityCommand(0.2, 0.05, 0.2), 6))
    ref = lipm_reference(pattern, axis, GEN.lq.omega, 1.5)
    com = pattern.table[:ref.size, kn.CX + axis]
    # forward integration magnifies its own rounding as e^(omega t); 1.5 s: ~400 x
    assert np.max(np.abs(com - ref)) < 1e-8


def test_euler_com_is_the_papers_eq28_integrated_forward():
    pattern = EULER.generate(standing(), walk_steps(EULER, VelocityCommand(0.2, 0, 0), 4))
    for axis in range(2):
        x, v = EULER.lq.forward_integration(0.0, 0.0, pattern.table[:300, kn.ZX + axis])
        assert np.max(np.abs(pattern.table[:300, kn.CX + axis] - x)) < 1e-9
        assert np.max(np.abs(pattern.table[:300, kn.VX + axis] - v)) < 1e-8


@settings(max_examples=40, deadline=None)
@given(com=st.tuples(st.floats(-0.03, 0.03), st.floats(-0.03, 0.03)),
       vel=st.tuples(st.floats(-0.2, 0.2), st.floats(-0.2, 0.2)),
       cmd=st.tuples(st.floats(-0.3, 0.3), st.floats(-0.1, 0.1), st.floats(-0.4, 0.4)),
       t_lift=st.floats(0.3, 1.0), stop=st.booleans())
def test_eq30_holds_over_the_preview_and_the_com_stays_bounded(com, vel, cmd, t_lift, stop):
    t_lift = round(t_lift / GEN.dt_s) * GEN.dt_s
    steps = walk_steps(GEN, VelocityCommand(*cmd), 1 if stop else 4, t_lift, stop)
    pattern = GEN.generate(standing(com=com, vel=vel), steps, stopping=stop)
    t = pattern.table
    for axis in range(2):
        r = GEN.lq.nondivergence_residual(t[0, kn.ZX + axis], t[0, kn.CX + axis],
                                          t[0, kn.VX + axis], t[:, kn.ZX + axis])
        assert abs(r) < 1e-12
    # bounded: the COM never leaves the ZMP by more than the walk's reach, and at the end
    # of the preview it is on its way to the held ZMP, not away from it
    gap = np.hypot(t[:, kn.CX] - t[:, kn.ZX], t[:, kn.CY] - t[:, kn.ZY])
    assert gap.max() < 0.3
    xi_end = t[-1, kn.CX:kn.CY + 1] + t[-1, kn.VX:kn.VY + 1] / GEN.lq.omega
    assert np.hypot(*(xi_end - t[-1, kn.ZX:kn.ZY + 1])) < 1e-9


def test_without_eq30_the_same_reference_diverges():
    """The shift matters: the unshifted reference makes eq. 28 diverge (as lam^k)."""
    pattern = GEN.generate(standing(vel=(0.0, 0.1)),
                           walk_steps(GEN, VelocityCommand(0.1, 0, 0), 3))
    assert abs(pattern.zmp_shift_m[1]) > 1e-3
    ref = pattern.table[:, kn.ZY].copy()
    a, b = GEN._shift_window(standing(), pattern.steps, False)
    ref[a:b] -= pattern.zmp_shift_m[1] * (b - np.arange(a, b)) / (b - a)
    y, _ = GEN.lq.com_trajectory(0.0, 0.1, ref)
    assert abs(y[-1]) > 1.0


def test_zmp_is_on_the_stance_sole_in_single_support_and_moves_linearly_between():
    steps = walk_steps(LONG, VelocityCommand(0.2, 0, 0.2), 3)
    pattern = LONG.generate(standing(), steps, stopping=True)
    t = pattern.table
    feet = {'left': LEFT, 'right': RIGHT}
    k_shift_to = LONG._shift_window(standing(), steps, True)[1]
    for st_, nxt in zip(steps, steps[1:] + (None,)):
        stance = feet[other_side(st_.side)]
        k0, k1 = (int(round(x / LONG.dt_s)) for x in (st_.t_lift_s, st_.t_land_s))
        assert k0 >= k_shift_to
        np.testing.assert_allclose(t[k0:k1, kn.ZX:kn.ZY + 1],
                                   np.tile([stance.x, stance.y], (k1 - k0, 1)), atol=1e-12)
        if nxt is not None:   # double support: a straight line to the next stance
            k2 = int(round(nxt.t_lift_s / LONG.dt_s))
            seg = t[k1:k2 + 1, kn.ZX:kn.ZY + 1]
            np.testing.assert_allclose(np.diff(seg, 2, axis=0), 0.0, atol=1e-12)
        feet[st_.side] = st_.pose


def test_soles_land_on_the_footsteps_turn_smoothly_and_touch_down_in_contact():
    steps = walk_steps(LONG, VelocityCommand(0.2, 0.0, 0.3), 2)
    pattern = LONG.generate(standing(), steps, stopping=True)
    t = pattern.table
    for st_ in steps:
        c0, cc = (kn.LX, kn.LC) if st_.side == 'left' else (kn.RX, kn.RC)
        k0, k1 = (int(round(x / LONG.dt_s)) for x in (st_.t_lift_s, st_.t_land_s))
        assert t[k1, c0:c0 + 4] == pytest.approx([st_.x, st_.y, 0.0, st_.yaw_rad], abs=1e-12)
        assert not t[k0 + 1:k1, cc].any() and t[k0, cc] and t[k1, cc]
        yaw = t[k0:k1 + 1, c0 + 3]
        assert np.all(np.diff(yaw) * np.sign(yaw[-1] - yaw[0] + 1e-15) >= -1e-15)
        # the cycloid: the yaw rate is zero at lift-off and touch-down
        assert abs(yaw[1] - yaw[0]) < 1e-3 * abs(yaw[-1] - yaw[0]) + 1e-12
        left, right, body = pattern.yaws_rad()
        assert (left if st_.side == 'left' else right)[k1] == st_.yaw_rad
        assert body[k1] == pytest.approx(0.5 * (left[k1] + right[k1]))
        peak = t[k0:k1 + 1, c0 + 2].max()
        assert peak == pytest.approx(LONG.params['walking.swing_height_m'], rel=1e-3)


@pytest.mark.parametrize('stop_tick', [0, 1800])
def test_start_and_stop_end_in_double_support_with_the_com_at_rest_over_the_centre(stop_tick):
    walker = Walker({'walking.preview_horizon_s': 6.0})
    walker.start(standing(), VelocityCommand(0.15, 0.0, 0.2))
    start = walker.pattern
    k_lift = int(round(walker.steps[0].t_lift_s / start.dt_s))
    assert start.table[:k_lift + 1, kn.LC].all() and start.table[:k_lift + 1, kn.RC].all()
    for i in range(6000):
        if i == stop_tick:
            walker.request_stop()
        s = walker.tick(i * 1e-3)
    assert walker.mode == 'standing'
    last = walker.pattern
    end = last.sample(last.t0_s + 0.999 * (last.n_samples - 1) * last.dt_s)
    assert end.left_contact and end.right_contact
    centre = 0.5 * (np.array(end.left[:2]) + np.array(end.right[:2]))
    assert np.hypot(*(np.array(end.com) - centre)) < 2e-3
    assert np.hypot(*end.com_vel) < 1e-2
    assert s.left_contact and s.right_contact
    dx, dy = np.subtract(end.left[:2], end.right[:2])
    assert math.hypot(dx, dy) == pytest.approx(walker.limits.nominal_width_m, abs=1e-9)


def test_regeneration_at_a_landing_continues_the_com_exactly():
    steps = walk_steps(GEN, VelocityCommand(0.2, 0.0, 0.1), 6, stop=False)
    first = GEN.generate(standing(), steps)
    k = int(round(steps[0].t_land_s / GEN.dt_s))
    state = first.state_at(k)
    again = GEN.generate(state, steps[1:])
    np.testing.assert_allclose(again.table[0, kn.CX:kn.VY + 1],
                               first.table[k, kn.CX:kn.VY + 1], atol=1e-15, rtol=0)
    # the pattern's own state: eq. 30 only asks the truncation of the first preview back
    assert np.max(np.abs(again.zmp_shift_m)) < 1e-3
    plan = again.recovery_plan()
    assert plan.zmp_ref.shape == (GEN.n, 2) and plan.left_sole.flags.c_contiguous
    assert plan.footsteps[0].t_land_s == steps[1].t_land_s


@pytest.mark.parametrize('t_rel', [0.0, 0.1, 0.18, 0.5])
def test_the_eq30_shift_takes_the_double_support_that_needs_least(t_rel):
    steps = walk_steps(GEN, VelocityCommand(0.2, 0.0, 0.0), 6, stop=False)
    base = GEN.generate(standing(), steps)
    k = int(round((steps[1].t_land_s + t_rel) / GEN.dt_s))
    state = base.state_at(k)
    later = tuple(s for s in steps if s.t_land_s > state.time_s + 1e-9)
    shifts = []
    for dv in (0.0, 0.02, 0.04):
        pushed = state._replace(com_vel=(state.com_vel[0], state.com_vel[1] + dv))
        pattern = GEN.generate(pushed, later)
        a, b = GEN._shift_window(pushed, later, False)
        w = GEN._shift_weight(a, b)
        assert pattern.zmp_shift_m[1] == pytest.approx(-pattern.eq30_residual_m[1] / w,
                                                       rel=1e-9, abs=1e-15)
        # no other double-support window would need a smaller shift
        for s0, s1 in zip(later, later[1:]):
            a2 = max(int(round((s0.t_land_s - pushed.time_s) / GEN.dt_s)), 1)
            b2 = min(int(round((s1.t_lift_s - pushed.time_s) / GEN.dt_s)), GEN.n)
            if b2 - a2 >= 2:
                assert GEN._shift_weight(a2, b2) <= w + 1e-15
        shifts.append(pattern.zmp_shift_m[1])
    # a velocity error of the state is answered linearly (eq. 30 is linear in xi0)
    assert shifts[2] - shifts[1] == pytest.approx(shifts[1] - shifts[0], rel=1e-6)
    assert shifts[1] - shifts[0] > 0.0   # a push to the left: the ZMP moves left
