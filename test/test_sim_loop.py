# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""SimulatedRobotLoop: the bridge, the mock and the planner on one simulated clock."""
from footstep_planner.runtime.planner_runtime import PlannerRuntime
from footstep_planner.runtime.trigger_pipeline import PIPELINE_TICKS
from footstep_planner.sim.robot_loop import _copy_message, SimulatedRobotLoop
import pytest


@pytest.fixture(scope='module')
def runtime():
    rt = PlannerRuntime()
    rt.warm_up()
    return rt


def test_standing_loop_feeds_every_input_and_the_planner_stays_quiet(runtime):
    runtime.reset()
    loop = SimulatedRobotLoop(runtime)
    loop.arm(50.0)
    for k in range(30):
        sensors, res = loop.step(50.0 + k * 1e-3)
        assert not res.replanned
    assert [t for t, _ in sensors] == ['/joint_states', '/lfsensor', '/rfsensor', '/imu',
                                       '/com_state', '/zmp']
    assert runtime.diagnostics(50.03)['inputs_ok']
    assert loop.core.accepted == 0


def test_a_push_reaches_the_planner_and_its_trajectory_the_bridge(runtime):
    runtime.reset()
    loop = SimulatedRobotLoop(runtime)
    loop.arm(60.0)
    replanned_at = None
    for k in range(400):
        t = 60.0 + k * 1e-3
        if k == 10:
            loop.push([597.0, 0.0, 0.0])
        _, res = loop.step(t)
        if res.replanned and replanned_at is None:
            replanned_at = t
    assert replanned_at is not None and replanned_at > 60.01
    assert loop.core.accepted >= 1 and loop.core.rejected == 0


def test_a_refused_push_is_an_error():
    loop = SimulatedRobotLoop(PlannerRuntime())
    with pytest.raises(RuntimeError, match='push refused'):
        loop.push([float('nan'), 0.0, 0.0])


# --------------------------------------------------------------------- transport latency
#: the deferred whole-body work counted in pieces, not seconds: two runs then publish the
#: same outputs in the same ticks, whatever the machine's load
DETERMINISTIC = {'node.deterministic_work': True, 'node.work_pieces_per_tick': 3}


class RecordingRuntime(PlannerRuntime):
    """
    A PlannerRuntime that logs what it receives: ``received`` [(role, sample, now_s)].

    It takes the bridge's command echoes (handed on when PlannerRuntime itself does).
    """

    accepts_command_echo = True

    def __init__(self, params=None):
        super().__init__(dict(DETERMINISTIC, **(params or {})))
        self.received = []

    def on_input(self, role, sample, now_s):
        self.received.append((role, sample, now_s))
        if role == 'command_echo' and not getattr(PlannerRuntime, 'accepts_command_echo',
                                                  False):
            return True
        return super().on_input(role, sample, now_s)


def pushed_run(loop, t0_s, n_ticks, push_tick=10, step=None):
    """
    Arm, push forward at ``push_tick``, step ``n_ticks`` ms; return a log of the steps.

    Per step ``(tick, now_s, sensors, outputs, plan cost and parameters or None)``, the
    outputs copied when published (the runtime rewrites its pooled messages later).
    """
    step = step or loop.step
    loop.arm(t0_s)
    log = []
    for k in range(n_ticks):
        t = t0_s + k * 1e-3
        if k == push_tick:
            loop.push([597.0, 0.0, 0.0])
        sensors, res = step(t)
        plan = (res.plan.cost, res.plan.params.tolist()) if res.replanned else None
        log.append((k, t, sensors, [(topic, _copy_message(msg)) for topic, msg in res.outputs
                                    if topic != '/diagnostics'], plan))
    return log


def undelayed_step(loop, now_s):
    """
    Step as the loop did before latency and trajectory echoes existed.

    Inputs go straight to the planner, its trajectories straight to the bridge, and the
    output probes' echoes straight back.
    """
    import msg_adapters as ma
    loop.core.tick(now_s)
    loop._ticks += 1
    sensors = []
    if loop._ticks % loop.divider == 0:
        for topic, role, msg, sample in loop._sensor_messages(now_s):
            sensors.append((topic, msg))
            if role is not None:
                loop.runtime.on_input(role, sample, now_s)
    result = loop.runtime.tick(now_s)
    for topic, msg in result.outputs:
        if topic == 'joint_trajectory':
            loop.core.on_trajectory(msg, now_s)
        elif topic == 'output_probe':
            echo = ma.echo_to_time_reference(loop.core.on_probe(msg, now_s)[0])
            loop.runtime.on_input('command_echo', ma.time_reference_to_echo(echo), now_s)
    return sensors, result


def test_without_delays_a_push_takes_exactly_the_undelayed_chains_decisions():
    runs = []
    for delayed in (True, False):
        rt = PlannerRuntime(DETERMINISTIC)
        rt.warm_up()
        loop = SimulatedRobotLoop(rt)
        log = pushed_run(loop, 70.0, 700, step=None if delayed else
                         (lambda t, loop=loop: undelayed_step(loop, t)))
        log = [(k, t, [(topic, m) for topic, m in sensors if topic != '/command_echo'],
                outputs, plan) for k, t, sensors, outputs, plan in log]
        bal = loop.driver.balance
        runs.append((log, (bal.x, bal.y, bal.vx, bal.vy), rt.replans, loop.core.accepted,
                     dict(rt.inputs.received_s)))
    assert runs[0][2] >= 1 and runs[0][3] >= 2
    assert runs[0] == runs[1]   # messages compare field by field, floats exactly


def test_an_input_delay_hands_each_sample_over_late_with_its_own_stamp():
    rt = RecordingRuntime()
    rt.warm_up()
    loop = SimulatedRobotLoop(rt, input_delay_s=0.010)
    loop.arm(80.0)
    for k in range(40):
        loop.step(80.0 + k * 1e-3)
        if k < 10:
            assert rt.received == [], 'nothing may arrive before the delay'
    coms = [(s.stamp_s, t) for role, s, t in rt.received if role == 'com_state']
    assert len(coms) == 30
    assert all(abs(t - stamp - 0.010) < 1e-6 for stamp, t in coms)
    assert rt.diagnostics(80.039)['inputs_ok'] and loop.in_flight() == (50, 0)


def test_jitter_never_reorders_a_stream_and_is_reproducible():
    stamps = []
    for _ in range(2):
        rt = RecordingRuntime()
        rt.warm_up()
        loop = SimulatedRobotLoop(rt, input_delay_s=0.005, input_jitter_s=0.003, rng=11)
        loop.arm(90.0)
        for k in range(200):
            loop.step(90.0 + k * 1e-3)
        stamps.append([(role, s.stamp_s, t) for role, s, t in rt.received])
    assert stamps[0] == stamps[1]
    for role in ('com_state', 'zmp', 'joint_states'):
        mine = [(stamp, t) for r, stamp, t in stamps[0] if r == role]
        assert all(a[0] < b[0] and a[1] <= b[1] for a, b in zip(mine, mine[1:]))
        late_ms = {round(1e3 * (t - stamp)) for stamp, t in mine}
        assert late_ms <= set(range(5, 10)) and len(late_ms) > 1, late_ms


def test_an_output_delay_hands_the_bridge_each_trajectory_late_and_intact():
    # 0.25 s: longer than the runtime's two pooled messages last (a window every 0.1 s),
    # and than most windows: the bridge refuses those as stale, but it receives them all
    rt = PlannerRuntime(DETERMINISTIC)
    rt.warm_up()
    loop = SimulatedRobotLoop(rt, output_delay_s=0.25)
    got, bridge = [], loop.core.on_trajectory

    def on_trajectory(msg, now_s):
        got.append((_content(msg), now_s))
        return bridge(msg, now_s)
    loop.core.on_trajectory = on_trajectory
    log = pushed_run(loop, 75.0, 800)
    sent = [(_content(msg), t) for _, t, _, outputs, _ in log
            for topic, msg in outputs if topic == 'joint_trajectory']
    assert len(got) >= 3 and len(got) == len([s for s in sent if s[1] + 0.25 < 75.8])
    for (content, t_sent), (received, t_got) in zip(sent, got):
        assert received == content and abs(t_got - t_sent - 0.25) < 1e-6
    core = loop.core
    assert core.accepted + core.rejected + core.ignored == len(got)
    probes = sum(topic == 'output_probe' for _, _, _, outputs, _ in log for topic, _ in outputs)
    assert loop.in_flight()[1] == len(sent) - len(got) + probes - loop.probe_echoes_sent


def _content(msg):
    """Return what a trajectory says (the pooled message object is rewritten later)."""
    from msg_adapters import time_to_s
    return (time_to_s(msg.header.stamp), tuple(msg.joint_names),
            tuple((p.time_from_start.sec, p.time_from_start.nanosec, tuple(p.positions))
                  for p in msg.points))


@pytest.mark.parametrize('input_delay_s', [0.0, 0.010])
def test_each_accepted_trajectory_is_echoed_to_the_planner_and_recorded(input_delay_s):
    from msg_adapters import time_reference_to_echo, time_to_s
    rt = RecordingRuntime()
    rt.warm_up()
    loop = SimulatedRobotLoop(rt, input_delay_s=input_delay_s)
    accepted, bridge = [], loop.core.on_trajectory

    def on_trajectory(msg, now_s):
        ok, why = bridge(msg, now_s)
        if ok:
            accepted.append((now_s, time_to_s(msg.header.stamp)))
        return ok, why
    loop.core.on_trajectory = on_trajectory
    log = pushed_run(loop, 85.0, 500)
    recorded = [(t, time_reference_to_echo(m)) for _, t, sensors, _, _ in log
                for topic, m in sensors
                if topic == '/command_echo' and m.source == 'joint_trajectory']
    assert len(accepted) >= 2 and loop.echoes_sent == len(accepted) == len(recorded)
    for (t_accept, stamp), (t_rec, echo) in zip(accepted, recorded):
        assert t_rec == t_accept and echo.trajectory_stamp_s == stamp
        assert abs(echo.stamp_s - t_accept) < 1e-9   # the message carries whole ns
    echoes = [(e, t) for role, e, t in rt.received
              if role == 'command_echo' and e.source == 'joint_trajectory']
    delivered = [(e.stamp_s, e.trajectory_stamp_s, t) for e, t in echoes]
    expected = [(e.stamp_s, e.trajectory_stamp_s, t + input_delay_s) for t, e in recorded
                if t + input_delay_s < 85.5]
    assert len(delivered) == len(expected)
    assert all(a[:2] == b[:2] and abs(a[2] - b[2]) < 1e-6 for a, b in zip(delivered, expected))


def test_a_runtime_that_does_not_take_echoes_gets_none():
    class Plain(PlannerRuntime):
        accepts_command_echo = False

        def on_input(self, role, sample, now_s):
            assert role != 'command_echo'
            return super().on_input(role, sample, now_s)
    rt = Plain(DETERMINISTIC)
    rt.warm_up()
    loop = SimulatedRobotLoop(rt)
    log = pushed_run(loop, 95.0, 300)
    assert loop.core.accepted >= 1 and loop.echoes_sent == loop.core.accepted
    assert sum(topic == '/command_echo' for _, _, s, _, _ in log for topic, _ in s) == \
        loop.echoes_sent + loop.probe_echoes_sent and loop.probe_echoes_sent >= 3


@pytest.mark.parametrize('kwargs', [{'input_delay_s': -0.01}, {'output_delay_s': float('nan')},
                                    {'input_jitter_s': -1.0}])
def test_negative_or_non_finite_delays_are_refused(kwargs):
    with pytest.raises(ValueError, match='finite and >= 0'):
        SimulatedRobotLoop(PlannerRuntime(), **kwargs)


# ------------------------------------------------------------------ the output probes
@pytest.mark.parametrize('input_delay_s', [0.0, 0.030])
def test_probes_cross_the_output_delay_and_their_echoes_the_input_delay(input_delay_s):
    rt = RecordingRuntime()
    rt.warm_up()
    loop = SimulatedRobotLoop(rt, input_delay_s=input_delay_s, output_delay_s=0.050)
    probes, bridge = [], loop.core.on_probe

    def on_probe(msg, now_s):
        probes.append(now_s)
        return bridge(msg, now_s)
    loop.core.on_probe = on_probe
    sent = []
    loop.arm(110.0)
    for k in range(400):
        _, res = loop.step(110.0 + k * 1e-3)
        sent += [110.0 + k * 1e-3 for topic, _ in res.outputs if topic == 'output_probe']
    assert len(sent) == 4 and len(probes) == 4
    assert all(abs(got - t - 0.050) < 1e-6 for t, got in zip(sent, probes))
    echoes = [(e, t) for role, e, t in rt.received if role == 'command_echo']
    assert [e.source for e, _ in echoes] == ['output_probe'] * 4
    assert all(abs(t - e.stamp_s - input_delay_s) < 1e-6 for e, t in echoes)
    assert rt.output_delay.estimate_s == pytest.approx(0.050, abs=1e-6)
    assert rt.output_delay.source == 'probe' and rt.output_delay.refused == 0


def test_the_first_plan_of_a_50ms_output_delay_is_dated_with_the_measured_delay():
    """
    Date the first plan with the delay the probes measured before the push.

    Not node.output_delay_s: its trajectory then reaches the bridge before it acts.
    """
    from msg_adapters import time_to_s
    rt = PlannerRuntime(DETERMINISTIC)
    rt.warm_up()
    loop = SimulatedRobotLoop(rt, output_delay_s=0.050)
    arrived, bridge = [], loop.core.on_trajectory

    def on_trajectory(msg, now_s):
        arrived.append((now_s, time_to_s(msg.header.stamp)))
        return bridge(msg, now_s)
    loop.core.on_trajectory = on_trajectory
    log = pushed_run(loop, 120.0, 700, push_tick=500)
    # the decision in the trigger tick, its first window (and the decision's message) one
    # tick later (runtime/trigger_pipeline.py): the act time counts both ticks
    i = next(i for i, entry in enumerate(log) if entry[4] is not None)
    t = log[i][1]
    decision = next(m for topic, m in log[i + 1][3] if topic == 'planner_decision')
    act_s = time_to_s(decision.header.stamp)
    p = rt.params
    ticks = 1 + PIPELINE_TICKS
    assert act_s == pytest.approx(t + ticks * p['node.tick_period_s'] + 0.050
                                  + p['node.command_margin_s'], abs=1e-6)
    received_s, stamp_s = arrived[0]
    assert stamp_s == pytest.approx(act_s, abs=1e-6) and received_s < act_s
