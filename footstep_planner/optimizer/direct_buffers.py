# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
What ``direct.direct_kernel`` takes: the objective, the budget and preallocated storage.

Three NamedTuples (numba compiles and caches them like tuples) instead of 21 positional
arrays; ``allocate_buffers`` makes the storage once, so a search allocates nothing.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

MAX_LEVEL = 60  # trisections of a side; 3^-60 is far below any useful resolution


class DirectObjective(NamedTuple):
    """What DIRECT minimises: objective number ``kind`` (objectives.py) over [lo, hi]."""

    kind: int
    data: np.ndarray   # the objective's data (the placement problem array)
    lo: np.ndarray     # (n,) lower corner of the box
    hi: np.ndarray     # (n,) upper corner of the box


class DirectBudget(NamedTuple):
    """How much one search may spend (Jones 1993: evaluations, iterations, epsilon)."""

    max_evaluations: int
    max_iterations: int
    eps: float         # epsilon of potential optimality (eq. 3.2)
    polish: int        # extra divisions of the incumbent's rectangle after the iterations


class DirectBuffers(NamedTuple):
    """
    Preallocated storage of one search, M >= budget rectangles in n dimensions.

    Rectangles live in the unit cube; S > n * MAX_LEVEL is the number of sizes.
    """

    centres: np.ndarray    # (M, n) rectangle centres
    levels: np.ndarray     # (M, n) int64 trisections of each side
    fvals: np.ndarray      # (M,) objective at each centre
    tsum: np.ndarray       # (M,) int64 total trisections: the size index
    xbuf: np.ndarray       # (n,) a centre scaled to the box
    size_best: np.ndarray  # (S,) best f per size, then the groups' half-diagonals
    size_idx: np.ndarray   # (S,) int64 best rectangle per size, then the picks
    selected: np.ndarray   # (S,) int64 the groups' rectangles, largest first
    order: np.ndarray      # (n,) int64 long sides of the rectangle being divided
    perm: np.ndarray       # (n,) int64 where each long side's children were stored
    wbuf: np.ndarray       # (n,) w_i of each long side
    x_best: np.ndarray     # (n,) the minimiser, in the box
    third: np.ndarray      # (MAX_LEVEL + 2,) 3^-l


def allocate_buffers(n_dims: int, max_evaluations: int) -> DirectBuffers:
    """Return zeroed DirectBuffers for searches in ``n_dims`` of up to ``max_evaluations``."""
    m = max_evaluations + 2 * n_dims   # the last division may overshoot by one rectangle
    s = n_dims * MAX_LEVEL + 1
    i64 = np.int64
    return DirectBuffers(
        centres=np.zeros((m, n_dims)), levels=np.zeros((m, n_dims), dtype=i64),
        fvals=np.zeros(m), tsum=np.zeros(m, dtype=i64), xbuf=np.zeros(n_dims),
        size_best=np.zeros(s), size_idx=np.zeros(s, dtype=i64),
        selected=np.zeros(s, dtype=i64), order=np.zeros(n_dims, dtype=i64),
        perm=np.zeros(n_dims, dtype=i64), wbuf=np.zeros(n_dims), x_best=np.zeros(n_dims),
        third=np.zeros(MAX_LEVEL + 2))
