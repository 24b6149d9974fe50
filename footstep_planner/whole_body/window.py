# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The first window's correction, set up in the trigger tick from buffers kept between ticks.

``WholeBodyGenerator.correction`` allocates every input of a correction afresh (the soles,
the waist height and lead, the plan's ZMP, the start state), which suits the full-horizon
job, set up once per plan outside the trigger tick. The first window is set up in every
trigger tick and in every slower-first-step retry, for plans of one length: here the same
inputs are written into arrays kept from the last window, and the ``Correction`` (with its
plain-tuple arguments for numba's dispatcher) is kept too while its settings are unchanged.
Only what the window's frames read is written: the soles and the waist lead of its
``M + 2`` posed frames, the whole ZMP reference (eq. 30 sees all of it). The values the
kernels read are those ``correction`` gives, so the window is the same to the bit
(``test_whole_body_window``). Measured figures: doc/design/tick_budget.md.
"""
from __future__ import annotations

from footstep_planner.optimizer.plan_builder import last_zmp_change
from footstep_planner.types import RecoveryPlan
from footstep_planner.whole_body import zmp_correction as zc
from footstep_planner.whole_body.correction_loop import Correction, new_loop_state
from footstep_planner.whole_body.posture import BodyTrajectory
from footstep_planner.whole_body.yaw_rotations import plan_rotations
import numpy as np


def fill_reference(plan: RecoveryPlan, work: zc.CorrectionWork, out: np.ndarray) -> np.ndarray:
    """
    Write the plan's ZMP (m) and the eq. 30 shift's ``shape`` into ``work``.

    Two samples are held after the plan. Returns ``out`` (2, N) holding a copy of the ZMP:
    what the correction aims at.
    """
    n = plan.n_samples
    work.pref[:, :n] = plan.zmp_ref.T
    work.pref[:, n:] = work.pref[:, n - 1:n]
    # the eq. 30 residual goes to the stepping phase, not to where the robot comes to
    # rest (design note, "zmp_correction")
    work.shape[:] = 1.0
    settled = last_zmp_change(plan.zmp_ref)
    if settled:
        work.shape[settled:] = 0.0
    np.copyto(out, work.pref)
    return out


def fill_soles(plan: RecoveryPlan, fill: int, out: tuple) -> tuple:
    """
    Write both soles' positions (m) of frames < ``fill`` into ``out`` (two (N, 3)).

    Past the plan's end its last sample is held; later frames are left as they are (no
    kernel reads them). Returns ``out``.
    """
    n = plan.n_samples
    m = min(fill, n)
    for sole, p in zip((plan.left_sole, plan.right_sole), out):
        p[:m] = sole[:m]
        p[m:fill] = sole[n - 1] if m == n else sole[m - 1]
    return out


class WindowBuffers:
    """
    The first window's correction inputs for plans of ``ext - 2`` samples, reused.

    Args:
        ext: samples of the work arrays: the plan's plus the two held after it.

    """

    def __init__(self, ext: int):
        self.ext = int(ext)
        self.work = zc.allocate_work(self.ext)
        self.pplan = np.empty((2, self.ext))        # the plan's ZMP, what is aimed at (m)
        self.left = np.empty((self.ext, 3))         # left sole (m), frames < fill set
        self.right = np.empty((self.ext, 3))        # right sole (m), frames < fill set
        self.waist_z = np.empty(self.ext)           # waist height (m), levelled in place
        self.x0 = np.empty(2)                       # COM at the first frame (m)
        self.xdot0 = np.empty(2)                    # its velocity (m/s)
        self._lead_key: tuple | None = None
        self.lead = np.zeros(self.ext)              # waist lead scale - 1, per frame
        self.scale = np.ones(self.ext)              # 1 + lead
        # the waist's and the soles' rotations (3, ext, 3, 3): identities unless a plan had
        # yaws (a walking pattern's), rewritten only then and once after
        self.rotations = np.ascontiguousarray(np.broadcast_to(np.eye(3), (3, self.ext, 3, 3)))
        self._yawed = False
        self._correction: Correction | None = None
        # (plan, full-cap settings) of a window returned short of the full cap
        self._pending: tuple | None = None

    def correction(self, gen, plan: RecoveryPlan, m: int) -> Correction:
        """
        Return the correction of ``plan``'s first ``m`` frames, its inputs written here.

        Args:
            gen: the WholeBodyGenerator whose parameters, body and helpers apply.
            plan: a checked RecoveryPlan of ``ext - 2`` samples.
            m: frames to correct (<= plan.n_samples).

        Returns:
            A Correction ready to run, the same inputs ``gen.correction(plan, m)`` gives.

        """
        work = self.work
        fill_reference(plan, work, self.pplan)
        work.offset[:, :] = gen.standing_offset[:, None]
        fill = min(self.ext, m + 2)   # the frames the kernels pose
        fill_soles(plan, fill, (self.left, self.right))
        self._fill_rotations(gen, plan, fill)
        self._waist_lead(gen, plan, fill)
        self.waist_z.fill(gen.params['whole_body.body_height_m'])
        self.x0[:] = plan.com[0]
        self.xdot0[:] = plan.com_vel[0]
        settings = gen.settings(plan, m, window=True)
        lipm = gen.lq(plan.dt_s, plan.com_height_m).constants
        kept = self._correction
        if kept is not None and kept.lipm == lipm and kept.body is gen.body and \
                kept.settings._replace(max_iterations=settings.max_iterations) == settings:
            kept.restart(settings)
            return kept
        waist_r, left_r, right_r = self.rotations
        trajectory = BodyTrajectory(self.waist_z, waist_r, self.left, left_r, self.right,
                                    right_r, self.scale)
        inputs = zc.CorrectionInputs(self.x0, self.xdot0, self.pplan, trajectory, self.lead)
        # room for every iteration of the full cap: the window may be resumed (``solve``)
        cap = max(settings.max_iterations, int(gen.params['whole_body.max_iterations']))
        loop = new_loop_state(cap, self.ext)
        self._correction = Correction(settings, lipm, gen.body, inputs, work, loop)
        return self._correction

    def _fill_rotations(self, gen, plan: RecoveryPlan, fill: int) -> None:
        """Write the plan's yaws as rotations (``yaw_rotations``); identities without."""
        yawed = any(y is not None for y in (plan.body_yaw_rad, plan.left_yaw_rad,
                                            plan.right_yaw_rad))
        if yawed or self._yawed:
            for out, rotation in zip(self.rotations,
                                     plan_rotations(plan, self.ext, fill, gen.eye(self.ext))):
                out[:] = rotation
        self._yawed = yawed

    def solve(self, gen, plan: RecoveryPlan, m: int):
        """
        Return the first ``m`` frames of ``plan`` corrected, within the trigger tick's cap.

        Under ``whole_body.window_max_iterations`` (below ``max_iterations``) a window
        stopped by that cap is returned as it is when it is feasible (``refined`` then
        finishes it), and finished at once when it is not, so that no decision taken on
        it differs from the full correction's for want of iterations.

        Args:
            gen: the WholeBodyGenerator.
            plan: a checked RecoveryPlan of ``ext - 2`` samples.
            m: frames to correct.

        Returns:
            The WholeBodyPlan of the window (rad, rad/s, m).

        """
        self._pending = None
        correction = self.correction(gen, plan, m)
        correction.run()
        full = gen.settings(plan, m)
        if correction.stop == zc.STOP_ITERATION_CAP and \
                correction.settings.max_iterations < full.max_iterations:
            window = gen.joint_plan(plan, correction)
            if window.feasible:
                self._pending = (plan, full)
                return window
            correction.resume(full)
            correction.run()
        return gen.joint_plan(plan, correction)

    def refined(self, gen, plan: RecoveryPlan):
        """
        Return ``plan``'s last window corrected to the full cap, if it stopped short of it.

        None when the last window ``solve`` returned was not ``plan``'s, was complete
        already, or was refined already. The result is what ``solve`` gives without the
        trigger tick's cap, bit for bit (``test_whole_body_window``).
        """
        pending = self._pending
        if pending is None or pending[0] is not plan:
            return None
        self._pending = None
        correction = self._correction
        assert correction is not None   # set by the solve that left pending
        if correction.resume(pending[1]):
            correction.run()
        return gen.joint_plan(plan, correction)

    def _waist_lead(self, gen, plan: RecoveryPlan, fill: int) -> None:
        """Write ``gen``'s waist lead of the first ``fill`` frames (``_waist_lead``), if new."""
        key = (plan.dt_s, fill, gen.params['whole_body.velocity_alignment_s'],
               gen.body.com_gain)
        if key != self._lead_key:
            self.lead[:] = gen.waist_lead(plan, self.ext, fill)
            np.add(1.0, self.lead, out=self.scale)
            self._lead_key = key
