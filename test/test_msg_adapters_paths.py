# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""msg_adapters.paths: planned COM/ZMP and footsteps as nav_msgs/Path."""
import math

from footstep_planner.types import Footstep, RecoveryPlan
from hypothesis import given
from hypothesis import strategies as st
import msg_adapters as ma
import numpy as np
import pytest


def make_plan(n=101, t0=2.0, dt=0.005, steps=()):
    t = np.arange(n) * dt
    com = np.stack([0.1 * t, 0.02 * np.sin(t)], axis=1)
    zmp = np.stack([0.1 * t + 0.01, np.zeros(n)], axis=1)
    z3 = np.zeros((n, 3))
    return RecoveryPlan(t0_s=t0, dt_s=dt, com_height_m=0.62, footsteps=tuple(steps),
                        zmp_ref=zmp, com=com, com_vel=np.zeros((n, 2)), left_sole=z3,
                        right_sole=z3, left_contact=np.ones(n, bool),
                        right_contact=np.ones(n, bool), cost=0.0, evaluations=0, feasible=True)


@pytest.mark.parametrize('stride', [1, 7, 10, 1000])
def test_com_path_samples_match_the_plan_and_keep_the_last(stride):
    plan = make_plan()
    t, xyz = ma.path_to_arrays(ma.plan_to_com_path(plan, 'odom', stride=stride))
    idx = sorted(set(range(0, plan.n_samples, stride)) | {plan.n_samples - 1})
    np.testing.assert_allclose(xyz[:, :2], plan.com[idx])
    np.testing.assert_allclose(xyz[:, 2], 0.62)
    np.testing.assert_allclose(t, plan.times_s[idx], atol=1e-9)


def test_zmp_path_is_on_the_floor_in_the_given_frame():
    plan = make_plan()
    msg = ma.plan_to_zmp_path(plan, 'world')
    assert msg.header.frame_id == 'world'
    assert all(ps.header.frame_id == 'world' for ps in msg.poses)
    _, xyz = ma.path_to_arrays(msg)
    np.testing.assert_allclose(xyz[:, :2], plan.zmp_ref)
    assert not xyz[:, 2].any()


def test_non_finite_plans_and_bad_stride_are_refused():
    plan = make_plan()
    plan.com[10, 1] = math.nan
    with pytest.raises(ma.AdapterError, match='non-finite'):
        ma.plan_to_com_path(plan)
    with pytest.raises(ma.AdapterError, match='stride'):
        ma.plan_to_zmp_path(make_plan(), stride=0)


step_st = st.builds(Footstep, side=st.sampled_from(['left', 'right']),
                    x=st.floats(-5, 5), y=st.floats(-5, 5), t_land_s=st.floats(0, 1e4))


@given(st.lists(step_st, max_size=6))
def test_footstep_path_round_trip_names_the_sole(steps):
    msg = ma.footsteps_to_path(make_plan(steps=steps), 'odom')
    assert [ps.header.frame_id for ps in msg.poses] == [ma.SOLE_FRAMES[s.side] for s in steps]
    back = ma.path_to_footsteps(msg)
    assert len(back) == len(steps)
    for a, b in zip(back, steps):
        assert (a.side, a.x, a.y) == (b.side, b.x, b.y)
        assert a.t_land_s == pytest.approx(b.t_land_s, abs=1e-9)


def test_bad_footsteps_are_refused():
    with pytest.raises(ma.AdapterError, match="'middle'"):
        ma.footsteps_to_path([Footstep('middle', 0.0, 0.0, 1.0)])
    with pytest.raises(ma.AdapterError, match='non-finite'):
        ma.footsteps_to_path([Footstep('left', math.inf, 0.0, 1.0)])
    msg = ma.footsteps_to_path([Footstep('left', 0.0, 0.0, 1.0)])
    msg.poses[0].header.frame_id = 'base_link'
    with pytest.raises(ma.AdapterError, match='not a sole'):
        ma.path_to_footsteps(msg)


def test_path_pieces_build_the_same_path_in_chunks():
    from footstep_planner.types import RecoveryPlan
    n = 203
    t = np.arange(n) * 0.005
    plan = RecoveryPlan(t0_s=10.0, dt_s=0.005, com_height_m=0.62, footsteps=(),
                        zmp_ref=np.c_[np.sin(t), t], com=np.c_[t, np.cos(t)],
                        com_vel=np.zeros((n, 2)), left_sole=np.zeros((n, 3)),
                        right_sole=np.zeros((n, 3)), left_contact=np.ones(n, bool),
                        right_contact=np.ones(n, bool), cost=0.0, evaluations=0,
                        feasible=True)
    for which, whole in (('com', ma.plan_to_com_path(plan, 'odom', stride=3)),
                         ('zmp', ma.plan_to_zmp_path(plan, 'odom', stride=3))):
        pieces = ma.plan_path_pieces(plan, which, 'odom', stride=3, chunk_poses=10)
        outs = list(pieces)
        assert all(o is None for o in outs[:-1]) and len(outs) == 7  # 69 poses / 10
        a, b = ma.path_to_arrays(whole), ma.path_to_arrays(outs[-1])
        assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    with pytest.raises(ma.AdapterError, match='which'):
        next(ma.plan_path_pieces(plan, 'swing'))
