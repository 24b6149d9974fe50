# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Benchmarks of the singular-LQ core (paper Table I: COM generation 0.48 us, N = 300)."""
from __future__ import annotations

import time

from footstep_planner.bench.stats import summarize_us, time_calls
from footstep_planner.lipm.singular_lq import com_kernel, residual_kernel, SingularLQ
import numba
import numpy as np


@numba.njit(cache=True)
def _com_batch(reps, x0, v0, pref, a, lam, mu, x, v):
    acc = 0.0
    for _ in range(reps):
        acc += com_kernel(x0, v0, pref, a, lam, mu, 1e-12, x, v)
    return acc


@numba.njit(cache=True)
def _forward_batch(reps, x0, v0, pref, a, dt, x, v):
    # baseline: eq. 28 integrated forward as printed (unstable for long N)
    a2dt = a * a * dt
    acc = 0.0
    for _ in range(reps):
        xk, vk = x0, v0
        for k in range(pref.shape[0]):
            x[k] = xk
            v[k] = vk
            xk, vk = xk + vk * dt, vk + a2dt * (xk - pref[k])
        acc += xk
    return acc


@numba.njit(cache=True)
def _residual_batch(reps, p0, xi0, pref, rho):
    acc = 0.0
    for _ in range(reps):
        acc += residual_kernel(p0, xi0 + acc * 1e-300, pref, rho)
    return acc


def _per_call(batch, reps: int, batches: int) -> np.ndarray:
    batch(reps)  # compile / warm
    out = np.empty(batches)
    for i in range(batches):
        t0 = time.perf_counter()
        batch(reps)
        out[i] = (time.perf_counter() - t0) / reps
    return out


def run(quick: bool = False) -> dict:
    lq = SingularLQ(dt_s=0.005, com_height_m=0.62)
    n = 300
    rng = np.random.default_rng(0)
    ref = np.r_[np.zeros(60), 0.12 * np.ones(80), 0.05 * np.ones(n - 140)]
    v0 = lq.nondivergence_residual(0.0, 0.0, 0.0, ref) * lq.omega
    x = np.empty(n)
    v = np.empty(n)
    reps, batches = (200, 50) if quick else (2000, 300)
    com = _per_call(lambda r: _com_batch(r, 0.0, v0, ref, lq.omega, lq.lam, lq.mu, x, v),
                    reps, batches)
    fwd = _per_call(lambda r: _forward_batch(r, 0.0, v0, ref, lq.omega, lq.dt_s, x, v),
                    reps, batches)
    res1 = _per_call(lambda r: _residual_batch(r, 0.0, v0 / lq.omega, ref, lq.rho),
                     reps, batches)
    cands = ref[None, :] + 0.01 * rng.standard_normal((1000, n))
    res1000 = time_calls(lambda: lq.nondivergence_residual(0.0, 0.0, v0, cands),
                         50 if quick else 1000)
    api = time_calls(lambda: lq.com_trajectory(0.0, v0, ref), 200 if quick else 5000)
    com_s = summarize_us(com)
    return {
        'com_generation_n300_us': com_s,
        'com_generation_forward_baseline_us': summarize_us(fwd),
        'com_generation_ratio_vs_forward': float(np.median(com) / np.median(fwd)),
        'com_generation_python_call_us': summarize_us(api),
        'residual_one_us': summarize_us(res1),
        'residual_1000_candidates_us': summarize_us(res1000),
        'com_generation_target_met': bool(com_s['median'] <= 1.0),
    }
