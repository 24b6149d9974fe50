# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The full-horizon whole-body correction in small pieces, for a 1 ms tick (issue 5).

``WholeBodyGenerator.job(plan)`` returns a ``WholeBodyJob``; ``step(budget_s)`` does pieces
until the budget would be exceeded (always at least one): the problem set-up, the COM
regeneration (~10 us), one chunk of ``whole_body.chunk_frames`` frames (posture, momentum,
ZMP; ~1 us a frame), or the error check and correction. It runs exactly the kernels of
``zmp_correction.correct`` in the same order, so the result equals
``WholeBodyGenerator.full(plan)`` bit for bit.
"""
from __future__ import annotations

import math
import time

from footstep_planner.whole_body import zmp_correction as zc
import numpy as np


class WholeBodyJob:
    """The full-horizon correction in pieces: ``step(budget_s)`` returns True when done;
    then ``result`` is the JointPlan. One piece is the COM regeneration (~10 us), one
    chunk of ``chunk_frames`` frames (posture + momentum + ZMP), or the error check."""

    def __init__(self, gen, plan, m: int):
        self._gen, self._plan, self._m = gen, plan, m
        self._prob = None
        self.result = None  # the JointPlan, when done
        self.iterations = 0
        self._cursor = -1        # -1: regenerate the COM next; else next frame to evaluate
        self._fails = 0
        self._fz = math.inf
        self.pieces = 0
        self._slowest_s = 0.0
        self._history = None      # ZMP error (m) of every evaluation, as correct() keeps it
        self._best_pref = None
        self._final_stop = None

    @property
    def done(self) -> bool:
        return self.result is not None

    def step(self, budget_s: float = 2.5e-4, max_pieces: int | None = None) -> bool:
        """Work for at most about ``budget_s``: always one piece, then more only while the
        slowest piece seen so far still fits. True when finished (``result`` is set).

        With ``max_pieces`` the clock is ignored: exactly that many pieces (fewer if it
        finishes), so the same job finishes in the same call every time -- a bag replay's
        deterministic mode (the result is the same either way; only *when* differs)."""
        if max_pieces is not None:
            for _ in range(max(int(max_pieces), 1)):
                if self.result is not None:
                    break
                self._piece()
                self.pieces += 1
            return self.result is not None
        clock = time.perf_counter
        t_start = clock()
        while self.result is None:
            t0 = clock()
            self._piece()
            t1 = clock()
            self.pieces += 1
            self._slowest_s = max(self._slowest_s, t1 - t0)
            if t1 - t_start + self._slowest_s > budget_s:
                break
        return self.result is not None

    def run(self):
        while not self.step(1.0):
            pass
        return self.result

    def _piece(self) -> None:
        gen, plan, m = self._gen, self._plan, self._m
        p = gen.params
        if self._prob is None:
            self._prob = gen.problem(plan, m)
            self._history = np.empty(p['whole_body.max_iterations'] + 1)
            self._best_pref = np.empty_like(self._prob.work[0])
            return
        lq, traj, legs, com_ik, arrays, scratch, work = gen._kernel_args(self._prob)
        if self._cursor < 0:
            zc.regenerate_com(work[0], self._prob.x0, self._prob.xdot0, *lq, work[1], work[2],
                              work[10], zc.posed_frames(m, work[0].shape[1]))
            self._cursor, self._fails, self._fz = 0, 0, math.inf
            return
        if self._cursor < m:
            stop = min(m, self._cursor + p['whole_body.chunk_frames'])
            fails, fz = zc.evaluate(self._cursor, stop, traj, legs, com_ik, arrays, scratch, work,
                                    plan.dt_s, gen.gravity_mps2, p['whole_body.floor_height_m'],
                                    gen.kin.total_mass_kg)
            self._fails += fails
            self._fz = min(self._fz, fz)
            self._cursor = stop
            return
        it, history = self.iterations, self._history
        history[it] = err = zc.zmp_error(self._prob.pplan, work, m)
        stop = self._final_stop
        if stop is None:  # the decision zmp_correction.correct takes, from the same kernel
            stop = zc.stop_code(it, history, self._fails, self._fz,
                                gen.kin.total_mass_kg * gen.gravity_mps2, self._prob.pplan,
                                work, m, 1.0 / self._prob.lq[1], p['whole_body.zmp_tolerance_m'],
                                p['whole_body.stall_ratio'], p['whole_body.max_iterations'])
        if stop == zc.STOP_DIVERGED and self._final_stop is None:
            # as correct(): back to the best reference, evaluate it, stop
            work[0][:, :] = self._best_pref
            self.iterations -= 1
            self._final_stop = zc.STOP_DIVERGED
            self._cursor = -1
            return
        if stop != zc.CONTINUE:
            self.result = gen._result(plan, self._prob, m, self.iterations, stop, err)
            return
        self._best_pref[:, :] = work[0]
        zc.apply_correction(self._prob.pplan, work, m, p['whole_body.ilc_gain'])
        if p['whole_body.height_gain'] > 0.0:
            zc.level_body(work, traj[0], m, p['whole_body.height_gain'])
        self.iterations += 1
        self._cursor = -1
