# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The streamed windows as the bridge sees them, through a 50 ms output delay.

Each window of the full trajectory must start where the bridge is when it arrives (not one
output delay earlier, which the bridge would skip) and arrive a period before the one it
follows runs out: over a whole recovery the bridge never holds before the trajectory's
end, and each window takes over from the one before with the same joint positions and
velocities.
"""
import copy

from footstep_planner.runtime.planner_runtime import PlannerRuntime
from footstep_planner.sim.robot_loop import SimulatedRobotLoop
import msg_adapters as ma
import numpy as np
from test_sim_loop_latency import DT_S, paper_push, planner_params, PUSH_AT_S, T0_S

OUTPUT_DELAY_S = 0.05
RUN_S = 3.5


class BridgeWatch:
    """Wrap the bridge's ``on_trajectory``: each accepted window and how it took over."""

    def __init__(self, core):
        self.core, self._take = core, core.on_trajectory
        core.on_trajectory = self.on_trajectory
        self.windows = []   # (received s, first point due s, last point due s)
        self.joins = []     # (received s, (q, v) of the old window, (q, v) of the new)

    def on_trajectory(self, msg, now_s):
        before = copy.deepcopy(self.core.buffer)
        accepted, why = self._take(msg, now_s)
        if accepted:
            stamp = ma.time_to_s(msg.header.stamp)
            due = [stamp + ma.duration_to_s(p.time_from_start) for p in msg.points]
            self.windows.append((now_s, due[0], due[-1]))
            if before.active:   # the command the next bridge tick writes, old and new
                after = copy.deepcopy(self.core.buffer)
                old = before.sample(now_s + DT_S).copy(), before.velocity.copy()
                new = after.sample(now_s + DT_S).copy(), after.velocity.copy()
                self.joins.append((now_s, old, new))
        return accepted, why


def recovery_with_output_delay():
    """Push forward through 50 ms of output delay; return the runtime, loop and watch."""
    rt = PlannerRuntime(planner_params())
    rt.warm_up()
    loop = SimulatedRobotLoop(rt, output_delay_s=OUTPUT_DELAY_S)
    watch = BridgeWatch(loop.core)
    (push_at_s, force), = paper_push('forward')
    t, holds = T0_S, []
    loop.arm(t)
    for k in range(int(round(RUN_S / DT_S))):
        t += DT_S
        if k == int(round(push_at_s / DT_S)):
            loop.push([force[0], force[1], 0.0])
        loop.step(t)
        if watch.windows and not loop.core.buffer.active:
            holds.append(t)
    return rt, loop, watch, holds


def test_with_a_50ms_output_delay_the_bridge_never_holds_and_windows_join():
    rt, loop, watch, holds = recovery_with_output_delay()
    assert not loop.driver.fallen and rt.replans == 1
    source = rt.joint_plan
    assert source is not None and source.feasible
    end_s = source.t0_s + (source.n_frames - 1) * source.dt_s
    assert len(watch.windows) >= 10 and abs(watch.windows[-1][2] - end_s) < 1e-6
    # holding only once the last point of the whole trajectory is reached
    assert holds and min(holds) >= end_s - 1e-6, (min(holds), end_s)
    # the first window (capped in the trigger tick) and its refinement (the next tick, the
    # same stamp) both arrive before the plan acts
    act_s = watch.windows[0][1]
    firsts = [w for w in watch.windows if abs(w[1] - act_s) < 1e-9]
    assert len(firsts) == 2, firsts
    assert all(received_s < first_s for received_s, first_s, _ in firsts), firsts
    # the streamed windows (after those) start where the bridge is when they arrive:
    # at most one frame before, never after (JTC skips the past; a later start would move
    # from the current command instead)
    for received_s, first_s, _ in watch.windows[len(firsts):]:
        assert 0.0 <= received_s - first_s < source.dt_s + 1e-9, (received_s, first_s)
    # each streamed window takes over from the streamed one before with the same command
    # (the joins before: the refinement over the capped window, the full horizon's first
    # window over the refined one, computed apart)
    streamed = watch.joins[len(firsts):]
    assert len(streamed) >= 8
    for received_s, (q_old, v_old), (q_new, v_new) in streamed:
        np.testing.assert_allclose(q_new, q_old, rtol=0.0, atol=1e-9, err_msg=received_s)
        np.testing.assert_allclose(v_new, v_old, rtol=0.0, atol=1e-7, err_msg=received_s)
    assert PUSH_AT_S < watch.windows[0][0] - T0_S
