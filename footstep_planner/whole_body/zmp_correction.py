# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Iterative ZMP correction, LIPM -> multi-link model (paper III-B, Fig. 1): the kernels.

One iteration regenerates the COM from the reference ZMP (eq. 28, ``com_kernel``) after
restoring eq. 30 by a shift of the reference along ``shape``, poses the body, computes
the multi-link ZMP from the momentum and feeds its error back, ``pref_k -= gain e_k``;
the three samples of delay (eq. 21 and two forward differences) are compensated by
indexing ``zmp[k]`` at the sample it belongs to. ``stop_code`` decides when to stop:
within ``tolerance_m``, at the fixed point no correction moves (the eq. 30-weighted
mean error, ``zmp_offset``), a growing or stalling error, or the iteration cap.
``correction_loop`` runs these kernels in order; why each rule is as it is, and what was
measured, is in doc/design/optimizer_whole_body.md ("zmp_correction").
"""
from __future__ import annotations

import math
from typing import NamedTuple

from footstep_planner.lipm.singular_lq import com_kernel, com_prefix_kernel, residual_kernel
from footstep_planner.whole_body.kinematics import trajectory_momentum
from footstep_planner.whole_body.multilink_zmp import MIN_NORMAL_FORCE_FRACTION, zmp_from_momentum
from footstep_planner.whole_body.posture import BodyTrajectory, pose_frames
import numba
import numpy as np

STOP_CONVERGED = 0
STOP_ITERATION_CAP = 1
STOP_IK_FAILED = 2
STOP_FLOOR_PULL = 3
STOP_DIVERGED = 4
STOP_STALLED = 5
STOP_AT_OFFSET = 6
CONTINUE = -1
STOP_TEXT = {STOP_CONVERGED: 'converged', STOP_ITERATION_CAP: 'iteration cap reached',
             STOP_IK_FAILED: 'leg IK failed', STOP_FLOOR_PULL: 'normal force <= 0',
             STOP_DIVERGED: 'error grew (kept the best iteration)',
             STOP_STALLED: 'stalled (what is left is the uncorrectable offset)',
             STOP_AT_OFFSET: 'at the offset (within tolerance of the error no correction '
                             'removes)'}


class CorrectionWork(NamedTuple):
    """The correction's arrays for N samples (the plan plus two held ones)."""

    pref: np.ndarray      # (2, N) reference ZMP being corrected (m)
    com: np.ndarray       # (2, N) LIPM COM from pref (m)
    comdot: np.ndarray    # (2, N) its velocity (m/s)
    offset: np.ndarray    # (2, N) waist minus scaled COM (m)
    base_p: np.ndarray    # (N, 3) waist positions (m)
    q: np.ndarray         # (N, 12) joint angles (rad)
    status: np.ndarray    # (N, 2) int64 leg IK codes
    com_ml: np.ndarray    # (N, 3) multi-link COM (m)
    h: np.ndarray         # (N, 6) centroidal momentum [P kg m/s, L kg m^2/s]
    zmp: np.ndarray       # (2, N) multi-link ZMP (m)
    shape: np.ndarray     # (N,) how the eq. 30 shift is spread over the samples


class CorrectionSettings(NamedTuple):
    """The loop's parameters (``whole_body.*``) and the physics it needs."""

    m_frames: int         # frames corrected (the window), M <= N - 2
    max_iterations: int
    com_alignment_passes: int  # Newton steps aligning the first frame's COM
    tolerance_m: float    # converged when the ZMP error is within this
    gain: float           # share of the error fed back per iteration
    stall_ratio: float    # stop when an iteration leaves more than this share
    height_gain: float    # share of the COM height change taken off the waist
    dt_s: float
    gravity_mps2: float
    floor_z_m: float
    total_mass_kg: float


class CorrectionInputs(NamedTuple):
    """What the loop corrects towards and from: the plan's ZMP, start state, body path."""

    x0: np.ndarray        # (2,) COM at the first frame (m)
    xdot0: np.ndarray     # (2,) its velocity (m/s)
    pplan: np.ndarray     # (2, N) the plan's ZMP (m)
    trajectory: BodyTrajectory  # the waist height is levelled in place
    waist_lead: np.ndarray  # (N,) trajectory.scale - 1: how much the waist leads the COM


@numba.njit(cache=True, fastmath=False, nogil=True)
def posed_frames(m_frames, n_samples):
    """Return how many frames a window of ``m_frames`` poses (+2 the differences read)."""
    return min(m_frames + 2, n_samples)


@numba.njit(cache=True, fastmath=False, nogil=True)
def regenerate_com(pref, x0, xdot0, lipm, com, comdot, shape, n_com=-1):
    """
    Remove the eq. 30 residual from ``pref`` and regenerate the COM by eq. 28.

    ``pref`` (2, N) m is shifted in place by a multiple of ``shape`` (N,) (all ones: a
    constant shift); ``lipm`` are the LipmConstants. Writes the COM (2, N) m and its
    velocity (2, N) m/s; returns the largest shift (m). ``n_com`` >= 0: the COM of the
    first ``n_com`` samples only (the frames a window poses; ``com_prefix_kernel``, the
    same values): eq. 30 and the divergent component still see the whole reference.
    """
    biggest = 0.0
    rho = 1.0 / lipm.lam
    per_unit = residual_kernel(shape[0], 0.0, shape, rho)  # eq. 30 is linear in the shift
    for ax in range(2):
        xi0 = x0[ax] + xdot0[ax] / lipm.omega
        s = residual_kernel(pref[ax, 0], xi0, pref[ax], rho) / per_unit
        for k in range(pref.shape[1]):
            pref[ax, k] -= s * shape[k]
        biggest = max(biggest, abs(s))
        if n_com < 0:
            com_kernel(x0[ax], xdot0[ax], pref[ax], lipm.omega, lipm.lam, lipm.mu, 1e-9,
                       com[ax], comdot[ax])
        else:
            com_prefix_kernel(x0[ax], xdot0[ax], pref[ax], lipm.omega, lipm.lam, lipm.mu, 1e-9,
                              n_com, com[ax], comdot[ax])
    return biggest


@numba.njit(cache=True, fastmath=False, nogil=True)
def align_first_frame(settings, body, inputs, work):
    """
    Put the first frame's multi-link COM on the measured COM, then keep that offset.

    Newton steps on the waist offset of frame 0 (``com_alignment_passes``); every frame's
    offset is then the aligned waist-minus-COM, less the waist lead times the COM.
    """
    x0, lead, offset = inputs.x0, inputs.waist_lead, work.offset
    for ax in range(2):
        work.com[ax, 0] = x0[ax]
        offset[ax, 0] -= lead[0] * x0[ax]
    pose_frames(0, 1, work.com, offset, inputs.trajectory, body, settings.com_alignment_passes,
                work.base_p, work.q, work.status)
    for ax in range(2):
        aligned = offset[ax, 0] + lead[0] * x0[ax]   # waist - COM at the first frame
        for k in range(offset.shape[1]):
            offset[ax, k] = aligned - lead[k] * x0[ax]


@numba.njit(cache=True, fastmath=False, nogil=True)
def evaluate_frames(start, stop, settings, body, inputs, work):
    """
    Pose frames start..stop-1 (posture up to stop+1), their momentum and multi-link ZMP.

    Frames ``start - 2, start - 1`` must already be posed if start > 0 (chunked use).
    Returns ``(IK failures, smallest normal force N)``.
    """
    waist_R = inputs.trajectory.waist_R
    p0 = start + 2 if start > 0 else 0
    fails = pose_frames(p0, stop + 2, work.com, work.offset, inputs.trajectory, body,
                        body.com_passes, work.base_p, work.q, work.status)
    m0 = start + 1 if start > 0 else 0
    trajectory_momentum(work.base_p, waist_R, work.q, settings.dt_s, m0, stop + 1, body.tree,
                        body.scratch, work.com_ml, work.h)
    fz = zmp_from_momentum(work.com_ml, work.h, settings.dt_s, start, stop,
                           settings.total_mass_kg, settings.gravity_mps2, settings.floor_z_m,
                           work.zmp)
    return fails, fz


@numba.njit(cache=True, fastmath=False, nogil=True)
def zmp_error(pplan, work, m_frames):
    """Return the largest distance (m) of the multi-link ZMP from ``pplan`` (frames < M)."""
    zmp = work.zmp
    worst = 0.0
    for k in range(m_frames):
        worst = max(worst, math.hypot(zmp[0, k] - pplan[0, k], zmp[1, k] - pplan[1, k]))
    return worst


@numba.njit(cache=True, fastmath=False, nogil=True)
def apply_correction(pplan, work, m_frames, gain):
    """
    Feed the ZMP error back into the reference, ``pref_k -= gain e_k`` (frames < M).

    The error is delay-aligned by the indexing; when the window reaches the end, the two
    held samples after it follow the last one.
    """
    pref, zmp = work.pref, work.zmp
    n = pref.shape[1]
    for k in range(m_frames):
        pref[0, k] -= gain * (zmp[0, k] - pplan[0, k])
        pref[1, k] -= gain * (zmp[1, k] - pplan[1, k])
    if m_frames + 2 >= n:
        for k in range(m_frames, n):
            pref[0, k] = pref[0, m_frames - 1]
            pref[1, k] = pref[1, m_frames - 1]


@numba.njit(cache=True, fastmath=False, nogil=True)
def level_body(work, waist_z, m_frames, height_gain):
    """
    Lower the waist by ``height_gain`` times the multi-link COM's rise; return it (m).

    Frames 1..M move by the rise above frame 0's COM height, frame M+1 by the step
    extrapolated (``waist_z`` is the trajectory's, changed in place). Why: the LIPM keeps
    its COM at one height, a waist at one height does not (the swing leg lifts), and the
    vertical terms of the multi-link ZMP are no constant the eq. 30 projection can take
    (design note, "level_body").
    """
    com_ml = work.com_ml
    n = waist_z.shape[0]
    last = min(m_frames, n - 1)
    target = com_ml[0, 2]
    worst = 0.0
    step, before = 0.0, 0.0
    for k in range(1, last + 1):
        err = com_ml[k, 2] - target
        worst = max(worst, abs(err))
        before, step = step, height_gain * err
        waist_z[k] -= step
    # frame M+1 (posed for the forward differences only, its COM not computed) moves by
    # the step extrapolated from frames M-1, M: the vertical second difference is
    # 1/dt^2 = 4e4 times any kink, so holding it, or even repeating frame M's step, puts a
    # normal-force spike at the window's end
    for k in range(last + 1, min(m_frames + 2, n)):
        waist_z[k] -= 2.0 * step - before
    return worst


@numba.njit(cache=True, fastmath=False, nogil=True)
def zmp_offset(pplan, work, m_frames, rho):
    """
    Return the eq. 30-weighted mean ZMP error (m, x and y) over frames < M.

    Weights ``(1 - rho) rho^k``, normalised: what no reference correction can remove.
    The multi-link COM starts at the measured state and stays bounded, so (eq. 30
    applied to it) its weighted ZMP is its initial DCM plus the weighted angular-momentum
    and vertical terms, whatever the reference; the plan's is the measured DCM. The
    weights are positive and sum to one, so ``max_k |e_k| >= |offset|``: a lower bound on
    ``zmp_error`` (that no correction lowers it needs M dt >> 1/omega).
    """
    zmp = work.zmp
    sx, sy, ws, wk = 0.0, 0.0, 0.0, 1.0 - rho
    for k in range(m_frames):
        sx += wk * (zmp[0, k] - pplan[0, k])
        sy += wk * (zmp[1, k] - pplan[1, k])
        ws += wk
        wk *= rho
    return sx / ws, sy / ws


@numba.njit(cache=True, fastmath=False, nogil=True)
def beyond_offset(pplan, work, m_frames, rho):
    """
    Return how far the ZMP error is from the correction's fixed point, and its level.

    The fixed point is ``c shape_k``, c (per axis) the multiple of ``shape`` with the
    error's eq. 30-weighted mean (``zmp_offset``): an iteration changes the reference by
    ``-gain e`` and the eq. 30 projection by a multiple of ``shape``, so the reference
    stops changing when the error is such a multiple. Returns ``(max_k |e_k - c shape_k|
    m, |c| m)``: what the correction can still remove, and the error it would end with.
    """
    zmp, shape = work.zmp, work.shape
    ox, oy = zmp_offset(pplan, work, m_frames, rho)
    ws, wsh, wk = 0.0, 0.0, 1.0 - rho
    for k in range(m_frames):
        ws += wk
        wsh += wk * shape[k]
        wk *= rho
    cx, cy = (ox * ws / wsh, oy * ws / wsh) if wsh > 0.0 else (0.0, 0.0)
    worst = 0.0
    for k in range(m_frames):
        worst = max(worst, math.hypot(zmp[0, k] - pplan[0, k] - cx * shape[k],
                                      zmp[1, k] - pplan[1, k] - cy * shape[k]))
    return worst, math.hypot(cx, cy)


@numba.njit(cache=True, fastmath=False, nogil=True)
def at_offset(pplan, work, m_frames, rho, tolerance_m):
    """
    Return True when iterating on cannot bring the error within ``tolerance_m``.

    That is: the error is within ``tolerance_m`` of the fixed point (``beyond_offset``)
    and the fixed point's own error is larger. Judged only over windows holding 95 % of
    the eq. 30 weight (M dt >~ 3 / omega): over a short one the correction still moves
    the weighted mean, and the stall rule decides.
    """
    if rho ** m_frames > 0.05:
        return False
    distance, level = beyond_offset(pplan, work, m_frames, rho)
    return distance <= tolerance_m < level


@numba.njit(cache=True, fastmath=False, nogil=True)
def stop_code(settings, lipm, pplan, work, history, it, fails, fz_min_n):
    """
    Return why the correction stops after evaluation ``it``, or ``CONTINUE``.

    ``history[:it + 1]`` are the errors so far (m), ``fails`` the IK failures and
    ``fz_min_n`` the smallest normal force (N) of this evaluation. The rules in order:
    IK, floor pull, tolerance, at the offset, growth (the caller then restores the best
    reference, iteration ``it - 1``), stall, cap.
    """
    if fails > 0:
        return STOP_IK_FAILED
    if fz_min_n < MIN_NORMAL_FORCE_FRACTION * (settings.total_mass_kg * settings.gravity_mps2):
        return STOP_FLOOR_PULL
    err = history[it]
    if err <= settings.tolerance_m:
        return STOP_CONVERGED
    if at_offset(pplan, work, settings.m_frames, 1.0 / lipm.lam, settings.tolerance_m):
        return STOP_AT_OFFSET
    if it > 0 and err > history[it - 1]:
        return STOP_DIVERGED
    if it > 0 and err > settings.stall_ratio * history[it - 1]:
        return STOP_STALLED
    if it >= settings.max_iterations:
        return STOP_ITERATION_CAP
    return CONTINUE


def allocate_work(n_samples: int, n_joints: int = 12) -> CorrectionWork:
    """Return the work arrays of a correction of up to ``n_samples`` samples."""
    n = int(n_samples)
    return CorrectionWork(
        pref=np.empty((2, n)), com=np.empty((2, n)), comdot=np.empty((2, n)),
        offset=np.zeros((2, n)), base_p=np.zeros((n, 3)), q=np.zeros((n, n_joints)),
        status=np.zeros((n, 2), dtype=np.int64), com_ml=np.zeros((n, 3)),
        h=np.zeros((n, 6)), zmp=np.zeros((2, n)), shape=np.ones(n))
