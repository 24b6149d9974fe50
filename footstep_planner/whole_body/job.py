# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The full-horizon whole-body correction in small pieces, for a 1 ms tick.

``WholeBodyGenerator.job(plan)`` returns a ``WholeBodyJob``; ``step(budget_s)`` does
pieces until the budget would be exceeded (always at least one): the set-up of the
correction, then the pieces of the one correction loop (``correction_loop.advance``):
the COM regeneration, a chunk of ``whole_body.chunk_frames`` frames, or the check. The
loop is the one ``WholeBodyGenerator.full(plan)`` runs in one call, so the results are
equal bit for bit.
"""
from __future__ import annotations

import time


class WholeBodyJob:
    """
    The full-horizon correction in pieces: ``step(budget_s)`` returns True when done.

    Then ``result`` is the JointPlan. ``pieces`` counts the pieces done so far.
    """

    def __init__(self, gen, plan, m: int):
        self._gen, self._plan, self._m = gen, plan, m
        self._correction = None
        self.result = None  # the JointPlan, when done
        self.pieces = 0
        self._slowest_s = 0.0

    @property
    def done(self) -> bool:
        return self.result is not None

    @property
    def iterations(self) -> int:
        """Return the corrections applied so far."""
        return 0 if self._correction is None else self._correction.iterations

    def step(self, budget_s: float = 2.5e-4, max_pieces: int | None = None) -> bool:
        """
        Work for at most about ``budget_s`` (s); return True when finished.

        Always one piece, then more only while the slowest piece seen so far still fits.
        With ``max_pieces`` the clock is ignored: exactly that many pieces (fewer if it
        finishes), so the same job finishes in the same call every time (a bag replay's
        deterministic mode; the result is the same either way, only *when* differs).
        """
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
        """Run to the end; return the JointPlan."""
        while not self.step(1.0):
            pass
        return self.result

    def _piece(self) -> None:
        gen = self._gen
        if self._correction is None:
            self._correction = gen.correction(self._plan, self._m)
            return
        if self._correction.step(gen.params['whole_body.chunk_frames']):
            self.result = gen.joint_plan(self._plan, self._correction)
