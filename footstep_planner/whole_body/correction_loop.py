# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The one ZMP-correction loop (paper Fig. 1), resumable after any piece.

``advance`` does the next piece: the COM regeneration (eq. 28 after eq. 30), the
evaluation of up to ``chunk_frames`` frames (posture, momentum, multi-link ZMP), or the
check (error, ``stop_code``, correction). Where the loop is lives in a ``LoopState``, so
the same kernel serves both callers: ``correct`` runs it to the end in one compiled call
(chunk = the whole window: ``first_window``, ``full``), and ``WholeBodyJob`` calls it a
few pieces per planner tick. Same kernels in the same order, so the two agree bit for bit.
A floor pull before the first correction is levelled away first (``_level_first``).
"""
from __future__ import annotations

from typing import NamedTuple

from footstep_planner.lipm.singular_lq import LipmConstants
from footstep_planner.whole_body.kinematics import KinematicsScratch, KinematicTree
from footstep_planner.whole_body.posture import BodyModel, BodyTrajectory, LegParameters
from footstep_planner.whole_body.zmp_correction import (align_first_frame, apply_correction,
                                                        beyond_offset, CONTINUE, CorrectionInputs,
                                                        CorrectionSettings, CorrectionWork,
                                                        evaluate_frames, level_body, posed_frames,
                                                        regenerate_com, stop_code, STOP_DIVERGED,
                                                        STOP_FLOOR_PULL, STOP_ITERATION_CAP,
                                                        zmp_error, zmp_offset)
import numba
import numpy as np

#: levelling-only passes a correction may take when its unlevelled body pulls on the floor
LEVEL_PASSES = 2


class LoopState(NamedTuple):
    """Where the correction is; one-element arrays, so the kernels can advance it."""

    cursor: np.ndarray     # (1,) int64: -2 align, -1 regenerate the COM, else next frame
    iteration: np.ndarray  # (1,) int64: corrections applied so far
    fails: np.ndarray      # (1,) int64: IK failures of the current evaluation
    fz_min_n: np.ndarray   # (1,) smallest normal force of the current evaluation (N)
    forced: np.ndarray     # (1,) int64: STOP_DIVERGED once the best reference is restored
    stop: np.ndarray       # (1,) int64: CONTINUE, then the STOP_* code
    history: np.ndarray    # (max_iterations + 1,) ZMP error of every evaluation (m), NaN after
    best_pref: np.ndarray  # (2, N) the reference before the last correction (m)
    offset_m: np.ndarray   # (2,) at the stop: the eq. 30-weighted mean error (zmp_offset)
    beyond_m: np.ndarray   # (1,) at the stop: the distance from the fixed point (m)
    levelled: np.ndarray   # (1,) int64: levelling-only passes before the first correction


def new_loop_state(max_iterations: int, n_samples: int) -> LoopState:
    """Return the state of a correction that has not started."""
    i64 = np.int64
    loop = LoopState(cursor=np.zeros(1, dtype=i64), iteration=np.zeros(1, dtype=i64),
                     fails=np.zeros(1, dtype=i64), fz_min_n=np.zeros(1),
                     forced=np.zeros(1, dtype=i64), stop=np.zeros(1, dtype=i64),
                     history=np.empty(int(max_iterations) + 1),
                     best_pref=np.empty((2, int(n_samples))), offset_m=np.zeros(2),
                     beyond_m=np.zeros(1), levelled=np.zeros(1, dtype=i64))
    restart(loop)
    return loop


def restart(loop: LoopState) -> None:
    """Set ``loop`` back to a correction that has not started (its arrays are reused)."""
    loop.cursor[0] = -2
    loop.iteration[0] = 0
    loop.forced[0] = CONTINUE
    loop.stop[0] = CONTINUE
    loop.levelled[0] = 0
    loop.history.fill(np.nan)


@numba.njit(cache=True, fastmath=False, nogil=True, inline='always')
def _level_first(settings, inputs, work, loop, stop):
    """
    Level the body for another evaluation when the unlevelled one pulls on the floor.

    Before the first correction the waist is at one height, and a fast swing leg lifts and
    drops the multi-link COM by more than gravity allows (``level_body``); that floor pull
    is the unlevelled body's, not the plan's. So, up to ``LEVEL_PASSES`` times, the waist
    is levelled and the frames evaluated again before the floor is judged, without a
    correction: the ZMP error of a near-zero normal force says nothing of the reference.
    Returns True when it levelled (the loop goes on).
    """
    if stop != STOP_FLOOR_PULL or loop.iteration[0] > 0 or settings.height_gain <= 0.0 or \
            loop.levelled[0] >= LEVEL_PASSES:
        return False
    level_body(work, inputs.trajectory.waist_z, settings.m_frames, settings.height_gain)
    loop.levelled[0] += 1
    loop.cursor[0] = -1
    return True


@numba.njit(cache=True, fastmath=False, nogil=True, inline='always')
def _check(settings, lipm, inputs, work, loop):
    """
    Take the error of the evaluation just finished and decide; True when stopped.

    On a growing error the best reference is restored and evaluated once more (then
    the loop stops with STOP_DIVERGED); otherwise the error is fed back and the waist
    levelled for the next iteration.
    """
    it = loop.iteration[0]
    loop.history[it] = zmp_error(inputs.pplan, work, settings.m_frames)
    stop = loop.forced[0]
    if stop == CONTINUE:
        stop = stop_code(settings, lipm, inputs.pplan, work, loop.history, it, loop.fails[0],
                         loop.fz_min_n[0])
        if _level_first(settings, inputs, work, loop, stop):
            return False
        if stop == STOP_DIVERGED:
            work.pref[:, :] = loop.best_pref
            loop.iteration[0] = it - 1
            loop.forced[0] = STOP_DIVERGED
            loop.cursor[0] = -1
            return False
    if stop != CONTINUE:
        rho = 1.0 / lipm.lam
        loop.offset_m[0], loop.offset_m[1] = zmp_offset(inputs.pplan, work, settings.m_frames,
                                                        rho)
        loop.beyond_m[0] = beyond_offset(inputs.pplan, work, settings.m_frames, rho)[0]
        loop.stop[0] = stop
        return True
    loop.best_pref[:, :] = work.pref
    apply_correction(inputs.pplan, work, settings.m_frames, settings.gain)
    if settings.height_gain > 0.0:
        level_body(work, inputs.trajectory.waist_z, settings.m_frames, settings.height_gain)
    loop.iteration[0] = it + 1
    loop.cursor[0] = -1
    return False


@numba.njit(cache=True, fastmath=False, nogil=True, inline='always')
def advance(settings, lipm, body, inputs, work, loop, chunk_frames):
    """
    Do the next piece of the correction; return True once it has stopped.

    Args:
        settings: CorrectionSettings; ``lipm`` the LipmConstants (Euler, eq. 5-7).
        body: posture.BodyModel; ``inputs`` CorrectionInputs; ``work`` CorrectionWork.
        loop: LoopState, advanced in place.
        chunk_frames: frames evaluated per piece at most.

    Returns
        True when ``loop.stop`` holds the STOP_* code; ``work`` then holds the posture
        and ZMP after ``loop.iteration`` corrections.

    """
    cursor = loop.cursor[0]
    if cursor == -2:   # the set-up's last step, done with the first COM regeneration
        align_first_frame(settings, body, inputs, work)
    if cursor < 0:
        regenerate_com(work.pref, inputs.x0, inputs.xdot0, lipm, work.com, work.comdot,
                       work.shape, posed_frames(settings.m_frames, work.pref.shape[1]))
        loop.cursor[0] = 0
        loop.fails[0] = 0
        loop.fz_min_n[0] = np.inf
        return False
    if cursor < settings.m_frames:
        stop = min(settings.m_frames, cursor + chunk_frames)
        fails, fz = evaluate_frames(cursor, stop, settings, body, inputs, work)
        loop.fails[0] += fails
        loop.fz_min_n[0] = min(loop.fz_min_n[0], fz)
        loop.cursor[0] = stop
        return False
    return _check(settings, lipm, inputs, work, loop)


@numba.njit(cache=True, fastmath=False, nogil=True)
def correct(settings, lipm, body, inputs, work, loop):
    """
    Run the correction to its end in one compiled call, each evaluation in one piece.

    Returns
        ``(corrections, STOP_* code)``.

    """
    while not advance(settings, lipm, body, inputs, work, loop, settings.m_frames):
        pass
    return loop.iteration[0], loop.stop[0]


@numba.njit(cache=True, fastmath=False, nogil=True)
def _named(settings, lipm, body, inputs, work, loop):
    """Return the bundles passed from Python as plain tuples as their NamedTuples."""
    tree, scratch, legs, passes, gain = body
    x0, xdot0, pplan, trajectory, lead = inputs
    return (CorrectionSettings(*settings), LipmConstants(*lipm),
            BodyModel(KinematicTree(*tree), KinematicsScratch(*scratch), LegParameters(*legs),
                      passes, gain),
            CorrectionInputs(x0, xdot0, pplan, BodyTrajectory(*trajectory), lead),
            CorrectionWork(*work), LoopState(*loop))


@numba.njit(cache=True, fastmath=False, nogil=True)
def _advance_from_python(settings, lipm, body, inputs, work, loop, chunk_frames):
    s, c, b, i, w, lp = _named(settings, lipm, body, inputs, work, loop)
    return advance(s, c, b, i, w, lp, chunk_frames)


@numba.njit(cache=True, fastmath=False, nogil=True)
def _correct_from_python(settings, lipm, body, inputs, work, loop):
    s, c, b, i, w, lp = _named(settings, lipm, body, inputs, work, loop)
    return correct(s, c, b, i, w, lp)


def _plain(bundle):
    """Return a NamedTuple bundle as plain tuples, nested ones too."""
    return tuple(_plain(v) if isinstance(v, tuple) else v for v in bundle)


_PLAIN: dict = {}   # id -> (bundle, plain): the generators' BodyModels


def _plain_once(bundle):
    """Return ``_plain(bundle)``, remembered for the few long-lived nested bundles."""
    hit = _PLAIN.get(id(bundle))
    if hit is None or hit[0] is not bundle:
        if len(_PLAIN) >= 8:
            _PLAIN.clear()
        hit = _PLAIN[id(bundle)] = (bundle, _plain(bundle))
    return hit[1]


class Correction:
    """
    One plan's ZMP correction: the kernels' inputs and where the loop is.

    ``step(chunk_frames)`` does one piece (the job), ``run()`` the rest in one compiled
    call; afterwards ``iterations``, ``stop`` and ``error_m`` tell how it ended.
    """

    def __init__(self, settings: CorrectionSettings, lipm: LipmConstants, body: BodyModel,
                 inputs: CorrectionInputs, work: CorrectionWork, loop: LoopState | None = None):
        self.settings, self.lipm, self.body = settings, lipm, body
        self.inputs, self.work = inputs, work
        # a longer history is kept for a correction resumed under a higher cap (``resume``)
        if loop is None or loop.history.shape[0] < settings.max_iterations + 1:
            loop = new_loop_state(settings.max_iterations, work.pref.shape[1])
        else:
            restart(loop)
        self.loop = loop
        # numba's dispatcher takes plain tuples from Python several times faster than
        # NamedTuples (design note, "correction_loop"): the bundles cross as plain tuples
        x0, xdot0, pplan, trajectory, lead = inputs
        self._args = (tuple(settings), tuple(lipm), _plain_once(body),
                      (x0, xdot0, pplan, tuple(trajectory), lead), tuple(work), tuple(loop))

    @property
    def done(self) -> bool:
        return bool(self.loop.stop[0] != CONTINUE)

    def restart(self, settings: CorrectionSettings | None = None) -> None:
        """
        Start the correction again from its inputs, which the caller has rewritten.

        ``settings``: new settings of the same frames (default: the same), e.g. another cap.
        """
        if settings is not None:
            self._settings(settings)
        restart(self.loop)

    def resume(self, settings: CorrectionSettings) -> bool:
        """
        Continue a correction stopped at its iteration cap under ``settings``' higher cap.

        The loop takes up the check of the last evaluation again, so ``run()`` then ends
        where a correction run under ``settings`` from the start ends, bit for bit. Returns
        False (nothing changed) when it stopped for another reason, or the cap is not higher.
        """
        if self.stop != STOP_ITERATION_CAP or settings.max_iterations <= \
                self.settings.max_iterations or \
                self.loop.history.shape[0] < settings.max_iterations + 1:
            return False
        self._settings(settings)
        self.loop.stop[0] = CONTINUE
        return True

    def _settings(self, settings: CorrectionSettings) -> None:
        if settings.m_frames != self.settings.m_frames:
            raise ValueError('a correction keeps its frames')
        self.settings = settings
        self._args = (tuple(settings),) + self._args[1:]

    def step(self, chunk_frames: int) -> bool:
        """Do one piece (at most ``chunk_frames`` frames evaluated); True when stopped."""
        return bool(_advance_from_python(*self._args, int(chunk_frames)))

    def run(self) -> None:
        """Run the rest of the correction in one call."""
        _correct_from_python(*self._args)

    @property
    def iterations(self) -> int:
        """Return the corrections applied (the best iteration's, after a divergence)."""
        return int(self.loop.iteration[0])

    @property
    def stop(self) -> int:
        """Return the STOP_* code, CONTINUE while running."""
        return int(self.loop.stop[0])

    @property
    def error_m(self) -> float:
        """Return the ZMP error (m) of the iteration the work arrays hold."""
        return float(self.loop.history[self.iterations])
