# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""PlannerRuntime: one tick without ROS, its input gate, its parameters, its rebuild."""
import copy
import math

from footstep_planner.runtime.planner_runtime import all_param_specs, PlannerRuntime
from footstep_planner.types import ComState
import msg_adapters as ma
import numpy as np
from planner_samples import standing_inputs
import pytest
from runtime_ticks import diagnostic, echo_probes, probes


def test_standing_robot_does_not_trigger_and_publishes_only_diagnostics_and_probes(runtime):
    sent = []
    for k in range(250):
        standing_inputs(runtime, 10.0 + k * 1e-3)
        res = runtime.tick(10.0 + k * 1e-3)
        assert not res.replanned
        assert all(topic in ('/diagnostics', 'output_probe') for topic, _ in res.outputs)
        sent += [k for topic, _ in res.outputs if topic == 'output_probe']
    assert sent == [0, 100, 200]      # from the first tick on, every node.probe_period_s
    assert runtime.stats.ticks >= 250


def test_stale_input_stops_replanning(runtime):
    standing_inputs(runtime, 40.0)
    runtime.tick(40.0)
    t = 40.0 + 2 * runtime.params['node.input_timeout_s']
    runtime.on_input('com_state', ComState(t, np.array([0.05, 0.0, 0.62]),
                                           np.array([0.6, 0.0, 0.0])), t)
    runtime._next_diag_s = -math.inf
    res = runtime.tick(t)
    assert not res.replanned
    _, level, message, _ = diagnostic(res)
    assert level == ma.ERROR and 'stale' in message


def test_every_parameter_is_declared_once_with_a_range_or_choices():
    specs = all_param_specs()
    names = [s.name for s in specs]
    assert len(names) == len(set(names))
    for s in specs:
        if isinstance(s.default, (int, float)) and not isinstance(s.default, bool):
            assert s.min is not None and s.max is not None, s.name


def test_a_rebuilt_runtime_estimates_the_soles_afresh():
    """
    Estimate the soles from the latest joints and COM in a runtime rebuilt for new params.

    After a parameter change the node builds a new runtime and adopts the inputs; the old
    runtime's estimate was made before its plans moved the feet.
    """
    old = PlannerRuntime()
    standing_inputs(old, 70.0)
    old.planner_state(70.0)                 # the old estimate: soles around x = 0
    standing_inputs(old, 70.001, (0.6, 0.0))  # the robot has since stepped 0.6 m forward
    new = PlannerRuntime()
    new.adopt_inputs(old)
    s = new.planner_state(70.001)
    assert abs(s.left_sole[0] - 0.6) < 0.05 and abs(s.right_sole[0] - 0.6) < 0.05


# ----------------------------------------------------------------- the output probes
def test_probes_go_out_before_any_input_on_their_period_grid():
    rt = PlannerRuntime({'node.probe_period_s': 0.05})
    sent = []
    for t in (1.0, 1.001, 1.049, 1.05, 1.07, 1.2, 1.21):   # 1.2: ticks stalled past one
        sent += [(t, p.stamp_s) for p in probes(rt.tick(t))]
    assert [t for t, _ in sent] == [1.0, 1.05, 1.2]
    assert all(abs(t - stamp) < 1e-9 for t, stamp in sent) and rt.probes_sent == 3
    assert not probes(PlannerRuntime({'node.probe_period_s': 0.0}).tick(1.0))


def test_probes_are_stamped_on_the_robots_clock():
    rt = PlannerRuntime({'node.clock_offset_s': 250.0})
    assert probes(rt.tick(1.0))[0].stamp_s == pytest.approx(251.0, abs=1e-9)


def test_a_rebuilt_runtime_keeps_the_measured_output_delay():
    old = PlannerRuntime()
    echo_probes(old, old.tick(80.0), 0.030)   # the first: sent before the connection
    echo_probes(old, old.tick(80.1), 0.030)
    old.tick(80.15)
    new = PlannerRuntime()
    new.adopt_inputs(old)
    assert new.output_delay.estimate_s == pytest.approx(0.030)
    assert new.probes_sent == 2 and not probes(new.tick(80.16))
    assert probes(new.tick(80.2))


def test_the_tick_after_a_trigger_sends_the_window_corrected_to_the_full_cap():
    # the node's file caps the trigger tick's window (whole_body.window_max_iterations);
    # what the robot gets before it acts must be the uncapped window, bit for bit
    from footstep_planner.config import load_param_file
    from footstep_planner.whole_body.generator import WholeBodyGenerator
    from pipeline_ticks import push_pipeline
    from runtime_ticks import fresh, push, warmed_runtime
    params = load_param_file()
    assert params['whole_body.window_max_iterations'] < params['whole_body.max_iterations']
    rt = warmed_runtime(params)
    uncapped = WholeBodyGenerator(dict(params, **{'whole_body.window_max_iterations': 50}))
    refined, t = 0, 80.0
    for ang in np.linspace(0.0, 2 * np.pi, 8, endpoint=False):
        fresh(rt)
        t += 1.0
        standing_inputs(rt, t)
        rt.tick(t)
        com = (0.035 * np.cos(ang), 0.035 * np.sin(ang))
        vel = (0.5 * np.cos(ang), 0.5 * np.sin(ang))
        first = push_pipeline(rt, t + 1e-3, com, vel)
        assert first.replanned
        sent = first.topic('joint_trajectory')
        if not sent:
            continue
        plan, sent = rt.plan, copy.deepcopy(sent[0][1])   # the pool reuses its messages
        want = uncapped.first_window(plan)
        want = ma.joint_plan_to_trajectory(want, 0, want.n_frames, stamp_s=plan.t0_s)
        after = push(rt, first.times[-1] + 1e-3, com, vel)   # the tick after the one sending
        assert after.stage == 'refinement'
        again = [m for topic, m in after.outputs if topic == 'joint_trajectory']
        if again:
            refined += 1
            assert again == [want]
        else:   # complete in the tick that sent it
            assert sent == want
    assert refined > 0
