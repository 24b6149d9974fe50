# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The objectives DIRECT can minimise, selected by a compile-time-free integer.

numba cannot cache a compiled function that receives another compiled function as an
argument (its cache index would pickle that function's type, and the machine code embeds a
pointer to it). So ``direct.direct_kernel`` takes an objective *number* and calls
``objective(kind, x, data)``, a plain branch over module-level functions: everything is
cached, and the branch costs nothing next to an evaluation.

Besides the foot placement cost (``PLACEMENT``) the standard DIRECT test set of Jones et al.
(1993) is here, to check the optimiser against ``scipy.optimize.direct`` and the known
minima: Branin, Goldstein-Price, six-hump camel, Hartmann-3.
"""
from __future__ import annotations

import math

from footstep_planner.optimizer.cost import evaluate
import numba

PLACEMENT, BRANIN, GOLDSTEIN_PRICE, SIX_HUMP_CAMEL, HARTMANN3 = 0, 1, 2, 3, 4

# (bounds, known global minimum) of the test functions (Jones et al. 1993, table 1)
TEST_FUNCTIONS = {
    BRANIN: ([(-5.0, 10.0), (0.0, 15.0)], 0.397887),
    GOLDSTEIN_PRICE: ([(-2.0, 2.0), (-2.0, 2.0)], 3.0),
    SIX_HUMP_CAMEL: ([(-3.0, 3.0), (-2.0, 2.0)], -1.031628),
    HARTMANN3: ([(0.0, 1.0)] * 3, -3.862782),
}


@numba.njit(cache=True, nogil=True)
def branin(x):
    b, c, t = 5.1 / (4.0 * math.pi ** 2), 5.0 / math.pi, 1.0 / (8.0 * math.pi)
    return ((x[1] - b * x[0] ** 2 + c * x[0] - 6.0) ** 2
            + 10.0 * (1.0 - t) * math.cos(x[0]) + 10.0)


@numba.njit(cache=True, nogil=True)
def goldstein_price(x):
    a, b = x[0], x[1]
    t1 = 1.0 + (a + b + 1.0) ** 2 * (19.0 - 14.0 * a + 3.0 * a * a - 14.0 * b + 6.0 * a * b
                                     + 3.0 * b * b)
    t2 = 30.0 + (2.0 * a - 3.0 * b) ** 2 * (18.0 - 32.0 * a + 12.0 * a * a + 48.0 * b
                                            - 36.0 * a * b + 27.0 * b * b)
    return t1 * t2


@numba.njit(cache=True, nogil=True)
def six_hump_camel(x):
    a, b = x[0], x[1]
    return (4.0 - 2.1 * a * a + a ** 4 / 3.0) * a * a + a * b + (-4.0 + 4.0 * b * b) * b * b


@numba.njit(cache=True, nogil=True)
def hartmann3(x):
    alpha = (1.0, 1.2, 3.0, 3.2)
    a = ((3.0, 10.0, 30.0), (0.1, 10.0, 35.0), (3.0, 10.0, 30.0), (0.1, 10.0, 35.0))
    p = ((0.3689, 0.1170, 0.2673), (0.4699, 0.4387, 0.7470),
         (0.1091, 0.8732, 0.5547), (0.03815, 0.5743, 0.8828))
    total = 0.0
    for i in range(4):
        s = 0.0
        for j in range(3):
            s += a[i][j] * (x[j] - p[i][j]) ** 2
        total -= alpha[i] * math.exp(-s)
    return total


@numba.njit(cache=True, nogil=True)
def objective(kind, x, data):
    """Objective number ``kind`` at ``x``; ``data`` is the placement problem array."""
    if kind == PLACEMENT:
        return evaluate(x, data)
    if kind == BRANIN:
        return branin(x)
    if kind == GOLDSTEIN_PRICE:
        return goldstein_price(x)
    if kind == SIX_HUMP_CAMEL:
        return six_hump_camel(x)
    return hartmann3(x)
