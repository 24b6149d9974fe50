# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Benchmark of the walking tick (issue 11: "a walking tick (steady) median <= 50 us").

A steady walking tick is what a 1 ms tick does while walking: sample the pattern, and at
each landing regenerate the horizon (``walking.horizon.Walker.tick``). The walk: 0.2 m/s
forward turning at 0.1 rad/s, the packaged parameters (config/planner.yaml) and the
runtime's garbage-collector regime (``collector.TickCollector``), as ``bench.tick``.

Reported beside it, timed in the same run: the regenerating ticks alone, one pattern
generation alone (``WalkingPatternGenerator.generate``: what regenerating every tick
would add), and two baselines: eq. 28 alone on the preview (``SingularLQ.com_trajectory``
on both axes: the floor a regeneration cannot go below) and the interpolation of one
16-column pattern row in numpy (the floor of the sampling).
"""
from __future__ import annotations

from footstep_planner.bench.stats import summarize_us, time_calls
from footstep_planner.config import load_param_file
from footstep_planner.runtime.collector import TickCollector
from footstep_planner.walking.footsteps import SolePose, VelocityCommand
from footstep_planner.walking.horizon import Walker
from footstep_planner.walking.pattern import WalkingState
import numpy as np

TICK_PERIOD_S = 0.001
COMMAND = VelocityCommand(0.2, 0.0, 0.1)
TARGETS = {'walking_tick_us_median': 50.0}


def _walker(params: dict) -> tuple:
    """Return a Walker started on ``COMMAND`` from standing, and its start time (s)."""
    walker = Walker(params)
    h = 0.5 * walker.limits.nominal_width_m
    state = WalkingState(0.0, (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), SolePose(0.0, h, 0.0),
                         SolePose(0.0, -h, 0.0))
    walker.start(state, COMMAND)
    return walker, 0.0


def _ticks(walker: Walker, t_s: float, n: int, collector: TickCollector) -> tuple:
    """Return ``n`` tick durations (s), whether each regenerated, and the next time (s)."""
    import time
    clock = time.perf_counter
    out = np.empty(n)
    regen = np.zeros(n, dtype=bool)
    for i in range(n):
        before = walker.regenerations
        t0 = clock()
        walker.tick(t_s)
        out[i] = clock() - t0
        regen[i] = walker.regenerations != before
        collector.after_tick(t_s)
        t_s += TICK_PERIOD_S
    return out, regen, t_s


def _generation_and_baselines(walker: Walker, runs: int) -> tuple:
    """Return durations (s) of one generation, eq. 28 alone and one row interpolation."""
    gen = walker.generator
    pattern = walker.pattern
    if pattern is None:
        raise RuntimeError('the walker has no pattern: not started')
    state = pattern.state_at(0)
    steps = pattern.steps
    ref = pattern.column(0, 1)
    lq = gen.lq

    def generate():
        gen.generate(state, steps)

    def eq28():
        lq.com_trajectory(state.com[0], state.com_vel[0], ref[:, 0])
        lq.com_trajectory(state.com[1], state.com_vel[1], ref[:, 1])

    table = pattern.table

    def row():
        a = table[10]
        (a + 0.3 * (table[11] - a)).tolist()

    return time_calls(generate, runs), time_calls(eq28, runs), time_calls(row, runs)


def run(quick: bool = False) -> dict:
    """
    Time the steady walking tick, its regenerations, one generation and the baselines.

    Args:
        quick: few runs (smoke test) instead of the full benchmark.

    Returns:
        ``{name: figures}``: durations as ``summarize_us`` gives them (us), the ratios to
        the baselines and whether the target is met.

    """
    collector = TickCollector(period_s=1.0)   # as planner_node
    walker, t_s = _walker(load_param_file())
    _, _, t_s = _ticks(walker, t_s, 3000, collector)   # warm: started, two landings
    collector.start()
    try:
        ticks, regen, _ = _ticks(walker, t_s, 2000 if quick else 60000, collector)
    finally:
        collector.stop()
    generate, eq28, row = _generation_and_baselines(walker, 50 if quick else 2000)
    return {
        'walking_tick_us': summarize_us(ticks),
        'walking_tick_regenerating_us': summarize_us(ticks[regen]),
        'walking_generate_us': summarize_us(generate),
        'walking_eq28_baseline_us': summarize_us(eq28),
        'walking_row_baseline_us': summarize_us(row),
        'walking_generate_ratio_vs_eq28': float(np.median(generate) / np.median(eq28)),
        'walking_tick_ratio_vs_row': float(np.median(ticks) / np.median(row)),
        'walking_preview_samples': int(walker.generator.n),
        'walking_targets_met': bool(np.median(ticks) * 1e6 <= TARGETS['walking_tick_us_median']),
    }
