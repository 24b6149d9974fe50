# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Parameterisation of the three recovery steps (paper section IV-V).

The paper's five search parameters are x, y of the first two steps and the first landing
time. The ZMP reference is a step function (m): ``p0`` for samples 0, 1 (section IV fixes
``p_ref_0 = p_ref_1 = p0``), then the stance foot B while foot A swings, A's landing point
P1 while B swings, B's landing point P2 while A swings again, and from the third landing
on the centre of P2 and P3, where P3 closes the feet at the nominal width beside P2.

Eq. 30 (one linear equation per axis) is solved for P2, so DIRECT searches the box of
(x1, y1, t1): the first step's position, bounded by the step limits around the stance
foot, and its landing time. With step-function ZMP only the jumps contribute to eq. 30:

    0 = p0 - xi0 + rho^2 (B - p0) + rho^k1 (P1 - B) + rho^k2 (P2 - P1) + rho^k3 (C - P2)

with ``C - P2 = (P3 - P2)/2`` a constant, so P2 follows in closed form.

Which foot steps first: the one on the side the divergent component lies towards
(``first_foot``). Stepping outward with that foot keeps the legs uncrossed; the other
foot would have to cross in front of it to reach the same place.
"""
from __future__ import annotations

from footstep_planner.optimizer import problem as pb
import numba
import numpy as np


def first_foot(xi_y: float, left_y: float, right_y: float, left_contact: bool = True,
               right_contact: bool = True, deadband_m: float = 0.0) -> str:
    """
    'left' or 'right': the foot that takes the first recovery step.

    A foot already in the air steps first. In double support, the foot on the side the
    DCM ``xi_y`` (m) lies towards, measured from the centre of the soles; within
    ``deadband_m`` (a forward/backward push) the left foot by convention.
    """
    if left_contact and not right_contact:
        return 'right'
    if right_contact and not left_contact:
        return 'left'
    offset = xi_y - 0.5 * (left_y + right_y)
    if offset < -deadband_m:
        return 'right'
    return 'left'


@numba.njit(cache=True, nogil=True)
def landing_samples(t1_s, dt_s, n_swing, n_samples, k_lift):
    """
    Return the sample indices (k1, k2, k3) of the three landings.

    For a first landing at ``t1_s`` (s after the replan); later steps follow every
    ``n_swing`` samples. k1 is clamped so that the first swing lasts at least one sample and
    the third landing is in the horizon.
    """
    k1 = int(t1_s / dt_s + 0.5)
    if k1 < k_lift + 1:
        k1 = k_lift + 1
    k_max = n_samples - 1 - 2 * n_swing
    if k1 > k_max:
        k1 = k_max
    return k1, k1 + n_swing, k1 + 2 * n_swing


@numba.njit(cache=True, nogil=True)
def second_step(prob, x1, y1, k1, k2, k3):
    """P2 (m) from eq. 30 on each axis, given P1 = (x1, y1) and the landing samples."""
    o_rho = pb.RHO_POW
    r2 = prob[o_rho + pb.LIFT_SAMPLE]
    r1 = prob[o_rho + k1]
    rk2 = prob[o_rho + k2]
    r3 = prob[o_rho + k3]
    half_off_y = 0.5 * prob[pb.SGN] * prob[pb.W_NOM]  # C - P2 = (P3 - P2) / 2; x part is 0
    p0x, p0y = prob[pb.P0X], prob[pb.P0Y]
    bx, by = prob[pb.BX], prob[pb.BY]
    x2 = (prob[pb.XI0X] - p0x - r2 * (bx - p0x) - r1 * (x1 - bx) + rk2 * x1) / rk2
    y2 = (prob[pb.XI0Y] - p0y - r2 * (by - p0y) - r1 * (y1 - by) + rk2 * y1
          - r3 * half_off_y) / rk2
    return x2, y2


@numba.njit(cache=True, nogil=True)
def third_step(prob, x2, y2):
    """P3 (m): foot A closes beside P2 at the nominal width."""
    return x2, y2 + prob[pb.SGN] * prob[pb.W_NOM]


def search_box(prob: np.ndarray, margin_fraction: float = 0.0):
    """
    Return the bounds (lo, hi) of the DIRECT box (x1 m, y1 m, t1 s).

    The first step lies within the step length and width limits around the stance foot B,
    on A's side of it, landing within the state's window ``prob[T1_MIN] .. prob[T1_MAX]``
    (``set_state``). ``margin_fraction`` widens each side by that fraction of its range, so
    that DIRECT's first samples fall on the limits (design note, "params (optimizer)").
    """
    bx, by, sgn = prob[pb.BX], prob[pb.BY], prob[pb.SGN]
    length = prob[pb.L_MAX]
    y_a = by + sgn * prob[pb.W_MIN]
    y_b = by + sgn * prob[pb.W_MAX]
    lo = np.array([bx - length, min(y_a, y_b), prob[pb.T1_MIN]])
    hi = np.array([bx + length, max(y_a, y_b), prob[pb.T1_MAX]])
    pad = margin_fraction * (hi - lo)
    return lo - pad, hi + pad


def step_positions(prob: np.ndarray, z) -> tuple:
    """``(k1, k2, k3), P1, P2, P3`` for search parameters ``z = (x1, y1, t1)``."""
    k1, k2, k3 = landing_samples(float(z[2]), prob[pb.DT], int(prob[pb.N_SWING]),
                                 int(prob[pb.N_SAMPLES]), pb.LIFT_SAMPLE)
    x2, y2 = second_step(prob, float(z[0]), float(z[1]), k1, k2, k3)
    x3, y3 = third_step(prob, x2, y2)
    return (k1, k2, k3), (float(z[0]), float(z[1])), (x2, y2), (x3, y3)


def zmp_reference(prob: np.ndarray, z, n_out: int) -> np.ndarray:
    """Return the stepped ZMP reference (n_out, 2) m for ``z``; held after the third landing."""
    (k1, k2, k3), p1, p2, p3 = step_positions(prob, z)
    ref = np.empty((n_out, 2))
    ref[:] = 0.5 * (np.asarray(p2) + np.asarray(p3))
    ref[:pb.LIFT_SAMPLE] = (prob[pb.P0X], prob[pb.P0Y])
    ref[pb.LIFT_SAMPLE:k1] = (prob[pb.BX], prob[pb.BY])
    ref[k1:k2] = p1
    ref[k2:k3] = p2
    return ref
