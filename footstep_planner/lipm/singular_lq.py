# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Singular LQ preview regulation of the linear inverted pendulum (paper section III-A).

State ``s = [p, x, xdot]`` (ZMP in m, COM in m, COM velocity in m/s) on one horizontal
axis; input ``u`` = ZMP velocity in m/s. The explicit R -> 0 limit of the preview-control
Riccati solution gives

* the gains ``K*`` (eq. 16), ``P*`` (eq. 19) and ``f*_i`` (eq. 20),
* an O(N) recurrence for the preview feed-forward (eq. 25-27),
* the nondivergence condition on the reference ZMP (eq. 30), and
* the COM trajectory that realises a reference (eq. 28).

Two discretisations of the pendulum are offered. ``'euler'`` is the paper's (eq. 5-7,
``lam = 1 + a dt``): use it to reproduce the paper. ``'exact'`` is the zero-order-hold
solution of the continuous pendulum (``lam = e^(a dt)``; design note
doc/design/optimizer_whole_body.md, "singular_lq"): use it for what drives a robot. The
gains K*, P*, f* are always the paper's Euler ones; the discretisation only changes the
nondivergence condition and the COM.

Numerics: eq. 28 run forward multiplies rounding by ``lam^N`` (1e25 at N = 3000, 5 ms).
``com_trajectory`` therefore runs the divergent component ``xi = x + xdot/a`` backward
from the final ZMP (the recurrence of eq. 25-27) and the convergent one
``eta = x - xdot/a`` forward, and adds the divergence that a non-zero eq. 30 residual
really causes in closed form.
"""
from __future__ import annotations

import math
from typing import NamedTuple

from footstep_planner.types import DISCRETIZATIONS
import numba
import numpy as np


class LipmConstants(NamedTuple):
    """The discrete pendulum's constants, as the compiled kernels take them (eq. 7, 28)."""

    omega: float  # the paper's a = sqrt(g / z_h) (1/s)
    lam: float    # xi_(k+1) = lam xi_k - (lam - 1) p_k: the divergent pole
    mu: float     # eta_(k+1) = mu eta_k + (1 - mu) p_k: the convergent pole


def _check_positive(name: str, value: float) -> float:
    value = float(value)
    if not math.isfinite(value) or value <= 0.0:
        raise ValueError(f'{name} must be finite and > 0, got {value!r}')
    return value


def _check_finite_scalar(name: str, value) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be a real number, got {value!r}') from None
    if not math.isfinite(value):
        raise ValueError(f'{name} must be finite, got {value!r}')
    return value


def _check_reference(name: str, zmp_ref, min_len: int = 1) -> np.ndarray:
    ref = np.ascontiguousarray(zmp_ref, dtype=np.float64)
    if ref.ndim not in (1, 2):
        raise ValueError(f'{name} must be 1-D (N,) or 2-D (M, N), got shape {ref.shape}')
    if ref.shape[-1] < min_len:
        raise ValueError(f'{name} needs at least {min_len} samples, got {ref.shape[-1]}')
    if ref.size == 0:
        raise ValueError(f'{name} is empty')
    if not np.all(np.isfinite(ref)):
        raise ValueError(f'{name} contains non-finite values')
    return ref


@numba.njit(cache=True, fastmath=False, nogil=True)
def residual_kernel(p0, xi0, pref, rho):
    """
    Eq. 30 residual for one axis: ``p0 - xi0 + sum_i rho^(i+1) (q_(i+1) - q_i)``.

    ``q_0 = p0`` and ``q_i = pref[i]`` for i >= 1; the tail after the last sample is held,
    so it adds nothing. Units: m.
    """
    acc = 0.0
    w = 1.0
    prev = p0
    for i in range(1, pref.shape[0]):
        w *= rho  # the difference q_i - q_(i-1) is weighted by rho^i
        acc += w * (pref[i] - prev)
        prev = pref[i]
    return p0 - xi0 + acc


@numba.njit(cache=True, nogil=True)
def residual_rows_kernel(p0, xi0, prefs, rho, out):
    """``residual_kernel`` for every row of ``prefs`` (M, N) into ``out`` (M,)."""
    for m in range(prefs.shape[0]):
        out[m] = residual_kernel(p0, xi0, prefs[m], rho)
    return out


@numba.njit(cache=True, fastmath={'contract'}, nogil=True)
def com_kernel(x0, xdot0, pref, a, lam, mu, residual_tol, x_out, xdot_out):
    """
    COM position/velocity (m, m/s) of eq. 28 for every sample, stably.

    ``xi_k = rho (xi_(k+1) + (lam - 1) pref_k)`` backward from ``xi_N = pref_(N-1)``
    (eq. 25-27 in divergent-component form), ``eta_(k+1) = mu eta_k + (1 - mu) pref_k``
    forward, plus ``-r lam^k`` for an eq. 30 residual ``r`` larger than ``residual_tol``.
    Writes ``x_out[k], xdot_out[k]`` for k = 0..N-1 and returns r (m).
    """
    n = pref.shape[0]
    rho = 1.0 / lam
    rc = rho * (lam - 1.0)
    cm = 1.0 - mu
    xi = pref[n - 1]
    eta = x0 - xdot0 / a
    # the two recurrences are independent chains: run them in one loop so they overlap
    for j in range(n):
        k = n - 1 - j
        xi = rho * xi + rc * pref[k]
        x_out[k] = xi  # bounded divergent component, combined below
        xdot_out[j] = eta
        eta = mu * eta + cm * pref[j]
    r = x_out[0] - (x0 + xdot0 / a)
    if abs(r) <= residual_tol:
        r = 0.0
    if r != 0.0:  # the divergence eq. 28 really has when eq. 30 is violated
        growth = r
        for k in range(n):
            x_out[k] -= growth
            growth *= lam
    half_a = 0.5 * a
    for k in range(n):  # independent per sample: vectorises
        xi_k = x_out[k]
        eta_k = xdot_out[k]
        x_out[k] = 0.5 * (xi_k + eta_k)
        xdot_out[k] = half_a * (xi_k - eta_k)
    return r


@numba.njit(cache=True, fastmath={'contract'}, nogil=True)
def com_prefix_kernel(x0, xdot0, pref, a, lam, mu, residual_tol, n_keep, x_out, xdot_out):
    """
    Run ``com_kernel`` for the first ``n_keep`` samples only.

    The same operations, so the same values, for a caller that reads no further (a
    whole-body window of M frames).

    The divergent component still runs backward over the whole reference (eq. 25-27: the
    COM at sample k depends on every later reference sample, and the eq. 30 residual on
    all of them); the convergent component, the residual's divergence and the COM itself
    are only formed for samples 0..n_keep-1. Returns the residual r (m).
    """
    n = pref.shape[0]
    n_keep = min(n_keep, n)
    rho = 1.0 / lam
    rc = rho * (lam - 1.0)
    cm = 1.0 - mu
    xi = pref[n - 1]
    for j in range(n - n_keep):   # the backward pass over the samples not kept
        xi = rho * xi + rc * pref[n - 1 - j]
    eta = x0 - xdot0 / a
    for j in range(n_keep):
        k = n_keep - 1 - j
        xi = rho * xi + rc * pref[k]
        x_out[k] = xi
        xdot_out[j] = eta
        eta = mu * eta + cm * pref[j]
    r = x_out[0] - (x0 + xdot0 / a)
    if abs(r) <= residual_tol:
        r = 0.0
    if r != 0.0:
        growth = r
        for k in range(n_keep):
            x_out[k] -= growth
            growth *= lam
    half_a = 0.5 * a
    for k in range(n_keep):
        xi_k = x_out[k]
        eta_k = xdot_out[k]
        x_out[k] = 0.5 * (xi_k + eta_k)
        xdot_out[k] = half_a * (xi_k - eta_k)
    return r


@numba.njit(cache=True, fastmath=False, nogil=True)
def feedforward_kernel(pref, a, dt, lam, out):
    """
    u_ff_k = sum_(i>=1) f*_i pref_(k+i) (eq. 24) by the recurrence of eq. 25-27.

    ``S_k = sum_(j>=0) rho^j pref_(k+1+j)``, so ``S_(k-1) = pref_k + S_k / lam`` (eq. 25),
    ``S_(N-1) = pref_(N-1) lam / (a dt)`` for the held tail (eq. 27) and
    ``u_k = pref_(k+1)/dt - a (2 + a dt) S_k / lam^2`` (eq. 26; the paper prints
    ``pref_k``, which is its index shift of S). Units: m/s.
    """
    n = pref.shape[0]
    ad = a * dt
    s = pref[n - 1] * lam / ad
    gain = a * (2.0 + ad) / (lam * lam)
    for k in range(n - 1, -1, -1):
        nxt = pref[k + 1] if k + 1 < n else pref[n - 1]
        out[k] = nxt / dt - gain * s
        s = pref[k] + s / lam
    return out


class SingularLQ:
    """
    Explicit R -> 0 preview regulator of the LIPM on one axis (paper eq. 5-30).

    Args:
        dt_s: sample period in s (> 0).
        com_height_m: COM height z_h above the ZMP plane in m (> 0).
        gravity_mps2: gravity in m/s^2 (> 0).
        discretization: ``'euler'`` (paper, eq. 5) or ``'exact'`` (zero-order hold of the
            continuous pendulum) for the nondivergence condition and the COM.
        residual_tol_m: an eq. 30 residual at or below this (m) is rounding and is not
            propagated by ``com_trajectory``.

    Raises:
        ValueError: a non-positive or non-finite figure, or an unknown discretization.

    """

    def __init__(self, dt_s: float = 0.005, com_height_m: float = 0.62,
                 gravity_mps2: float = 9.80665, discretization: str = 'euler',
                 residual_tol_m: float = 1e-12):
        self.dt_s = _check_positive('dt_s', dt_s)
        self.com_height_m = _check_positive('com_height_m', com_height_m)
        self.gravity_mps2 = _check_positive('gravity_mps2', gravity_mps2)
        if discretization not in DISCRETIZATIONS:
            raise ValueError(
                f'discretization must be one of {DISCRETIZATIONS}, got {discretization!r}')
        self.discretization = discretization
        self.residual_tol_m = float(residual_tol_m)
        if not (self.residual_tol_m >= 0.0 and math.isfinite(self.residual_tol_m)):
            raise ValueError(f'residual_tol_m must be finite and >= 0, got {residual_tol_m!r}')

        dt, a = self.dt_s, math.sqrt(self.gravity_mps2 / self.com_height_m)
        self.omega = a  # 1/s, the paper's a (eq. 7)
        ad = a * dt
        self._ad = ad
        self._lam_euler = 1.0 + ad
        if discretization == 'euler':
            self.lam = 1.0 + ad          # xi_(k+1) = lam xi_k - (lam - 1) p_k  (eq. 28)
            self.mu = 1.0 - ad           # eta_(k+1) = mu eta_k + (1 - mu) p_k
        else:
            self.lam = math.exp(ad)
            self.mu = math.exp(-ad)
        self.rho = 1.0 / self.lam
        #: the same constants for the compiled kernels (the whole body's correction)
        self.constants = LipmConstants(self.omega, self.lam, self.mu)

        # eq. 5-7
        self.A = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, dt], [-a * a * dt, a * a * dt, 1.0]])
        self.b = np.array([dt, 0.0, 0.0])
        self.c = np.array([1.0, 0.0, 0.0])
        lam_e = self._lam_euler
        # eq. 16 (first entry read as lam/dt + a/lam: the design note, "singular_lq")
        self.K_star = np.array([lam_e / dt + a / lam_e, -(2.0 + ad) / dt,
                                -(2.0 + ad) / (a * dt)])
        # eq. 19 (symmetric)
        p11 = lam_e ** 2
        p12 = -3.0 * ad - ad * ad - 2.0
        p13 = -3.0 * dt - a * dt * dt - 2.0 / a
        p22 = 2.0 / ad + 4.0 * ad + ad * ad + 5.0
        p23 = 2.0 / (dt * a * a) + 4.0 * dt + a * dt * dt + 5.0 / a
        p33 = 2.0 / (a ** 3 * dt) + 4.0 * dt / a + 5.0 / (a * a) + dt * dt
        self.P_star = np.array([[p11, p12, p13], [p12, p22, p23], [p13, p23, p33]])

    # ------------------------------------------------------------------ gains
    def preview_gain(self, i: int) -> float:
        """f*_i of eq. 20 (1/s) for i >= 1."""
        if int(i) != i or i < 1:
            raise ValueError(f'preview index i must be an integer >= 1, got {i!r}')
        i = int(i)
        ad, dt, a = self._ad, self.dt_s, self.omega
        delta = 1.0 / dt if i == 1 else 0.0
        return delta - a * (2.0 + ad) * (1.0 / self._lam_euler) ** (i + 1)

    def preview_gains(self, n: int) -> np.ndarray:
        """f*_1 .. f*_n of eq. 20 as an array of shape (n,), 1/s."""
        if int(n) != n or n < 1:
            raise ValueError(f'n must be an integer >= 1, got {n!r}')
        i = np.arange(1, int(n) + 1, dtype=np.float64)
        f = -self.omega * (2.0 + self._ad) * (1.0 / self._lam_euler) ** (i + 1)
        f[0] += 1.0 / self.dt_s
        return f

    # ------------------------------------------------------------ feedforward
    def feedforward(self, zmp_ref) -> np.ndarray:
        """
        Preview feed-forward u_ff_k (m/s) for every sample of ``zmp_ref`` (m).

        Eq. 24 evaluated by the recurrence eq. 25-27; the reference is held at its last
        value after the end (the constant tail of eq. 27).
        """
        ref = _check_reference('zmp_ref', zmp_ref)
        if ref.ndim == 2:
            return np.stack([self.feedforward(row) for row in ref])
        out = np.empty_like(ref)
        return feedforward_kernel(ref, self.omega, self.dt_s, self._lam_euler, out)

    # ----------------------------------------------------- nondivergence (eq. 30)
    def nondivergence_residual(self, p0, x0, xdot0, zmp_ref):
        """
        Return the right-hand side of eq. 30 (m); zero means the COM will not diverge.

        Args:
            p0: current ZMP on one axis (m).
            x0: COM position on that axis (m).
            xdot0: COM velocity (m/s).
            zmp_ref: (N,) or (M, N) candidate references (m): sample 0 is the current ZMP
                (replaced by ``p0``), sample 1 equals it in the paper's use (section IV),
                the tail is held after the last sample.

        Returns:
            The residual (m): a float, or shape (M,) for 2-D input.

        Raises:
            ValueError: a non-finite state or a malformed reference.

        """
        p0 = _check_finite_scalar('p0', p0)
        x0 = _check_finite_scalar('x0', x0)
        xdot0 = _check_finite_scalar('xdot0', xdot0)
        ref = _check_reference('zmp_ref', zmp_ref)
        xi0 = x0 + xdot0 / self.omega
        if ref.ndim == 1:
            return float(residual_kernel(p0, xi0, ref, self.rho))
        return residual_rows_kernel(p0, xi0, ref, self.rho, np.empty(ref.shape[0]))

    # ------------------------------------------------------------------ COM
    def com_trajectory(self, x0, xdot0, zmp_ref):
        """
        Return the COM position (m) and velocity (m/s) of eq. 28 for every sample.

        Accurate for any horizon (see the module docstring); a reference that violates
        eq. 30 diverges as ``lam^k`` exactly as eq. 28 does.

        Args:
            x0: COM position at sample 0 on one axis (m).
            xdot0: its velocity (m/s).
            zmp_ref: (N,) or (M, N) reference ZMP (m).

        Returns:
            ``(x, xdot)``, each shaped like ``zmp_ref``, with ``x[..., 0] == x0``:
            ``x[k]`` is the state at the start of sample k, driven by ``zmp_ref[k]``.

        Raises:
            ValueError: a non-finite state or a malformed reference.

        """
        x0 = _check_finite_scalar('x0', x0)
        xdot0 = _check_finite_scalar('xdot0', xdot0)
        ref = _check_reference('zmp_ref', zmp_ref)
        x = np.empty_like(ref)
        xdot = np.empty_like(ref)
        if ref.ndim == 1:
            com_kernel(x0, xdot0, ref, self.omega, self.lam, self.mu, self.residual_tol_m,
                       x, xdot)
        else:
            for m in range(ref.shape[0]):
                com_kernel(x0, xdot0, ref[m], self.omega, self.lam, self.mu,
                           self.residual_tol_m, x[m], xdot[m])
        return x, xdot

    def forward_integration(self, x0, xdot0, zmp_ref):
        """Eq. 28 integrated forward as printed (reference only: unstable for long N)."""
        ref = _check_reference('zmp_ref', zmp_ref)
        x = np.empty(ref.shape[-1])
        v = np.empty(ref.shape[-1])
        xk, vk = float(x0), float(xdot0)
        a2 = self.omega ** 2
        for k in range(ref.shape[-1]):
            x[k], v[k] = xk, vk
            if self.discretization == 'euler':
                xk, vk = xk + vk * self.dt_s, vk + a2 * self.dt_s * (xk - ref[k])
            else:  # exact zero-order hold of the continuous pendulum
                ch, sh = math.cosh(self._ad), math.sinh(self._ad)
                d = xk - ref[k]
                xk, vk = ref[k] + d * ch + vk * sh / self.omega, d * self.omega * sh + vk * ch
        return x, v

    def __repr__(self) -> str:
        return (f'SingularLQ(dt_s={self.dt_s}, com_height_m={self.com_height_m}, '
                f'gravity_mps2={self.gravity_mps2}, discretization={self.discretization!r})')
