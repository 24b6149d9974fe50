# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
DIRECT global optimisation (Jones, Perttunen, Stuckman 1993), compiled, fixed budget.

The box is scaled to the unit cube. Every rectangle is stored as its centre, the number
of trisections of each side (its "levels") and the cost at the centre. Each iteration:

1. Potentially optimal rectangles: among rectangles of equal size (half-diagonal d) the
   best; of those, every j for which some rate K > 0 makes ``f_j - K d_j`` the lowest of
   all and at least ``eps |f_min|`` below ``f_min`` (Jones 1993, definition 3.1), together
   with every rectangle of j's size that ties with it (our cost is piecewise constant in
   the landing time, so ties are common).
2. Each is divided: sample ``c +- delta e_i`` along all its longest sides, then trisect
   those sides in the order of ``w_i = min(f(c + delta e_i), f(c - delta e_i))``, best
   first, so the best points get the largest rectangles.

The search stops after ``max_iterations`` or before a division would exceed
``max_evaluations``, so the work per replan is bounded and the result deterministic
(ties break by creation order). All storage is preallocated by ``DirectWorkspace``; the
objective is chosen by number from objectives.py (why: see there).
"""
from __future__ import annotations

from footstep_planner.optimizer.direct_buffers import (allocate_buffers, DirectBudget,
                                                       DirectBuffers, DirectObjective,
                                                       MAX_LEVEL)
from footstep_planner.optimizer.objectives import objective, PLACEMENT
import numba
import numpy as np

__all__ = ['allocate_buffers', 'direct_kernel', 'DirectBudget', 'DirectBuffers',
           'DirectObjective', 'DirectWorkspace', 'MAX_LEVEL']


@numba.njit(cache=True, nogil=True)
def _evaluate_at(kind, data, centre, lo, hi, xbuf):
    """Return objective ``kind`` at a unit-cube ``centre`` scaled to the box [lo, hi]."""
    for i in range(lo.shape[0]):
        xbuf[i] = lo[i] + (hi[i] - lo[i]) * centre[i]
    return objective(kind, xbuf, data)


@numba.njit(cache=True, nogil=True)
def _divide(kind, data, lo, hi, xbuf, centres, levels, fvals, order, perm, wbuf, third,
            r, count, best, cap):
    """
    Divide rectangle r (Jones 1993, step 2): sample and trisect its longest sides.

    Samples ``c +- delta e_i`` along the longest sides, then trisects them in the order
    of ``w_i``, best first. Returns (count, best, done); done False when the budget
    ``cap`` (or the resolution) does not allow it, nothing evaluated then.
    """
    n = lo.shape[0]
    lmin = levels[r, 0]
    for i in range(1, n):
        if levels[r, i] < lmin:
            lmin = levels[r, i]
    n_long = 0
    for i in range(n):
        if levels[r, i] == lmin:
            order[n_long] = i
            n_long += 1
    if count + 2 * n_long > cap or lmin >= MAX_LEVEL:
        return count, best, False
    delta = third[lmin + 1]
    first_child = count
    for a in range(n_long):
        i = order[a]
        for sgn in (1.0, -1.0):
            for m in range(n):
                centres[count, m] = centres[r, m]
            centres[count, i] += sgn * delta
            fvals[count] = _evaluate_at(kind, data, centres[count], lo, hi, xbuf)
            if fvals[count] < fvals[best]:
                best = count
            count += 1
        wbuf[a] = min(fvals[count - 2], fvals[count - 1])
    # insertion sort of the long sides by w (stable: ties keep dimension order);
    # perm remembers where each side's two children were stored
    for a in range(n_long):
        perm[a] = a
    for a in range(1, n_long):
        wa = wbuf[a]
        oa = order[a]
        pa = perm[a]
        b = a - 1
        while b >= 0 and wbuf[b] > wa:
            wbuf[b + 1] = wbuf[b]
            order[b + 1] = order[b]
            perm[b + 1] = perm[b]
            b -= 1
        wbuf[b + 1] = wa
        order[b + 1] = oa
        perm[b + 1] = pa
    # trisect in that order: the children along the a-th best side keep the divisions of
    # the sides before it, the centre rectangle takes them all
    for a in range(n_long):
        levels[r, order[a]] += 1
        c = first_child + 2 * perm[a]
        for m in range(n):
            levels[c, m] = levels[r, m]
            levels[c + 1, m] = levels[r, m]
    return count, best, True


@numba.njit(cache=True, nogil=True)
def _search(kind, data, lo, hi, max_evaluations, max_iterations, eps, polish, centres, levels,
            fvals, xbuf, size_best, size_idx, selected, order, perm, wbuf, x_best, tsum,
            third):
    """
    Run the search of ``direct_kernel`` on its unpacked arguments.

    One kernel on purpose: split into named steps taking the bundles (size groups,
    selection, division) it ran 14 % slower on Hartmann-3 and 7 % on the placement cost
    (design note, "direct"). Each iteration: the best rectangle of each size, the
    potentially optimal ones (eq. 3.1-3.2) and their ties, their division.
    """
    n = lo.shape[0]
    cap = min(max_evaluations, centres.shape[0])
    third[0] = 1.0
    for i in range(1, MAX_LEVEL + 2):
        third[i] = third[i - 1] / 3.0
    for i in range(n):
        centres[0, i] = 0.5
        levels[0, i] = 0
    fvals[0] = _evaluate_at(kind, data, centres[0], lo, hi, xbuf)
    count = 1
    best = 0
    # tsum[i]: total trisections of rectangle i
    iterations = 0
    n_sizes = size_best.shape[0]
    done = cap < 1 + 2 * n
    while iterations < max_iterations and not done:
        iterations += 1
        # best rectangle of each size; size index = total trisections (larger = smaller d)
        t_max = 0
        for r in range(count):
            t = 0
            for i in range(n):
                t += levels[r, i]
            tsum[r] = t
            if t > t_max:
                t_max = t
        t_max = min(t_max, n_sizes - 1)
        for t in range(t_max + 1):
            size_idx[t] = -1
        for r in range(count):
            t = tsum[r]
            if t > t_max:
                continue
            if size_idx[t] < 0 or fvals[r] < size_best[t]:
                size_best[t] = fvals[r]
                size_idx[t] = r
        # compact the sizes present: (half-diagonal, best f, rectangle), largest first
        n_groups = 0
        for t in range(t_max + 1):
            j = size_idx[t]
            if j >= 0:
                selected[n_groups] = j
                size_best[n_groups] = _half_diagonal(levels, j, n, third)
                n_groups += 1
        f_min = fvals[best]
        target = f_min - eps * abs(f_min)
        # Groups are tested from the smallest up, and a smaller group already rejected no
        # longer bounds the rate from below: the order in which Gablonsky's DIRECT 2.0.4
        # (the code behind scipy.optimize.direct) applies the test of eq. 3.1-3.2.
        n_sel = 0
        for g in range(n_groups - 1, -1, -1):
            j = selected[g]
            dj = size_best[g]
            fj = fvals[j]
            k_low = 0.0
            k_high = np.inf
            ok = True
            for u in range(n_groups):
                if u == g or size_best[u] < 0.0:   # negative size marks a rejected group
                    continue
                i = selected[u]
                di = size_best[u]
                k = (fvals[i] - fj) / (di - dj)
                if k <= 0.0:
                    ok = False  # a larger one is no worse, or a smaller one is no better
                    break
                if di > dj:
                    k_high = min(k_high, k)
                else:
                    k_low = max(k_low, k)
            if ok and k_low > k_high:
                ok = False
            if ok and k_high < np.inf and fj - k_high * dj > target:
                ok = False  # cannot beat f_min by eps|f_min| (Jones 1993, eq. 3.2)
            if ok:
                size_idx[n_sel] = j   # groups are read from `selected`, picks go here
                n_sel += 1
                n_sel = _add_ties(tsum, fvals, count, j, size_idx, n_sel)
            else:
                size_best[g] = -dj
        for q in range(n_sel):
            count, best, ok = _divide(kind, data, lo, hi, xbuf, centres, levels, fvals,
                                      order, perm, wbuf, third, size_idx[q], count, best, cap)
            if not ok:
                done = True
                break
    # local polish: divide the incumbent's rectangle again, spending a few evaluations
    # where the answer is instead of stopping mid-refinement
    for _ in range(polish):
        count, best, ok = _divide(kind, data, lo, hi, xbuf, centres, levels, fvals, order,
                                  perm, wbuf, third, best, count, best, cap)
        if not ok:
            break
    for i in range(n):
        x_best[i] = lo[i] + (hi[i] - lo[i]) * centres[best, i]
    return fvals[best], count, iterations


@numba.njit(cache=True, nogil=True)
def _add_ties(tsum, fvals, count, j, picks, n_sel):
    """
    Append the other rectangles of j's size whose f ties with f_j (within 1e-13).

    Jones 1993 divides every rectangle of the chosen size with the chosen value, not
    just one (``tsum`` = total trisections; f_j is the smallest of its size).
    """
    t_j = tsum[j]
    f_j = fvals[j]
    for r in range(count):
        if r == j or tsum[r] != t_j or fvals[r] - f_j > 1e-13 or fvals[r] < f_j:
            continue
        if n_sel < picks.shape[0]:
            picks[n_sel] = r
            n_sel += 1
    return n_sel


@numba.njit(cache=True, nogil=True, inline='always')
def _half_diagonal(levels, r, n, third):
    """Return the half-diagonal of rectangle r in the unit cube."""
    acc = 0.0
    for i in range(n):
        s = third[levels[r, i]]
        acc += s * s
    return 0.5 * np.sqrt(acc)


@numba.njit(cache=True, nogil=True)
def direct_kernel(obj, budget, buf):
    """
    Minimise ``obj`` (a DirectObjective) within ``budget``, in the storage ``buf``.

    The search stops after ``budget.max_iterations`` or before a division would exceed
    the evaluations; then ``budget.polish`` divisions of the incumbent's rectangle.

    Returns
        ``(f_best, evaluations, iterations)``; the minimiser is written to ``buf.x_best``.

    """
    kind, data, lo, hi = obj
    return _search(kind, data, lo, hi, budget.max_evaluations, budget.max_iterations,
                   budget.eps, budget.polish, buf.centres, buf.levels, buf.fvals, buf.xbuf,
                   buf.size_best, buf.size_idx, buf.selected, buf.order, buf.perm, buf.wbuf,
                   buf.x_best, buf.tsum, buf.third)


@numba.njit(cache=True, nogil=True)
def _direct_from_python(objective, budget, buffers):
    """
    Run ``direct_kernel`` on the bundles passed from Python as plain tuples.

    numba's dispatcher takes plain tuples from Python several times faster than
    NamedTuples (design note, "direct"); the names are put back here, at no cost.
    """
    return direct_kernel(DirectObjective(*objective), DirectBudget(*budget),
                         DirectBuffers(*buffers))


class DirectWorkspace:
    """
    Preallocated storage for ``direct_kernel`` in ``n_dims`` up to ``max_evaluations``.

    ``minimize`` runs one search without allocating (except for numba's small per-call
    table).
    """

    def __init__(self, n_dims: int, max_evaluations: int):
        if n_dims < 1 or max_evaluations < 1:
            raise ValueError('n_dims and max_evaluations must be >= 1')
        self.n_dims = int(n_dims)
        self.max_evaluations = int(max_evaluations)
        self.buffers = allocate_buffers(self.n_dims, self.max_evaluations)
        self._buffers_tuple = tuple(self.buffers)   # what crosses into numba

    def minimize(self, kind: int, data, lo, hi, max_iterations: int, eps: float = 1e-4,
                 max_evaluations: int | None = None, polish: int = 0):
        """
        Run DIRECT on objective number ``kind`` over the box [lo, hi].

        Args:
            kind: objective number (objectives.py); ``data`` its data array.
            lo: (n,) lower corner of the box, in the objective's units.
            hi: (n,) upper corner.
            max_iterations: division rounds at most.
            eps: epsilon of potential optimality (Jones 1993, eq. 3.2).
            max_evaluations: evaluation budget (default: the workspace's).
            polish: extra divisions of the incumbent's rectangle after the iterations.

        Returns
            ``(x_best copy, f_best, evaluations, iterations)``.

        """
        budget = (self.max_evaluations if max_evaluations is None else int(max_evaluations),
                  int(max_iterations), float(eps), int(polish))   # a DirectBudget's fields
        f, count, it = _direct_from_python((int(kind), data, lo, hi), budget,
                                           self._buffers_tuple)
        return self.buffers.x_best.copy(), float(f), int(count), int(it)

    def minimize_placement(self, prob, lo, hi, max_iterations: int, eps: float = 1e-4,
                           max_evaluations: int | None = None, polish: int = 0):
        """Run DIRECT on the foot placement cost of the prepared problem ``prob``."""
        return self.minimize(PLACEMENT, prob, lo, hi, max_iterations, eps, max_evaluations,
                             polish)
