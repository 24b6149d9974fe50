# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Iterative ZMP correction, LIPM -> multi-link model (paper III-B, Fig. 1).

Each iteration: the COM is regenerated from the reference ZMP by the singular-LQ recurrence
(eq. 28, stable form ``com_kernel``), the waist follows it, the legs follow the soles (IK),
and the multi-link ZMP is computed from the momentum (``multilink_zmp``). Its error
against the planned ZMP is fed back into the reference, ``pref_k -= gain * e_k``, until
``max_k |e_k| <= tolerance_m`` (converged), or the error is within that of what no
correction removes (``at_offset``, below), or ``max_iterations`` corrections, or an
iteration makes the error grow (then the best iteration is kept).

Delay: the regulator makes the LIPM's ZMP follow the reference one sample late (eq. 21),
and the two forward differences (joint velocity, momentum rate) put the multi-link ZMP of
sample k at frames k+1, k+2: three samples in all, known exactly because R -> 0 (in the
paper's words, "exactly three sampling"). ``zmp[k]`` is indexed at the sample it belongs
to, so the error e_k corrects ``pref_k`` with the delay compensated.

Nondivergence: the initial COM state is fixed (the measured one), so every corrected
reference must satisfy eq. 30 again or the COM would diverge as ``lam^k``. The residual r
is removed by shifting the reference by ``-s * shape_k`` with s chosen so that eq. 30
holds again (it is linear in the reference). ``shape = 1`` everywhere (the default) is the
smallest max-norm change (eq. 30 weights sum to one), but it moves the final ZMP, and so
the place where the robot comes to rest, by the whole residual: about 3 cm on the paper's
push, measured on the mock, more than the 2 cm a recovery is judged by. The whole body
therefore passes ``shape = 1`` up to the plan's last ZMP change (the last landing) and 0
after: the stepping feet carry the offset (within their soles), the final support does
not, and since the error feedback keeps pulling the rest onto the plan, at convergence the
multi-link ZMP equals the plan from the last landing on. The ZMP correction runs on the paper's
Euler discretisation, for which a point mass reproduces the reference exactly.

What cannot be corrected: write the multi-link ZMP as the LIPM ZMP of the multi-link COM
plus a rest d (angular momentum about the COM, COM height changes). Applying eq. 30 to
the bounded multi-link COM gives ``sum_k w_k e_k = c`` for the error e = p_ml - p_plan,
``c = (xi_ml(0) - xi(0)) + sum_k w_k d_k`` (w the eq. 30 weights, (1 - rho) rho^k,
positive, summing to one; xi the DCMs at the start): set by the initial state and by the
momentum the legs carry early in the plan, and (measured: ``test_zmp_correction``) moved
by less than 20 % by iterations that cut the error 5x. Two consequences:

* ``max_k |e_k| >= |c|`` for every reference (``zmp_offset``). On the paper's push, with
  the multi-link COM starting at the measured state, |c| = 34 mm, almost all of it the
  angular momentum of the legs swinging the first foot 0.4 m forward in 0.23 s: no
  correction of this kind brings that plan within 5 mm, the ZMP must run ~3.5 cm ahead
  of the LIPM's under the stance foot (inside its sole: the toe is 13 cm ahead of the
  ankle). Only other footsteps, another swing, or other momentum (arms, a trunk pitch)
  would change it.
* The loop's fixed point is ``e = c' shape`` (the reference stops changing when the error
  is a multiple of ``shape``), so the loop stops when it is within tolerance of it
  (``at_offset``): the rest no iteration removes. Measured (bench ``whole_body``): within
  1-5 mm of it in <= 5 iterations for every benchmark push.

Body height: the paper designs the body's z trajectory in advance; a waist at one height
lets the multi-link COM rise and fall by ~13 mm as the swing leg lifts, and that vertical
motion is not a constant the projection can take: the loop then stops on a growing error
(43.5 mm on the paper's push). ``level_body`` corrects the waist height with every
iteration so that the multi-link COM stays level, as the LIPM's does (same cost: the COM
heights are computed anyway), and the loop converges monotonically.

Plans whose swing needs more than the floor can give are reported, not hidden
(``whole_body``).

Work arrays (N samples, window M <= N - 2 frames checked):
``work = (pref (2,N), com (2,N), comdot (2,N), offset (2,N), base_p (N,3), q (N,12),
status (N,2), com_ml (N,3), h (N,6), zmp (2,N), shape (N,))``.
"""
from __future__ import annotations

import math

from footstep_planner.lipm.singular_lq import com_kernel, com_prefix_kernel, residual_kernel
from footstep_planner.whole_body.kinematics import trajectory_momentum
from footstep_planner.whole_body.multilink_zmp import MIN_NORMAL_FORCE_FRACTION, zmp_from_momentum
from footstep_planner.whole_body.posture import pose_frames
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


@numba.njit(cache=True, fastmath=False, nogil=True)
def regenerate_com(pref, x0, xdot0, a, lam, mu, com, comdot, shape, n_com=-1):
    """
    COM (2,N) m and velocity (2,N) m/s from ``pref`` (2,N) by eq. 28.

    The eq. 30 residual is first removed from ``pref`` (shifted in place by a multiple of
    ``shape`` (N,); all ones: a constant shift); returns the largest shift (m). ``n_com``
    >= 0: the COM of the first ``n_com`` samples only (the frames a window poses;
    ``com_prefix_kernel``, the same values): eq. 30 and the divergent component still see
    the whole reference.
    """
    biggest = 0.0
    rho = 1.0 / lam
    per_unit = residual_kernel(shape[0], 0.0, shape, rho)  # eq. 30 is linear in the shift
    for ax in range(2):
        xi0 = x0[ax] + xdot0[ax] / a
        s = residual_kernel(pref[ax, 0], xi0, pref[ax], rho) / per_unit
        for k in range(pref.shape[1]):
            pref[ax, k] -= s * shape[k]
        biggest = max(biggest, abs(s))
        if n_com < 0:
            com_kernel(x0[ax], xdot0[ax], pref[ax], a, lam, mu, 1e-9, com[ax], comdot[ax])
        else:
            com_prefix_kernel(x0[ax], xdot0[ax], pref[ax], a, lam, mu, 1e-9, n_com, com[ax],
                              comdot[ax])
    return biggest


@numba.njit(cache=True, nogil=True)
def posed_frames(m_frames, n_samples):
    """How many frames ``evaluate(0, m_frames)`` poses (the window and the two after it
    that the forward differences read): the COM the correction needs."""
    return min(m_frames + 2, n_samples)


@numba.njit(cache=True, fastmath=False, nogil=True)
def evaluate(start, stop, trajectory, legs, com_ik, arrays, scratch, work, dt_s, gravity_mps2,
             floor_z_m, total_mass_kg):
    """
    Posture, momentum and multi-link ZMP of frames start..stop-1 (posture up to stop+1).

    Frames ``start - 2, start - 1`` must already be posed if start > 0 (chunked use).
    ``com_ik = (passes, gain)`` of ``posture.pose_frames``. Returns ``(ik_failures, min
    normal force N)``.
    """
    pref, com, comdot, offset, base_p, q, status, com_ml, h, zmp, shape = work
    waist_R = trajectory[1]
    p0 = start + 2 if start > 0 else 0
    fails = pose_frames(p0, stop + 2, com, offset, trajectory, legs, com_ik[0], com_ik[1],
                        arrays, scratch, base_p, q, status)
    m0 = start + 1 if start > 0 else 0
    trajectory_momentum(base_p, waist_R, q, dt_s, m0, stop + 1, arrays, scratch, com_ml, h)
    fz = zmp_from_momentum(com_ml, h, dt_s, start, stop, total_mass_kg, gravity_mps2,
                           floor_z_m, zmp)
    return fails, fz


@numba.njit(cache=True, fastmath=False, nogil=True)
def zmp_error(pplan, work, m_frames):
    """Largest horizontal distance (m) of the multi-link ZMP from ``pplan`` over frames < M."""
    zmp = work[9]
    worst = 0.0
    for k in range(m_frames):
        worst = max(worst, math.hypot(zmp[0, k] - pplan[0, k], zmp[1, k] - pplan[1, k]))
    return worst


@numba.njit(cache=True, fastmath=False, nogil=True)
def apply_correction(pplan, work, m_frames, gain):
    """Feed the ZMP error back into the reference (frames < M, delay-aligned); when the
    window reaches the end, the two held samples after it follow the last one."""
    pref, zmp = work[0], work[9]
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
    """Move the waist height of frames 1..M by ``-height_gain`` times the multi-link COM's
    height above frame 0's, frame M+1 by the step extrapolated (``waist_z`` is
    ``trajectory[0]``, changed in place); returns the largest height error (m).

    Why: the LIPM the plan comes from keeps the COM at one height, and a waist held at one
    height does not (the swing leg lifts, the legs spread: +13 mm on the paper's push).
    The vertical acceleration and the height change then enter the multi-link ZMP, and in
    the correction they are not a constant the eq. 30 projection can take: with a body
    height that keeps the multi-link COM level the loop converges monotonically where it
    otherwise stops on a growing error (the paper's push: 43.5 mm then, 37 mm now, next to
    the 34 mm bound of ``zmp_offset``)."""
    com_ml = work[7]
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
    # 1/dt^2 = 4e4 times any kink (0.1 mm -> 4 m/s^2), so holding it, or even repeating
    # frame M's step, puts a normal-force spike at the window's end
    for k in range(last + 1, min(m_frames + 2, n)):
        waist_z[k] -= 2.0 * step - before
    return worst


@numba.njit(cache=True, fastmath=False, nogil=True)
def zmp_offset(pplan, work, m_frames, rho):
    """
    Return the eq.

    30-weighted mean ZMP error (m, x and y), weights ``(1 - rho) rho^k`` normalised over frames <
    M: what no reference correction can remove.

    The multi-link COM starts at the measured state and stays bounded, so (eq. 30 applied
    to it) the weighted sum of its ZMP is its initial DCM plus the weighted angular
    momentum and vertical terms, whatever the reference; the plan's weighted sum is the
    measured DCM. The difference is this offset, and since the weights are positive and
    sum to one, ``max_k |e_k| >= |offset|``: a lower bound on ``zmp_error``. (The bound
    holds for any M; that the correction cannot lower it needs M dt >> 1/omega, e.g. the
    full horizon: a short window's weights stop before the motion does.)
    """
    zmp = work[9]
    sx, sy, ws, wk = 0.0, 0.0, 0.0, 1.0 - rho
    for k in range(m_frames):
        sx += wk * (zmp[0, k] - pplan[0, k])
        sy += wk * (zmp[1, k] - pplan[1, k])
        ws += wk
        wk *= rho
    return sx / ws, sy / ws


@numba.njit(cache=True, fastmath=False, nogil=True)
def beyond_offset(pplan, work, m_frames, rho):
    """Largest distance (m) of the ZMP error from the correction's fixed point over frames
    < M: ``e_k - c shape_k``, c (per axis) the multiple of ``shape`` with the error's
    eq. 30-weighted mean (``zmp_offset``).

    Why that is the fixed point: an iteration changes the reference by ``-gain e`` and
    the eq. 30 projection by a multiple of ``shape``; the reference stops changing when
    the error is a multiple of ``shape``, and its weighted mean is the offset the
    correction cannot move. Returns ``(distance, |c|)``: what the correction can still
    remove, and the error it would end with (the fixed point's, m)."""
    zmp, shape = work[9], work[10]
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
    """Return True when iterating on cannot bring the error within ``tolerance_m``: it is within
    that of the fixed point (``beyond_offset``), and the fixed point's error is larger.
    Only over windows that hold 95 % of the eq. 30 weight (M dt >~ 3 / omega): over a
    short one the correction still moves the weighted mean (the projection weighs the
    whole horizon), so there the stall rule decides."""
    if rho ** m_frames > 0.05:
        return False
    distance, level = beyond_offset(pplan, work, m_frames, rho)
    return distance <= tolerance_m < level


@numba.njit(cache=True, fastmath=False, nogil=True)
def correct(m_frames, max_iterations, tolerance_m, gain, x0, xdot0, pplan, lq, trajectory,
            legs, com_ik, arrays, scratch, work, dt_s, gravity_mps2, floor_z_m, total_mass_kg,
            history, stall_ratio=1.0, height_gain=0.0):
    """
    Return the whole Fig. 1 loop over the first M frames, in one compiled call.

    ``lq = (a, lam, mu)`` of the Euler singular-LQ model. ``history`` (>= max_iterations + 1,)
    receives the ZMP error (m) of every evaluation. When an iteration makes the error grow
    (the plan asks for more than the linearised loop can give) the best reference is
    restored and re-evaluated. An error within ``tolerance_m`` of a fixed point that is
    itself further than that from the plan stops it (``at_offset``): the rest no iteration
    removes. An iteration that removes
    less than ``1 - stall_ratio`` of
    the error stops the loop: the rest is the constant no correction can remove (module
    docstring), and further iterations would only spend the trigger tick. Returns
    ``(corrections, stop code)``: the work arrays hold the posture and ZMP after that many
    corrections.
    """
    a, lam, mu = lq
    pref, com, comdot, shape = work[0], work[1], work[2], work[10]
    best_pref = np.empty_like(pref)   # 2 N floats: the only allocation of a call
    weight_n = total_mass_kg * gravity_mps2
    n_com = posed_frames(m_frames, pref.shape[1])
    it = 0
    while True:
        regenerate_com(pref, x0, xdot0, a, lam, mu, com, comdot, shape, n_com)
        fails, fz = evaluate(0, m_frames, trajectory, legs, com_ik, arrays, scratch, work, dt_s,
                             gravity_mps2, floor_z_m, total_mass_kg)
        history[it] = zmp_error(pplan, work, m_frames)
        stop = stop_code(it, history, fails, fz, weight_n, pplan, work, m_frames, 1.0 / lam,
                         tolerance_m, stall_ratio, max_iterations)
        if stop == STOP_DIVERGED:
            pref[:, :] = best_pref
            regenerate_com(pref, x0, xdot0, a, lam, mu, com, comdot, shape, n_com)
            evaluate(0, m_frames, trajectory, legs, com_ik, arrays, scratch, work, dt_s,
                     gravity_mps2, floor_z_m, total_mass_kg)
            history[it - 1] = zmp_error(pplan, work, m_frames)
            return it - 1, STOP_DIVERGED
        if stop != CONTINUE:
            return it, stop
        best_pref[:, :] = pref
        apply_correction(pplan, work, m_frames, gain)
        if height_gain > 0.0:
            level_body(work, trajectory[0], m_frames, height_gain)
        it += 1


@numba.njit(cache=True, fastmath=False, nogil=True)
def stop_code(it, history, fails, fz_min_n, weight_n, pplan, work, m_frames, rho,
              tolerance_m, stall_ratio, max_iterations):
    """Whether the correction stops after evaluation ``it`` (errors ``history[:it + 1]``, m;
    ``fails`` IK failures, smallest normal force ``fz_min_n`` N), and why: a ``STOP_*``
    code, or ``CONTINUE``. The one decision ``correct`` and ``WholeBodyJob`` share, in
    this order; on ``STOP_DIVERGED`` the caller restores and re-evaluates the best
    reference (iteration ``it - 1``)."""
    if fails > 0:
        return STOP_IK_FAILED
    if fz_min_n < MIN_NORMAL_FORCE_FRACTION * weight_n:
        return STOP_FLOOR_PULL
    err = history[it]
    if err <= tolerance_m:
        return STOP_CONVERGED
    if at_offset(pplan, work, m_frames, rho, tolerance_m):
        return STOP_AT_OFFSET
    if it > 0 and err > history[it - 1]:
        return STOP_DIVERGED
    if it > 0 and err > stall_ratio * history[it - 1]:
        return STOP_STALLED
    if it >= max_iterations:
        return STOP_ITERATION_CAP
    return CONTINUE


def allocate_work(n_samples: int, n_joints: int = 12) -> tuple:
    """Work arrays for ``correct``/``evaluate`` of up to ``n_samples`` samples."""
    n = int(n_samples)
    return (np.empty((2, n)), np.empty((2, n)), np.empty((2, n)), np.zeros((2, n)),
            np.zeros((n, 3)), np.zeros((n, n_joints)), np.zeros((n, 2), dtype=np.int64),
            np.zeros((n, 3)), np.zeros((n, 6)), np.zeros((2, n)), np.ones(n))
