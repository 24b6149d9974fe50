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


@numba.njit(cache=True, nogil=True, inline='always')
def _evaluate_at(kind, data, lo, hi, centre, xbuf):
    for i in range(lo.shape[0]):
        xbuf[i] = lo[i] + (hi[i] - lo[i]) * centre[i]
    return objective(kind, xbuf, data)


@numba.njit(cache=True, nogil=True, inline='always')
def _longest_sides(levels, r, order):
    """
    Return the level of rectangle r's longest sides and their number.

    Their indices go to ``order``.
    """
    n = levels.shape[1]
    lmin = levels[r, 0]
    for i in range(1, n):
        if levels[r, i] < lmin:
            lmin = levels[r, i]
    n_long = 0
    for i in range(n):
        if levels[r, i] == lmin:
            order[n_long] = i
            n_long += 1
    return lmin, n_long


@numba.njit(cache=True, nogil=True, inline='always')
def _sample_long_sides(obj, buf, r, n_long, delta, count, best):
    """
    Evaluate ``c +- delta e_i`` along r's long sides and set their ``w_i``.

    Jones 1993, step 2; the children are stored from ``count`` on. Returns the new
    (count, best).
    """
    kind, data, lo, hi = obj
    n = lo.shape[0]
    centres, fvals, order, wbuf, xbuf = buf.centres, buf.fvals, buf.order, buf.wbuf, buf.xbuf
    for a in range(n_long):
        i = order[a]
        for sgn in (1.0, -1.0):
            for m in range(n):
                centres[count, m] = centres[r, m]
            centres[count, i] += sgn * delta
            fvals[count] = _evaluate_at(kind, data, lo, hi, centres[count], xbuf)
            if fvals[count] < fvals[best]:
                best = count
            count += 1
        wbuf[a] = min(fvals[count - 2], fvals[count - 1])
    return count, best


@numba.njit(cache=True, nogil=True, inline='always')
def _sort_sides_by_w(wbuf, order, perm, n_long):
    """
    Sort the long sides by w, insertion sort (stable: ties keep dimension order).

    ``perm`` remembers where each side's two children were stored.
    """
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


@numba.njit(cache=True, nogil=True, inline='always')
def _trisect_in_order(levels, order, perm, r, n_long, first_child):
    """
    Trisect r's long sides, best w first (Jones 1993, step 2).

    The children along the a-th best side keep the divisions of the sides before it, the
    centre rectangle takes them all.
    """
    n = levels.shape[1]
    for a in range(n_long):
        levels[r, order[a]] += 1
        c = first_child + 2 * perm[a]
        for m in range(n):
            levels[c, m] = levels[r, m]
            levels[c + 1, m] = levels[r, m]


@numba.njit(cache=True, nogil=True, inline='always')
def _divide(obj, buf, r, count, best, cap):
    """
    Divide rectangle r (Jones 1993, step 2): sample and trisect its longest sides.

    Returns (count, best, done); done False when the budget ``cap`` (or the resolution)
    does not allow it, nothing evaluated then.
    """
    lmin, n_long = _longest_sides(buf.levels, r, buf.order)
    if count + 2 * n_long > cap or lmin >= MAX_LEVEL:
        return count, best, False
    first_child = count
    count, best = _sample_long_sides(obj, buf, r, n_long, buf.third[lmin + 1], count, best)
    _sort_sides_by_w(buf.wbuf, buf.order, buf.perm, n_long)
    _trisect_in_order(buf.levels, buf.order, buf.perm, r, n_long, first_child)
    return count, best, True


@numba.njit(cache=True, nogil=True, inline='always')
def _start(obj, buf):
    """Fill the table of 3^-l and evaluate the unit cube's centre: rectangle 0."""
    third, centres, levels = buf.third, buf.centres, buf.levels
    third[0] = 1.0
    for i in range(1, MAX_LEVEL + 2):
        third[i] = third[i - 1] / 3.0
    for i in range(obj.lo.shape[0]):
        centres[0, i] = 0.5
        levels[0, i] = 0
    buf.fvals[0] = _evaluate_at(obj.kind, obj.data, obj.lo, obj.hi, centres[0], buf.xbuf)


@numba.njit(cache=True, nogil=True, inline='always')
def _size_groups(buf, count, n):
    """
    Find the best rectangle of each size, compacted largest first into ``selected``.

    Size index = total trisections (larger = smaller half-diagonal). Afterwards
    ``size_best[g]`` holds group g's half-diagonal. Returns the number of groups.
    """
    levels, fvals, tsum, size_best, size_idx = (buf.levels, buf.fvals, buf.tsum,
                                                buf.size_best, buf.size_idx)
    t_max = 0
    for r in range(count):
        t = 0
        for i in range(n):
            t += levels[r, i]
        tsum[r] = t
        if t > t_max:
            t_max = t
    t_max = min(t_max, size_best.shape[0] - 1)
    for t in range(t_max + 1):
        size_idx[t] = -1
    for r in range(count):
        t = tsum[r]
        if t > t_max:
            continue
        if size_idx[t] < 0 or fvals[r] < size_best[t]:
            size_best[t] = fvals[r]
            size_idx[t] = r
    selected, third = buf.selected, buf.third
    n_groups = 0
    for t in range(t_max + 1):
        j = size_idx[t]
        if j >= 0:
            selected[n_groups] = j
            size_best[n_groups] = _half_diagonal(levels, j, n, third)
            n_groups += 1
    return n_groups


@numba.njit(cache=True, nogil=True, inline='always')
def _is_potentially_optimal(buf, g, n_groups, target):
    """
    Test group g by Jones 1993 eq. 3.1-3.2 against the groups not yet rejected.

    True when some rate K > 0 makes ``f_j - K d_j`` the lowest of all and at most
    ``target`` (f_min - eps |f_min|).
    """
    fvals, selected, sizes = buf.fvals, buf.selected, buf.size_best
    dj = sizes[g]
    fj = fvals[selected[g]]
    k_low = 0.0
    k_high = np.inf
    for u in range(n_groups):
        if u == g or sizes[u] < 0.0:   # negative size marks a rejected group
            continue
        di = sizes[u]
        k = (fvals[selected[u]] - fj) / (di - dj)
        if k <= 0.0:
            return False  # a larger one is no worse, or a smaller one is no better
        if di > dj:
            k_high = min(k_high, k)
        else:
            k_low = max(k_low, k)
    if k_low > k_high:
        return False
    # cannot beat f_min by eps|f_min| (eq. 3.2)
    return not (k_high < np.inf and fj - k_high * dj > target)


@numba.njit(cache=True, nogil=True, inline='always')
def _select(buf, count, n_groups, f_min, eps):
    """
    Put the potentially optimal rectangles, and their ties, into ``size_idx``.

    Groups are tested from the smallest up, and a smaller group already rejected no
    longer bounds the rate from below: the order in which Gablonsky's DIRECT 2.0.4 (the
    code behind scipy.optimize.direct) applies eq. 3.1-3.2. Returns how many.
    """
    target = f_min - eps * abs(f_min)
    selected, size_idx, size_best = buf.selected, buf.size_idx, buf.size_best
    n_sel = 0
    for g in range(n_groups - 1, -1, -1):
        if _is_potentially_optimal(buf, g, n_groups, target):
            j = selected[g]
            size_idx[n_sel] = j   # groups are read from `selected`, picks go here
            n_sel += 1
            n_sel = _add_ties(buf.tsum, buf.fvals, count, j, size_idx, n_sel)
        else:
            size_best[g] = -size_best[g]
    return n_sel


@numba.njit(cache=True, nogil=True)
def direct_kernel(obj, budget, buf):
    """
    Minimise ``obj`` (a DirectObjective) within ``budget``, in the storage ``buf``.

    One iteration finds the size groups, selects the potentially optimal rectangles
    (Jones 1993, def. 3.1) and divides them; the search stops after
    ``budget.max_iterations`` or before a division would exceed the evaluations. Then
    ``budget.polish`` divisions of the incumbent's rectangle.

    Returns
        ``(f_best, evaluations, iterations)``; the minimiser is written to ``buf.x_best``.

    """
    n = obj.lo.shape[0]
    cap = min(budget.max_evaluations, buf.centres.shape[0])
    _start(obj, buf)
    count = 1
    best = 0
    iterations = 0
    done = cap < 1 + 2 * n
    fvals, picks = buf.fvals, buf.size_idx
    while iterations < budget.max_iterations and not done:
        iterations += 1
        n_groups = _size_groups(buf, count, n)
        n_sel = _select(buf, count, n_groups, fvals[best], budget.eps)
        for q in range(n_sel):
            count, best, ok = _divide(obj, buf, picks[q], count, best, cap)
            if not ok:
                done = True
                break
    # local polish: divide the incumbent's rectangle again, spending a few evaluations
    # where the answer is instead of stopping mid-refinement
    for _ in range(budget.polish):
        count, best, ok = _divide(obj, buf, best, count, best, cap)
        if not ok:
            break
    lo, hi, x_best, centres = obj.lo, obj.hi, buf.x_best, buf.centres
    for i in range(n):
        x_best[i] = lo[i] + (hi[i] - lo[i]) * centres[best, i]
    return fvals[best], count, iterations


@numba.njit(cache=True, nogil=True, inline='always')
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
    acc = 0.0
    for i in range(n):
        s = third[levels[r, i]]
        acc += s * s
    return 0.5 * np.sqrt(acc)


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
        budget = DirectBudget(
            self.max_evaluations if max_evaluations is None else int(max_evaluations),
            int(max_iterations), float(eps), int(polish))
        f, count, it = direct_kernel(DirectObjective(int(kind), data, lo, hi), budget,
                                     self.buffers)
        return self.buffers.x_best.copy(), float(f), int(count), int(it)

    def minimize_placement(self, prob, lo, hi, max_iterations: int, eps: float = 1e-4,
                           max_evaluations: int | None = None, polish: int = 0):
        """Run DIRECT on the foot placement cost of the prepared problem ``prob``."""
        return self.minimize(PLACEMENT, prob, lo, hi, max_iterations, eps, max_evaluations,
                             polish)
