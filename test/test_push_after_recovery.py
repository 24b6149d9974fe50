# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
A push after a recovery, through the real chain (``SimulatedRobotLoop``, no latency).

Once the last foot of a recovery is down, what is left of its plan is standing on the final
support; a new push must get a new plan's window (feasible, or the least bad the bridge
takes), not the finished plan kept. This is the soak's third push (``demo --soak-s``):
498.5 N to the left after a first recovery, which fell with every replan kept (68 replans)
while the same push from the initial stance recovered.
"""
from test_sim_loop_latency import MAX_REPLANS, run_pushes

FIRST = (0.5, (400.0, 0.0))
SIDEWAYS_N = 498.5


def test_a_sideways_push_after_a_forward_recovery_is_recovered():
    out = run_pushes([FIRST, (4.0, (0.0, SIDEWAYS_N))], run_s=8.0)
    assert out['recovered'], out
    assert out['replans'] <= 1 + MAX_REPLANS, out


def test_the_same_push_from_the_initial_stance_is_recovered():
    # the reference: the second push alone, from standing, is within the planner's reach
    out = run_pushes([(0.5, (0.0, SIDEWAYS_N))], run_s=4.5)
    assert out['recovered'], out
    assert out['replans'] <= MAX_REPLANS, out
