# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The walking pattern's compiled kernels: ZMP reference, eq. 30 shift, soles, COM.

One call of ``fill_pattern`` writes every sample of a pattern into one table (columns
below), because a pattern is regenerated at every landing from the 1 ms tick and the
Python-level slicing would cost more than the arithmetic (as ``plan_builder``):

1. the reference ZMP, piecewise linear through knots (held at the stance sole during
   single support, moving linearly between the soles during double support), sample 0
   at the current ZMP. Only sample 0: the paper's search fixes samples 0 and 1
   (section IV, ``p_ref_0 = p_ref_1 = p0``), but a pattern regenerated from its own
   state must continue its own reference, and a reference always held at ``p0`` for
   one more sample would never move if regenerated every sample (design note);
2. per axis, the eq. 30 residual of that reference with the last sample held (the
   boundary condition at the end of the preview), removed by a ZMP shift ``d`` that
   decays linearly to 0 over one double-support window: the smallest change of the
   reference that makes the COM of eq. 28 nondivergent from the current state;
3. both soles: the cycloid of ``optimizer.swing.fill_swing`` for z; x, y and the yaw
   follow the same cycloid profile ``s - sin(2 pi s) / (2 pi)`` over the middle of the
   swing only, ``s`` going from 0 to 1 while ``tau`` goes from ``a`` to ``1 - a``
   (``a`` = ``walking.swing_vertical_share``): the sole rises and comes down vertically
   at the ends, so a touch-down detected a few mm above the floor (a real sole's, or the
   mock's ``contact_height_m``) finds the foot already at its landing pose, not short of
   it (doc/design/walking.md, "Walking on the mock");
4. the COM and its velocity of eq. 28 in the stable form of ``lipm.singular_lq``
   (``com_kernel``).
"""
from __future__ import annotations

import math
from typing import NamedTuple

from footstep_planner.lipm.singular_lq import com_kernel, residual_kernel
from footstep_planner.optimizer.swing import fill_swing, TWO_PI
import numba
import numpy as np

# columns of a pattern table: ZMP (m), COM (m), COM velocity (m/s), soles (m, rad), contacts
ZX, ZY, CX, CY, VX, VY = 0, 1, 2, 3, 4, 5
LX, LY, LZ, LYAW, RX, RY, RZ, RYAW = 6, 7, 8, 9, 10, 11, 12, 13
LC, RC = 14, 15
N_COLUMNS = 16


class ZmpKnots(NamedTuple):
    """Knots of the piecewise-linear reference ZMP: time (s after t0), x, y (m); sorted."""

    t_s: np.ndarray
    x: np.ndarray
    y: np.ndarray


class SwingTable(NamedTuple):
    """
    The swings of a pattern, in time order: foot (0 left, 1 right), samples, poses.

    ``k_lift``/``k_land`` sample indices after t0 (a swing in flight has ``k_lift <= 0``),
    start and end poses x, y (m) and yaw (rad).
    """

    foot: np.ndarray
    k_lift: np.ndarray
    k_land: np.ndarray
    sx: np.ndarray
    sy: np.ndarray
    syaw: np.ndarray
    ex: np.ndarray
    ey: np.ndarray
    eyaw: np.ndarray


class PatternGrid(NamedTuple):
    """
    The scalars of one pattern: grid, state, pendulum and eq. 30 window.

    ``n`` samples of ``dt_s`` (s); current ZMP ``p0`` (m), COM (m), COM velocity (m/s);
    both soles' poses at t0 (m, rad; a foot in the air: its lift-off pose); swing height
    (m); the pendulum's ``omega`` (1/s), ``lam``, ``mu`` (``LipmConstants``) and residual
    tolerance (m); the eq. 30 shift's window ``k_shift_from .. k_shift_to`` (samples);
    the share of the swing at each end in which the sole moves only vertically.
    """

    n: int
    dt_s: float
    p0x: float
    p0y: float
    com0x: float
    com0y: float
    vel0x: float
    vel0y: float
    left0: tuple
    right0: tuple
    swing_height_m: float
    omega: float
    lam: float
    mu: float
    residual_tol_m: float
    k_shift_from: int
    k_shift_to: int
    vertical_share: float


class PatternBuffers(NamedTuple):
    """Work arrays of ``n`` samples, reused from one regeneration to the next."""

    pos: np.ndarray      # (n, 3) m, one sole
    acc: np.ndarray      # (n, 3) m/s^2, one sole (unused by the pattern)
    contact: np.ndarray  # (n,) bool, one sole
    ref: np.ndarray      # (n,) m, one axis
    com: np.ndarray      # (n,) m
    vel: np.ndarray      # (n,) m/s


def new_buffers(n: int) -> PatternBuffers:
    """Return work arrays for patterns of ``n`` samples."""
    return PatternBuffers(np.empty((n, 3)), np.empty((n, 3)), np.empty(n, dtype=np.bool_),
                          np.empty(n), np.empty(n), np.empty(n))


@numba.njit(cache=True, nogil=True)
def fill_zmp(knots, grid, table):
    """Write the piecewise-linear reference ZMP (m) into columns ZX, ZY (step 1)."""
    m = knots.t_s.shape[0]
    j = 0
    for k in range(grid.n):
        t = k * grid.dt_s
        while j < m and knots.t_s[j] <= t:
            j += 1
        if j == 0:
            x, y = knots.x[0], knots.y[0]
        elif j == m:
            x, y = knots.x[m - 1], knots.y[m - 1]
        else:
            t_a, t_b = knots.t_s[j - 1], knots.t_s[j]
            f = (t - t_a) / (t_b - t_a) if t_b > t_a else 1.0
            x = knots.x[j - 1] + f * (knots.x[j] - knots.x[j - 1])
            y = knots.y[j - 1] + f * (knots.y[j] - knots.y[j - 1])
        table[k, ZX], table[k, ZY] = x, y
    table[0, ZX], table[0, ZY] = grid.p0x, grid.p0y


@numba.njit(cache=True, nogil=True)
def eq30_shift(table, col, p0, xi0, grid, ref):
    """
    Shift column ``col`` so that eq. 30 holds; return (residual before, shift) in m.

    Residual ``r = p0 - xi0 + sum_i rho^i (q_i - q_(i-1))`` (tail held); the shift
    ``d s_k`` with ``s_k`` falling linearly from 1 at ``k_shift_from`` to 0 at
    ``k_shift_to`` changes it by ``d W``, ``W = sum_i rho^i (s_i - s_(i-1))``, so
    ``d = -r / W``.
    """
    n = grid.n
    for k in range(n):
        ref[k] = table[k, col]
    rho = 1.0 / grid.lam
    r = residual_kernel(p0, xi0, ref, rho)
    a, b = grid.k_shift_from, min(grid.k_shift_to, n)
    span = b - a
    w = 0.0
    w_i = rho ** a
    prev = 0.0
    for k in range(a, b + 1 if b < n else n):
        s = (b - k) / span if k < b else 0.0
        w += w_i * (s - prev)
        prev = s
        w_i *= rho
    d = -r / w
    for k in range(a, b):
        table[k, col] += d * (b - k) / span
    return r, d


@numba.njit(cache=True, nogil=True)
def _swing_rows(table, swings, j, c0, c_contact, k_from, k_to, grid, buf):
    """Write swing ``j`` of ``swings`` into the sole columns from ``c0``, rows k_from..k_to-1."""
    k0, k1 = swings.k_lift[j], swings.k_land[j]
    fill_swing(buf.pos, buf.acc, buf.contact, swings.sx[j], swings.sy[j], swings.ex[j],
               swings.ey[j], k0, k1, grid.dt_s, grid.swing_height_m, k_from, k_to)
    dx, dy = swings.ex[j] - swings.sx[j], swings.ey[j] - swings.sy[j]
    dyaw = swings.eyaw[j] - swings.syaw[j]
    a = grid.vertical_share
    for k in range(k_from, k_to):
        if k <= k0:
            u = 0.0
        elif k >= k1:
            u = 1.0
        else:
            tau = (k - k0) / (k1 - k0)
            s = min(max((tau - a) / (1.0 - 2.0 * a), 0.0), 1.0)
            u = s - math.sin(TWO_PI * s) / TWO_PI
        table[k, c0], table[k, c0 + 1] = swings.sx[j] + dx * u, swings.sy[j] + dy * u
        table[k, c0 + 2] = buf.pos[k, 2]
        table[k, c0 + 3] = swings.syaw[j] + dyaw * u
        table[k, c_contact] = 1.0 if buf.contact[k] else 0.0


@numba.njit(cache=True, nogil=True)
def fill_soles(swings, grid, table, buf):
    """Write both soles' positions (m), yaws (rad) and contacts (step 3)."""
    n = grid.n
    for foot in range(2):
        c0, cc = (LX, LC) if foot == 0 else (RX, RC)
        pose = grid.left0 if foot == 0 else grid.right0
        for k in range(n):
            table[k, c0], table[k, c0 + 1], table[k, c0 + 2] = pose[0], pose[1], 0.0
            table[k, c0 + 3], table[k, cc] = pose[2], 1.0
        k_from = 0
        last = -1
        for j in range(swings.foot.shape[0]):
            if swings.foot[j] == foot:
                last = j
        for j in range(swings.foot.shape[0]):
            if swings.foot[j] != foot:
                continue
            k_to = n if j == last else min(max(swings.k_land[j], 0), n)
            if k_to > k_from:
                _swing_rows(table, swings, j, c0, cc, k_from, k_to, grid, buf)
            k_from = max(k_from, k_to)


@numba.njit(cache=True, nogil=True)
def fill_com(table, grid, buf):
    """Write the COM (m) and its velocity (m/s) of eq. 28 per axis (step 4)."""
    n = grid.n
    for axis in range(2):
        for k in range(n):
            buf.ref[k] = table[k, ZX + axis]
        x0, v0 = (grid.com0x, grid.vel0x) if axis == 0 else (grid.com0y, grid.vel0y)
        com_kernel(x0, v0, buf.ref, grid.omega, grid.lam, grid.mu, grid.residual_tol_m,
                   buf.com, buf.vel)
        for k in range(n):
            table[k, CX + axis] = buf.com[k]
            table[k, VX + axis] = buf.vel[k]


@numba.njit(cache=True, nogil=True)
def fill_pattern(knots, swings, grid, table, buf, out_eq30):
    """
    Write every sample of a pattern into ``table`` (n, N_COLUMNS) (steps 1-4).

    ``out_eq30`` (2, 2) receives per axis the eq. 30 residual before the shift and the
    shift (m).
    """
    fill_zmp(knots, grid, table)
    for axis in range(2):
        p0 = grid.p0x if axis == 0 else grid.p0y
        xi0 = (grid.com0x + grid.vel0x / grid.omega if axis == 0
               else grid.com0y + grid.vel0y / grid.omega)
        r, d = eq30_shift(table, ZX + axis, p0, xi0, grid, buf.ref)
        out_eq30[axis, 0], out_eq30[axis, 1] = r, d
    fill_soles(swings, grid, table, buf)
    fill_com(table, grid, buf)
