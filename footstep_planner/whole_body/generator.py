# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
RecoveryPlan -> JointPlan: whole-body joint trajectories for HRP3L-JSK (paper III-B).

Per frame: the waist follows the COM (height and orientation designed in advance: upright,
at ``whole_body.body_height_m``), the soles follow the plan's swing trajectories (flat),
both legs by closed-form IK; the multi-link ZMP is corrected iteratively (``zmp_correction``)
until it is within ``whole_body.zmp_tolerance_m`` of the plan. Every position and velocity
is checked against the URDF limits; a frame outside them makes the JointPlan infeasible
with the joint and the time named.

For the 1 ms tick the work is split (design note doc/design/optimizer_whole_body.md,
"generator"):

* ``first_window(plan)``: the first ``window_s`` (0.2 s, 40 frames) corrected, one call;
* ``job(plan)``: the whole horizon (5 s) as a ``WholeBodyJob`` (``job``) whose
  ``step(budget_s)`` does pieces of at most ``chunk_frames`` frames until the budget is
  spent, so a node can spread it over ticks; ``full(plan)`` is the same in one call.

Both run the one correction loop (``correction_loop``); ``correction(plan, m)``,
``solve`` and ``joint_plan`` are its public steps.
"""
from __future__ import annotations

import math

from footstep_planner.config import resolve
from footstep_planner.exceptions import InputError
from footstep_planner.lipm.singular_lq import SingularLQ
from footstep_planner.types import RecoveryPlan
from footstep_planner.whole_body import zmp_correction as zc
from footstep_planner.whole_body.correction_loop import Correction
from footstep_planner.whole_body.job import WholeBodyJob
from footstep_planner.whole_body.joint_limits import describe_violation, LIMIT_OK, limits_kernel
from footstep_planner.whole_body.kinematics import RobotKinematics
from footstep_planner.whole_body.leg_ik import STATUS_TEXT
from footstep_planner.whole_body.multilink_zmp import GRAVITY_MPS2
from footstep_planner.whole_body.params import STRICT_PREFIXES, WHOLE_BODY_PARAMS
from footstep_planner.whole_body.plans import check_plan, standing_plan, WholeBodyPlan
from footstep_planner.whole_body.posture import BodyModel, BodyTrajectory, leg_parameters
from footstep_planner.whole_body.window import fill_reference, fill_soles, WindowBuffers
from footstep_planner.whole_body.yaw_rotations import plan_rotations
import hrp3l_description as hrp
import numpy as np

__all__ = ['standing_plan', 'STRICT_PREFIXES', 'WHOLE_BODY_PARAMS', 'WholeBodyGenerator',
           'WholeBodyPlan']


def _time_s(plan: RecoveryPlan, k: int) -> float:
    """Return the time (s) of frame ``k`` of ``plan``."""
    return plan.t0_s + k * plan.dt_s


class WholeBodyGenerator:
    """
    Whole-body trajectories from recovery plans.

    Call ``warm_up()`` before the first tick. Not thread-safe: one generator per thread
    (calls share work arrays).

    Args:
        params: ``whole_body.*`` values (defaults from WHOLE_BODY_PARAMS).
        model: a Pinocchio model (default HRP3L-JSK).
        gravity_mps2: the planner's g (m/s^2), read from ``params['gravity_mps2']`` when
            given there (a node's parameters carry it once for both).

    """

    def __init__(self, params: dict | None = None, model=None,
                 gravity_mps2: float | None = None):
        self.params = resolve(WHOLE_BODY_PARAMS, params, STRICT_PREFIXES)
        self.model = model if model is not None else hrp.load_model()
        self.kin = RobotKinematics(self.model)
        if gravity_mps2 is None:
            gravity_mps2 = (params or {}).get('gravity_mps2', GRAVITY_MPS2)
        self.gravity_mps2 = float(gravity_mps2)
        self.joint_names = self.kin.joint_names
        self.lower, self.upper, self.velocity_limit = hrp.joint_limits(self.model)
        self._lq_cache: dict = {}
        self._eye = np.zeros((0, 3, 3))
        self._window_work: dict[int, WindowBuffers] = {}
        self._last_window: WindowBuffers | None = None
        self._checked_plan: RecoveryPlan | None = None
        self.standing_offset = self._standing_offset()
        scratch = self.kin.scratch()
        # per-frame COM passes: none (posture.py: why not COM tracking on every frame)
        self.body = BodyModel(self.kin.arrays, scratch, leg_parameters(), 0,
                              self._com_gain(scratch))

    # ------------------------------------------------------------- helpers
    def _standing_offset(self) -> np.ndarray:
        import pinocchio as pin
        data = self.model.createData()
        q = hrp.standing_configuration()
        return q[:2] - pin.centerOfMass(self.model, data, q)[:2]

    def _com_gain(self, scratch) -> float:
        """
        Return 1 / (dCOM/dwaist) with the soles fixed, at the standing posture.

        The legs' mass moves less than the waist, so a COM error needs a larger waist step.
        """
        from footstep_planner.whole_body.kinematics import frame_com
        from footstep_planner.whole_body.leg_ik import LegIK
        q0 = hrp.standing_configuration()
        y = hrp.HIP_OFFSET_Y_M
        soles = (np.array([0.0, y, 0.0]), np.array([0.0, -y, 0.0]))
        coms = []
        for dx in (-1e-4, 1e-4):
            waist = q0[:3] + np.array([dx, 0.0, 0.0])
            q = np.concatenate([LegIK(side).solve(waist, np.eye(3), sole, np.eye(3))[0][0]
                                for side, sole in zip(('left', 'right'), soles)])
            c = np.empty(3)
            frame_com(waist, np.eye(3), q, self.kin.arrays, scratch, c)
            coms.append(c[0])
        return float(2e-4 / (coms[1] - coms[0]))

    def eye(self, n: int) -> np.ndarray:
        """Return n identity rotations (n, 3, 3), shared (do not write)."""
        if self._eye.shape[0] < n:
            self._eye = np.ascontiguousarray(np.broadcast_to(np.eye(3), (n, 3, 3)))
        return self._eye[:n]

    def lq(self, dt_s: float, com_height_m: float) -> SingularLQ:
        """Return the Euler SingularLQ of the correction for this period and COM height."""
        key = (dt_s, com_height_m)
        if key not in self._lq_cache:
            self._lq_cache[key] = SingularLQ(dt_s, com_height_m, self.gravity_mps2, 'euler')
        return self._lq_cache[key]

    def _frames(self, plan, seconds: float, n_frames) -> int:
        m = n_frames if n_frames is not None else int(round(seconds / plan.dt_s))
        if int(m) != m or m < 1:
            raise InputError(f'n_frames must be a positive integer, got {n_frames!r}')
        return min(int(m), plan.n_samples)

    def _check(self, plan: RecoveryPlan, follows_window: bool = False) -> None:
        """
        Check ``plan`` (``check_plan``), unless its first window was just made.

        The trigger tick asks for the window and the job of the same plan; one check is enough.
        """
        if not (follows_window and plan is self._checked_plan):
            check_plan(plan)
        self._checked_plan = None

    # ------------------------------------------------------- the correction
    def settings(self, plan: RecoveryPlan, m: int,
                 window: bool = False) -> zc.CorrectionSettings:
        """
        Return the correction's settings for the first ``m`` frames of ``plan``.

        ``window``: the first window's, whose iterations ``whole_body.window_max_iterations``
        caps too.
        """
        p = self.params
        cap = int(p['whole_body.max_iterations'])
        if window:
            cap = min(cap, int(p['whole_body.window_max_iterations']))
        return zc.CorrectionSettings(
            m_frames=int(m), max_iterations=cap,
            com_alignment_passes=int(p['whole_body.com_alignment_passes']),
            tolerance_m=float(p['whole_body.zmp_tolerance_m']),
            gain=float(p['whole_body.ilc_gain']), stall_ratio=float(p['whole_body.stall_ratio']),
            height_gain=float(p['whole_body.height_gain']), dt_s=float(plan.dt_s),
            gravity_mps2=self.gravity_mps2, floor_z_m=float(p['whole_body.floor_height_m']),
            total_mass_kg=self.kin.total_mass_kg)

    def correction(self, plan: RecoveryPlan, m: int, work=None,
                   settings: zc.CorrectionSettings | None = None, loop=None) -> Correction:
        """
        Return the correction of ``plan``'s first ``m`` frames, ready to run or step.

        Args:
            plan: a checked RecoveryPlan.
            m: frames to correct (<= plan.n_samples).
            work: CorrectionWork of plan.n_samples + 2 samples to reuse (default: new).
            settings: instead of ``settings(plan, m)`` (tests).
            loop: a LoopState to reuse (default: new).

        """
        ext = plan.n_samples + 2
        work = work if work is not None else zc.allocate_work(ext)
        pplan = fill_reference(plan, work, np.empty_like(work.pref))
        work.offset[:, :] = self.standing_offset[:, None]
        fill = min(ext, m + 2)   # the frames the kernels pose
        left, right = fill_soles(plan, fill, (np.empty((ext, 3)), np.empty((ext, 3))))
        waist_R, left_R, right_R = plan_rotations(plan, ext, fill, self.eye(ext))
        lead = self.waist_lead(plan, ext, fill)
        trajectory = BodyTrajectory(np.full(ext, self.params['whole_body.body_height_m']),
                                    waist_R, left, left_R, right, right_R, 1.0 + lead)
        inputs = zc.CorrectionInputs(np.ascontiguousarray(plan.com[0], dtype=np.float64),
                                     np.ascontiguousarray(plan.com_vel[0], dtype=np.float64),
                                     pplan, trajectory, lead)
        lipm = self.lq(plan.dt_s, plan.com_height_m).constants
        # the first frame is aligned on the measured COM by the loop's first piece
        return Correction(settings or self.settings(plan, m), lipm, self.body, inputs, work,
                          loop)

    def waist_lead(self, plan: RecoveryPlan, ext: int, fill: int) -> np.ndarray:
        """
        Return how much the waist leads the COM, ``scale_k - 1`` (ext,; frames < ``fill`` set).

        waist = scale_k COM_k + offset_k; with velocity_alignment_s > 0,
        ``scale_k = 1 + (G - 1) e^(-t/tau)`` makes the multi-link COM start at the measured
        velocity too (the stance legs' mass follows the waist only partly, G = 1/(dCOM/
        dwaist)). Either way the waist then just follows the COM.
        """
        tau = self.params['whole_body.velocity_alignment_s']
        lead = np.zeros(ext)
        if tau > 0.0:
            lead[:fill] = (self.body.com_gain - 1.0) * np.exp(-plan.dt_s * np.arange(fill) / tau)
        return lead

    def solve(self, plan: RecoveryPlan, correction: Correction) -> WholeBodyPlan:
        """Run ``correction`` to its end in one call; return the JointPlan it gives."""
        correction.run()
        return self.joint_plan(plan, correction)

    # -------------------------------------------------------------- public
    def first_window(self, plan: RecoveryPlan, n_frames: int | None = None) -> WholeBodyPlan:
        """
        Return the first ``n_frames`` (default ``window_s`` worth) corrected, in one call.

        Under ``whole_body.window_max_iterations`` a feasible window may stop short of
        ``max_iterations`` (the trigger tick's budget): ``refine_window`` finishes it.

        Raises
            InputError: for a malformed plan or ``n_frames``.

        """
        self._check(plan)
        self._checked_plan = plan
        m = self._frames(plan, self.params['whole_body.window_s'], n_frames)
        ext = plan.n_samples + 2
        buffers = self._window_work.get(ext)
        if buffers is None:  # the inputs are rewritten in every trigger tick (window.py)
            buffers = self._window_work[ext] = WindowBuffers(ext)
        self._last_window = buffers
        return buffers.solve(self, plan, m)

    def refine_window(self, plan: RecoveryPlan) -> WholeBodyPlan | None:
        """
        Return the last first window of ``plan`` corrected to ``max_iterations``.

        For a window that ``whole_body.window_max_iterations`` stopped short of it (the
        trigger tick's budget): the next tick finishes it, bit for bit the window of the
        full cap. None when there is nothing to finish (``window.WindowBuffers.refined``).
        """
        buffers = self._last_window
        return None if buffers is None else buffers.refined(self, plan)

    def full(self, plan: RecoveryPlan) -> WholeBodyPlan:
        """
        Return the whole horizon (``horizon_s``, at most the plan) corrected, in one call.

        Raises
            InputError: for a malformed plan.

        """
        self._check(plan)
        m = self._frames(plan, self.params['whole_body.horizon_s'], None)
        return self.solve(plan, self.correction(plan, m))

    def job(self, plan: RecoveryPlan) -> WholeBodyJob:
        """
        Return the whole horizon's correction as a resumable WholeBodyJob.

        Call its ``step(budget_s)`` until it returns True.

        Raises
            InputError: for a malformed plan.

        """
        self._check(plan, follows_window=True)
        return WholeBodyJob(self, plan, self._frames(plan, self.params['whole_body.horizon_s'],
                                                     None))

    def warm_up(self) -> None:
        """
        Compile and touch every kernel and Python path.

        Seconds the first time, cached on disk after; with a tolerance no plan meets, so the
        correction's branches run too.
        """
        plan = standing_plan(n_samples=300)
        plan.zmp_ref[100:, 0] = 0.02   # a small ZMP shift: the COM moves, the legs follow
        plan.com[:], plan.com_vel[:] = 0.0, 0.0
        saved = dict(self.params)
        self.params['whole_body.zmp_tolerance_m'] = 1e-5
        self.params['whole_body.max_iterations'] = 2
        try:
            self.first_window(plan)
            self.refine_window(plan)
            self.full(plan)
            job = self.job(plan)
            while not job.step(1.0):
                pass
        finally:
            self.params.update(saved)

    # ------------------------------------------------------------- results
    def joint_plan(self, plan: RecoveryPlan, correction: Correction) -> WholeBodyPlan:
        """
        Return the JointPlan of a finished ``correction``.

        Joints, velocities, the multi-link ZMP and COM, feasibility with the reason.
        """
        m, work = correction.settings.m_frames, correction.work
        q = work.q[:m].copy()
        vel = np.empty_like(q)
        limits = limits_kernel(work.q, m, plan.dt_s, self.lower, self.upper,
                               self.velocity_limit, vel)
        reason = self._infeasibility(plan, correction, q, vel, limits)
        offset = correction.loop.offset_m.copy()
        beyond = float(correction.loop.beyond_m[0])
        feasible = not reason
        if feasible and correction.stop != zc.STOP_CONVERGED:
            tol = self.params['whole_body.zmp_tolerance_m']
            reason = (f'ZMP correction: {zc.STOP_TEXT[correction.stop]} after '
                      f'{correction.iterations} iterations, error '
                      f'{correction.error_m * 1e3:.2f} mm > {tol * 1e3:.2f} mm, of which '
                      f'{math.hypot(*offset) * 1e3:.1f} mm is the weighted mean offset no '
                      f'correction removes (the rest: {beyond * 1e3:.2f} mm)')
        return self._plan(plan, correction, q, vel, feasible, reason, offset, beyond)

    def _plan(self, plan, correction, q, vel, feasible, reason, offset, beyond):
        m, work = correction.settings.m_frames, correction.work
        return WholeBodyPlan(t0_s=plan.t0_s, dt_s=plan.dt_s, joint_names=self.joint_names,
                             positions=q, velocities=vel,
                             zmp_multilink=work.zmp[:, :m].T.copy(),
                             zmp_error_m=correction.error_m,
                             ilc_iterations=correction.iterations,
                             converged=correction.stop == zc.STOP_CONVERGED, feasible=feasible,
                             reason=reason, com_multilink=work.com_ml[:m, :2].copy(),
                             com_vel_multilink=work.h[:m, :2] / self.kin.total_mass_kg,
                             zmp_offset_m=offset, zmp_error_beyond_offset_m=beyond)

    def _infeasibility(self, plan, correction, q, vel, limits) -> str:
        """
        Return why the corrected trajectory cannot be executed, '' when it can.

        In this order: the IK (unless a joint limit is broken earlier), the floor, a joint
        limit, the ZMP error.
        """
        bad_k, bad_j, kind = limits
        stop, work, m = correction.stop, correction.work, correction.settings.m_frames
        if stop == zc.STOP_IK_FAILED:
            ik_bad = int(np.flatnonzero(np.any(work.status[:m + 2] != 0, axis=1))[0])
            if not (kind != LIMIT_OK and bad_k < ik_bad):
                leg = 0 if work.status[ik_bad, 0] != 0 else 1
                t_s = _time_s(plan, ik_bad)
                return (f'{("left", "right")[leg]} leg unreachable at t={t_s:.3f} s '
                        f'(frame {ik_bad}): {STATUS_TEXT[int(work.status[ik_bad, leg])]}')
        if stop == zc.STOP_FLOOR_PULL:
            fz = (np.diff(work.h[:m + 1, 2]) / plan.dt_s
                  + self.kin.total_mass_kg * self.gravity_mps2)
            bad = int(np.argmin(fz))
            return (f'the motion needs the floor to pull at t={_time_s(plan, bad):.3f} s '
                    f'(frame {bad}): normal force {fz[bad]:.0f} N')
        if kind != LIMIT_OK:
            return describe_violation(kind, self.joint_names[bad_j], _time_s(plan, bad_k),
                                      q[bad_k, bad_j], vel[bad_k, bad_j], self.lower[bad_j],
                                      self.upper[bad_j], self.velocity_limit[bad_j])
        limit = self.params['whole_body.max_zmp_error_m']
        if correction.error_m > limit:
            return (f'ZMP correction: {zc.STOP_TEXT[stop]} after {correction.iterations} '
                    f'iterations, the multi-link ZMP is still {correction.error_m * 1e3:.1f} '
                    f'mm off the plan (limit {limit * 1e3:.0f} mm)')
        return ''
