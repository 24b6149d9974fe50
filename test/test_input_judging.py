# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Input judging: inputs stored or refused, COM samples paired with the ZMP of their stamp."""
import math

from footstep_planner.types import ComState, JointStateSample
import hrp3l_description as hrp
import numpy as np
from planner_samples import standing_inputs
import pytest


def test_wrong_joint_names_are_rejected_and_counted(runtime):
    before = runtime.rejected['joint_states']
    bad = JointStateSample(1.0, ('a', 'b'), np.zeros(2), np.zeros(2))
    assert runtime.on_input('joint_states', bad, 1.0) is False
    assert runtime.rejected['joint_states'] == before + 1
    assert 'lacks joints' in runtime.last_rejection


def test_non_finite_state_never_reaches_the_planner(runtime):
    standing_inputs(runtime, 50.0)
    runtime.on_input('com_state', ComState(50.0, np.array([np.nan, 0.0, 0.62]),
                                           np.zeros(3)), 50.0)
    res = runtime.tick(50.0)
    assert not res.replanned and not any(t == 'joint_trajectory' for t, _ in res.outputs)


def test_unknown_role_is_a_programming_error(runtime):
    with pytest.raises(KeyError, match='unknown input role'):
        runtime.on_input('lidar', None, 0.0)


def _plan_when_the_zmp_arrives_late(runtime, t0, late_ticks):
    """
    Stand, push, and return the plan: the ZMP and forces arrive ``late_ticks`` late.

    The COM samples arrive on time, the ZMP and force samples of the push instants
    ``late_ticks`` ticks after them (a bridge descheduled between the two).
    """
    from footstep_planner.types import WrenchSample, ZmpSample
    weight = hrp.TOTAL_MASS_KG * 9.80665
    for k in range(3):
        standing_inputs(runtime, t0 + k * 1e-3)
        runtime.tick(t0 + k * 1e-3)
    pending = []
    for k in range(3, 40):
        t = t0 + k * 1e-3
        x = 0.012 * (k - 2)  # crosses the 0.03 m body shift at k = 5
        runtime.on_input('com_state', ComState(t, np.array([x, 0.0, 0.62]),
                                               np.array([0.6, 0.0, 0.0])), t)
        pending.append((t + late_ticks * 1e-3, t, np.array([0.01 * (k - 2), 0.0, 0.0])))
        while pending and pending[0][0] <= t + 1e-9:
            _, stamp, zmp = pending.pop(0)
            runtime.on_input('zmp', ZmpSample(stamp, zmp), t)
            for role in ('lfsensor', 'rfsensor'):
                runtime.on_input(role, WrenchSample(stamp, role, np.array([0, 0, weight / 2]),
                                                    np.zeros(3)), t)
        res = runtime.tick(t)
        if res.replanned:
            return res.plan
    raise AssertionError('the push did not trigger a replan')


@pytest.mark.parametrize('late_ticks', [1, 3])
def test_a_zmp_late_by_a_few_ticks_gives_the_decision_of_one_on_time(runtime, late_ticks):
    """
    Judge a state with the ZMP of its own stamp if that arrives within node.pair_wait_s.

    The decision is taken that much later, so it acts that much later, from the same sample
    run forward (prediction) to the same steps within the delay.
    """
    on_time = _plan_when_the_zmp_arrives_late(runtime, 40.0, 0)
    runtime.reset()
    runtime.inputs.clear()
    late = _plan_when_the_zmp_arrives_late(runtime, 40.0, late_ticks)
    assert late.t0_s - on_time.t0_s == pytest.approx(late_ticks * 1e-3, abs=1e-9)
    assert [s.side for s in late.footsteps] == [s.side for s in on_time.footsteps]
    for a, b in zip(late.footsteps, on_time.footsteps):
        assert math.hypot(a.x - b.x, a.y - b.y) <= late_ticks * 1e-2
        assert abs(a.t_land_s - b.t_land_s) <= late_ticks * 1e-3 + 5e-3


def test_a_zmp_later_than_pair_wait_s_is_not_waited_for(runtime):
    """Past the wait the state is judged with the ZMP there is (the previous one)."""
    runtime.params['node.pair_wait_s'] = 0.002
    try:
        on_time = _plan_when_the_zmp_arrives_late(runtime, 50.0, 0)
        runtime.reset()
        runtime.inputs.clear()
        late = _plan_when_the_zmp_arrives_late(runtime, 50.0, 4)
    finally:
        runtime.params['node.pair_wait_s'] = 0.005
    # decided after the 2 ms wait, before the ZMP of its stamp came 4 ms late
    assert 1e-3 - 1e-9 <= late.t0_s - on_time.t0_s <= 3e-3 + 1e-9


def test_the_echo_of_the_awaited_plan_says_from_when_samples_are_judged(runtime):
    """Judging resumes at the later of the act time and the bridge's echo of the plan."""
    from footstep_planner.types import CommandEcho
    runtime._awaiting = 80.015     # the plan's stamp, its act time (s, robot clock)
    runtime.on_input('command_echo', CommandEcho(stamp_s=80.018, trajectory_stamp_s=80.015),
                     80.019)
    runtime._take_echoes(80.019)
    assert runtime._awaiting is None and runtime._judge_from_s == pytest.approx(80.018)


def test_without_an_echo_judging_resumes_at_the_act_time(runtime):
    before = runtime.echo_missing
    runtime._awaiting = 90.015
    runtime._take_echoes(90.015 + runtime.params['node.echo_wait_s'] + 1e-3)
    assert runtime.echo_missing == before + 1
    assert runtime._awaiting is None and runtime._judge_from_s == pytest.approx(90.015)


@pytest.mark.parametrize('seed', [0, 1])
def test_one_push_gives_at_most_two_replans_with_jitter_and_a_late_full_trajectory(seed):
    """
    The live pattern of the spurious re-triggers, in process (the design note node_exits.md).

    Inputs 10 ms late plus up to 10 ms of jitter, outputs 20 + 15 ms, and the whole body
    slow enough (1 piece of 25 frames a tick) that the full trajectory replaces the first
    window about 110 ms after the plan, as on a loaded machine. Before the trigger's
    hysteresis, arrival-gated commands and interpolated reference these seeds replanned
    9 and 7 times ("off plan: kept the running plan" again and again).
    """
    from footstep_planner.config import load_param_file
    from footstep_planner.runtime.planner_runtime import PlannerRuntime
    from footstep_planner.sim.robot_loop import SimulatedRobotLoop
    params = load_param_file()
    params.update({'node.deterministic_work': True, 'node.work_pieces_per_tick': 1,
                   'whole_body.chunk_frames': 25})
    rt = PlannerRuntime(params)
    rt.warm_up()
    loop = SimulatedRobotLoop(rt, input_delay_s=0.010, output_delay_s=0.020,
                              input_jitter_s=0.010, output_jitter_s=0.015, rng=seed)
    t = 100.0
    loop.arm(t)
    for k in range(3000):
        t += 0.001
        if k == 500:
            loop.push([597.0, 0.0, 0.0])   # the paper's push, forward
        loop.step(t)
        assert not loop.driver.fallen, f'fell at {t:.3f} s after {rt.replans} replans'
    assert 1 <= rt.replans <= 2, (rt.replans, rt.replan_reasons, rt.kept_running)
