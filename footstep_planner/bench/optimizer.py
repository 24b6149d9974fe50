# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Benchmarks of the foot placement optimizer (paper Table I and section IV).

Paper: 1.9 us per evaluation, about 330 us per optimization of about 175 evaluations on
an Intel E8600. Here, over >= 1000 replans from varied pushed states: one evaluation, one
whole DIRECT optimization, the evaluation count, and in the same run the same cost and
budget through ``scipy.optimize.direct`` (Jones' original, ``locally_biased=False``): the
time ratio and how often our minimum is within 1 % of scipy's.

Same budget = the same ``maxfun`` and ``maxiter`` values. scipy counts its initial sample
as iteration 1, so with equal values it makes one division round fewer than we do; the
figures with equal division rounds (``maxiter + 1``) are reported as well
(``scipy_equal_rounds``).
"""
from __future__ import annotations

import math
import time

from footstep_planner.bench.stats import summarize_us
from footstep_planner.optimizer.cost import evaluate
from footstep_planner.optimizer.planner import FootPlacementPlanner, PlannerState
import numba
import numpy as np
from scipy.optimize import direct

TARGETS = {'evaluation_us_median': 1.0, 'optimization_us_median': 100.0,
           'optimization_us_p99': 300.0, 'speedup_vs_scipy': 3.0, 'within_1pct_of_scipy': 0.95}


@numba.njit(cache=True)
def _eval_batch(zs, prob):
    acc = 0.0
    for i in range(zs.shape[0]):
        acc += evaluate(zs[i], prob)
    return acc


def pushed_states(n: int, width_m: float, seed: int = 0):
    """``n`` varied states just after a push: DCM outside the support, some mid-step."""
    rng = np.random.default_rng(seed)
    out: list = []
    while len(out) < n:
        ang = rng.uniform(0, 2 * math.pi)
        speed = rng.uniform(0.25, 1.3)
        com = rng.uniform(-0.04, 0.04, 2)
        zmp = rng.uniform([-0.06, -0.06], [0.06, 0.06])
        contacts = (True, True) if rng.random() < 0.8 else (
            (True, False) if rng.random() < 0.5 else (False, True))
        out.append(PlannerState(zmp=tuple(zmp), com=tuple(com),
                                com_vel=(speed * math.cos(ang), speed * math.sin(ang)),
                                left_sole=(rng.uniform(-0.03, 0.03), width_m / 2),
                                right_sole=(rng.uniform(-0.03, 0.03), -width_m / 2),
                                time_s=float(len(out)), left_contact=contacts[0],
                                right_contact=contacts[1]))
    return out


def _evaluation_times(planner, states) -> list:
    """
    Return the time (s) per evaluation, one batch per state.

    A compiled loop over 2000 candidates spread over each state's box, per call.
    """
    prob = planner.problem
    _, _, _, lo, hi = planner.prepare(states[0])
    zs = lo + (hi - lo) * np.random.default_rng(1).random((2000, 3))
    _eval_batch(zs, prob)
    eval_s = []
    for st in states:
        _, _, _, lo, hi = planner.prepare(st)
        zs[:] = lo + (hi - lo) * np.random.default_rng(2).random((2000, 3))
        t0 = time.perf_counter()
        _eval_batch(zs, prob)
        eval_s.append((time.perf_counter() - t0) / zs.shape[0])
    return eval_s


def _scipy_direct(planner, bounds, max_iterations: int) -> tuple:
    """Return (scipy's result, its time s) with our cost and budget."""
    prob = planner.problem
    t0 = time.perf_counter()
    ref = direct(lambda v: evaluate(v, prob), bounds, maxfun=planner.max_evaluations,
                 maxiter=max_iterations, locally_biased=False)
    return ref, time.perf_counter() - t0


def _searches(planner, states) -> dict:
    """
    Return the per-state figures of our search, scipy's and the replan.

    Our search's time (s) and evaluations, scipy's with the same budget and with equal
    division rounds, whether ours is within 1 %, the replan's time (s).
    """
    out: dict = {k: [] for k in ('opt_s', 'evals', 'scipy_s', 'scipy_evals', 'ok', 'rounds_s',
                                 'rounds_evals', 'rounds_ok', 'replan_s')}
    clock = time.perf_counter
    for st in states:
        _, _, _, lo, hi = planner.prepare(st)
        t0 = clock()
        z, f, count = planner.optimize(lo, hi)
        out['opt_s'].append(clock() - t0)
        out['evals'].append(count)
        bounds = list(zip(lo, hi))
        for prefix, rounds in (('scipy', 0), ('rounds', 1)):
            ref, dt = _scipy_direct(planner, bounds, planner.max_iterations + rounds)
            out[f'{prefix}_s'].append(dt)
            out[f'{prefix}_evals'].append(ref.nfev)
            out['ok' if prefix == 'scipy' else 'rounds_ok'].append(
                f <= ref.fun + 0.01 * abs(ref.fun) + 1e-12)
        t0 = clock()
        planner.replan(st)
        out['replan_s'].append(clock() - t0)
    return out


def run(quick: bool = False) -> dict:
    """Run the optimizer benchmarks; return their figures (us)."""
    planner = FootPlacementPlanner.from_yaml()
    planner.warm_up()
    n_states = 100 if quick else 1000
    states = pushed_states(n_states, planner.params['limits.nominal_width_m'])
    ev = summarize_us(_evaluation_times(planner, states[:200 if quick else 1000]))
    r = _searches(planner, states)
    op = summarize_us(r['opt_s'])
    sp = summarize_us(r['scipy_s'])
    speedup = sp['median'] / op['median']
    within = float(np.mean(r['ok']))
    return {
        'evaluation_us': ev,
        'optimization_us': op,
        'evaluations': {'median': float(np.median(r['evals'])),
                        'mean': float(np.mean(r['evals'])), 'max': int(np.max(r['evals'])),
                        'budget': planner.max_evaluations,
                        'iterations': planner.max_iterations},
        'scipy_direct_us': sp,
        'scipy_evaluations_mean': float(np.mean(r['scipy_evals'])),
        'scipy_equal_rounds': {
            'direct_us': summarize_us(r['rounds_s']),
            'evaluations_mean': float(np.mean(r['rounds_evals'])),
            'speedup_vs_scipy': float(np.median(r['rounds_s']) / np.median(r['opt_s'])),
            'within_1pct_of_scipy': float(np.mean(r['rounds_ok']))},
        'speedup_vs_scipy': float(speedup),
        'within_1pct_of_scipy': within,
        'replan_us': summarize_us(r['replan_s']),
        'optimizer_states': n_states,
        'optimizer_targets_met': {
            'evaluation_us_median': ev['median'] <= TARGETS['evaluation_us_median'],
            'optimization_us_median': op['median'] <= TARGETS['optimization_us_median'],
            'optimization_us_p99': op['p99'] <= TARGETS['optimization_us_p99'],
            'speedup_vs_scipy': speedup >= TARGETS['speedup_vs_scipy'],
            'within_1pct_of_scipy': within >= TARGETS['within_1pct_of_scipy'],
        },
    }
