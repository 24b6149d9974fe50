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

For the 1 ms tick the work is split (ARCHITECTURE.md, "stream it"):

* ``first_window(plan)``: the first ``window_s`` (0.2 s, 40 frames) corrected, one call;
* ``job(plan)``: the whole horizon (5 s) as a ``WholeBodyJob`` (``whole_body_job``) whose
  ``step(budget_s)`` does pieces of at most ``chunk_frames`` frames until the budget is
  spent, so a node can spread it over ticks; ``full(plan)`` is the same in one call.

Measured (bench ``whole_body``): the corrected multi-link ZMP ends within 1-5 mm of what
the correction can reach; the rest is an offset set by the initial state and the legs'
angular momentum that no reference correction removes (``zmp_correction``, "What cannot
be corrected"), 5-34 mm on the benchmark pushes, 34 mm on the paper's push with the
planner's 0.4 m first step in 0.23 s (corrected: 37 mm).
"""
from __future__ import annotations

from dataclasses import dataclass, field
import math

from footstep_planner.config import ParamSpec, resolve
from footstep_planner.exceptions import InputError
from footstep_planner.lipm.singular_lq import SingularLQ
from footstep_planner.optimizer.plan_builder import last_zmp_change
from footstep_planner.types import JointPlan, RecoveryPlan
from footstep_planner.whole_body import zmp_correction as zc
from footstep_planner.whole_body.job import WholeBodyJob
from footstep_planner.whole_body.joint_limits import describe_violation, LIMIT_OK, limits_kernel
from footstep_planner.whole_body.kinematics import RobotKinematics
from footstep_planner.whole_body.leg_ik import STATUS_TEXT
from footstep_planner.whole_body.multilink_zmp import GRAVITY_MPS2
from footstep_planner.whole_body.posture import leg_parameters, pose_frames
import hrp3l_description as hrp
import numba
import numpy as np

WHOLE_BODY_PARAMS = (
    ParamSpec('whole_body.zmp_tolerance_m', 0.005,
              'ZMP correction stops when the multi-link ZMP is this close to the plan (m)',
              min=1e-5, max=0.1),
    ParamSpec('whole_body.max_zmp_error_m', 0.08,
              'a trajectory whose multi-link ZMP stays further than this from the plan after '
              'the correction is infeasible (m); the plan puts the ZMP at the ankle, 9 cm in '
              'front of the heel, and the correction leaves a deliberate shift of up to ~6 cm '
              'along the push while stepping (zmp_correction, "Nondivergence")',
              min=0.001, max=1.0),
    ParamSpec('whole_body.max_iterations', 5, 'cap on ZMP-correction iterations', min=0, max=50),
    ParamSpec('whole_body.stall_ratio', 0.9,
              'stop the correction when an iteration leaves more than this share of the '
              'error (1 = never stop early)', min=0.1, max=1.0),
    ParamSpec('whole_body.height_gain', 1.0,
              'share of the multi-link COM\'s height change taken off the waist height per '
              'iteration, so the robot\'s COM stays level as the LIPM\'s (zmp_correction.'
              'level_body); 0 = the waist height stays at body_height_m', min=0.0, max=1.5),
    ParamSpec('whole_body.ilc_gain', 0.8, 'share of the ZMP error fed back per iteration',
              min=0.05, max=1.5),
    ParamSpec('whole_body.body_height_m', round(hrp.standing_waist_height_m(), 4),
              'waist height above the floor, designed in advance (m); 0.609 = standing '
              'posture with the COM at 0.62 m', min=0.4, max=0.7),
    ParamSpec('whole_body.floor_height_m', 0.0, 'height of the floor the ZMP lies on (m)',
              min=-1.0, max=1.0),
    ParamSpec('whole_body.window_s', 0.2, 'first window, published in the trigger tick (s)',
              min=0.01, max=1.0),
    ParamSpec('whole_body.horizon_s', 5.0, 'length of the full joint trajectory (s)',
              min=0.1, max=20.0),
    ParamSpec('whole_body.com_alignment_passes', 4,
              'Newton steps putting the first frame\'s multi-link COM on the measured COM',
              min=0, max=20),
    ParamSpec('whole_body.velocity_alignment_s', 0.1,
              'if > 0, the waist leads the COM at first so that the multi-link COM starts at '
              'the measured velocity, the lead fading with this time constant (s). 0: the '
              'waist starts at the measured velocity, as the paper\'s body-link state, and the '
              'multi-link COM at about 3/4 of it: the command then starts with its DCM ~4 cm '
              'behind the measured one on the paper\'s push, which the robot\'s stabiliser '
              'and the plan-following trigger read as an error (measured in closed loop on '
              'the mock: a replan every tick). '
              'The corrected ZMP error is then larger (37 mm instead of 9 mm on the paper\'s '
              'push): with 0 the velocity mismatch happens to cancel most of the legs\' '
              'momentum in the eq. 30 offset (zmp_correction), an agreement bought with a '
              'command that disagrees with the state it starts from', min=0.0, max=2.0),
    ParamSpec('whole_body.chunk_frames', 100,
              'frames per incremental step of the full trajectory', min=5, max=2000),
)
STRICT_PREFIXES = ('whole_body.',)


@numba.njit(cache=True, nogil=True)
def _all_finite(arr) -> bool:
    """True when every entry of the 2-D float array ``arr`` is finite (one pass, no
    temporary: ``np.isfinite(arr).all()`` allocates a mask of the whole plan)."""
    for k in range(arr.shape[0]):
        for j in range(arr.shape[1]):
            if not math.isfinite(arr[k, j]):
                return False
    return True


def _check_plan(plan: RecoveryPlan) -> int:
    if not isinstance(plan, RecoveryPlan):
        raise InputError(f'expected a RecoveryPlan, got {type(plan).__name__}')
    n = plan.n_samples
    if not (plan.dt_s > 0.0 and math.isfinite(plan.dt_s)) or not math.isfinite(plan.t0_s):
        raise InputError(f'plan dt_s/t0_s must be finite, dt_s > 0: {plan.dt_s}, {plan.t0_s}')
    if not (plan.com_height_m > 0.0 and math.isfinite(plan.com_height_m)):
        raise InputError(f'plan com_height_m must be finite and > 0: {plan.com_height_m}')
    if n < 3:
        raise InputError(f'plan needs at least 3 samples, has {n}')
    for name, cols in (('zmp_ref', 2), ('com', 2), ('com_vel', 2), ('left_sole', 3),
                       ('right_sole', 3)):
        arr = np.asarray(getattr(plan, name))
        if arr.shape != (n, cols):
            raise InputError(f'plan.{name} must have shape ({n}, {cols}), got {arr.shape}')
        finite = (_all_finite(arr) if arr.dtype == np.float64
                  else bool(np.all(np.isfinite(arr))))
        if not finite:
            raise InputError(f'plan.{name} contains non-finite values')
    return n


class _Problem:
    """The compiled kernels' inputs for one plan (extended by two held samples)."""

    def __init__(self, gen: 'WholeBodyGenerator', plan: RecoveryPlan, n_fill: int, work=None):
        n = plan.n_samples
        ext = n + 2
        self.work = work if work is not None else zc.allocate_work(ext)
        pref, offset = self.work[0], self.work[3]
        pref[:, :n] = plan.zmp_ref.T
        pref[:, n:] = pref[:, n - 1:n]
        self.pplan = pref.copy()
        # the eq. 30 residual goes to the stepping phase, not to where the robot comes to
        # rest (zmp_correction, "Nondivergence")
        shape = self.work[10]
        shape[:] = 1.0
        settled = last_zmp_change(plan.zmp_ref)
        if settled:
            shape[settled:] = 0.0
        offset[:, 0] = gen.standing_offset
        fill = min(ext, n_fill + 2)
        eye = gen.eye(ext)
        z = np.full(ext, gen.params['whole_body.body_height_m'])
        soles = []
        for sole in (plan.left_sole, plan.right_sole):
            p = np.empty((ext, 3))
            m = min(fill, n)
            p[:m] = sole[:m]
            p[m:fill] = sole[n - 1] if m == n else sole[m - 1]
            soles.append(p)
        # waist = scale_k COM_k + offset_k. The offset puts the first frame's multi-link COM
        # on the measured COM; with velocity_alignment_s > 0, scale_k = 1 + (G - 1) e^(-t/tau)
        # makes the waist lead the COM at first so the multi-link COM also starts at the
        # measured velocity (the stance legs' mass follows the waist only partly,
        # G = 1/(dCOM/dwaist)). Either way the waist then just follows the COM (posture.py:
        # why not COM tracking on every frame).
        # only the frames the kernels pose (``fill``) need the lead and the waist offset
        tau = gen.params['whole_body.velocity_alignment_s']
        lead = np.zeros(ext)
        if tau > 0.0:
            lead[:fill] = (gen.com_ik[1] - 1.0) * np.exp(-plan.dt_s * np.arange(fill) / tau)
        self.trajectory = (z, eye, soles[0], eye, soles[1], eye, 1.0 + lead)
        self.x0 = np.ascontiguousarray(plan.com[0], dtype=np.float64)
        self.xdot0 = np.ascontiguousarray(plan.com_vel[0], dtype=np.float64)
        lq = gen.lq(plan.dt_s, plan.com_height_m)
        self.lq = (lq.omega, lq.lam, lq.mu)
        com, base_p, q, status = self.work[1], self.work[4], self.work[5], self.work[6]
        com[:, 0] = self.x0
        offset[:, 0] -= lead[0] * self.x0
        pose_frames(0, 1, com, offset, self.trajectory, gen.legs,
                    gen.params['whole_body.com_alignment_passes'], gen.com_ik[1],
                    gen.kin.arrays, gen._scratch, base_p, q, status)
        aligned = offset[:, 0] + lead[0] * self.x0   # waist - COM at the first frame
        offset[:, :fill] = aligned[:, None] - lead[None, :fill] * self.x0[:, None]


class WholeBodyGenerator:
    """
    Whole-body trajectories from recovery plans.

    ``params``: ``whole_body.*`` values (defaults from WHOLE_BODY_PARAMS); ``model``: a Pinocchio
    model (default HRP3L-JSK); ``gravity_mps2`` (m/s^2): the planner's, read from
    ``params['gravity_mps2']`` when given there (a node's parameters carry it once for both). Call
    ``warm_up()`` before the first tick. Not thread-safe: one generator per thread (calls share
    work arrays).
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
        self.legs = leg_parameters()
        self._scratch = self.kin.scratch()
        self._lq_cache = {}
        self._eye = np.zeros((0, 3, 3))
        self._window_work = {}
        self._checked_plan = None
        self.standing_offset = self._standing_offset()
        self.com_ik = (0, self._com_gain())  # per-frame COM passes: none (see posture.py)

    # ------------------------------------------------------------- helpers
    def _standing_offset(self) -> np.ndarray:
        import pinocchio as pin
        data = self.model.createData()
        q = hrp.standing_configuration()
        return q[:2] - pin.centerOfMass(self.model, data, q)[:2]

    def _com_gain(self) -> float:
        """1 / (dCOM/dwaist) with the soles fixed, at the standing posture: the legs' mass
        moves less than the waist, so a COM error needs a larger waist step."""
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
            frame_com(waist, np.eye(3), q, self.kin.arrays, self._scratch, c)
            coms.append(c[0])
        return float(2e-4 / (coms[1] - coms[0]))

    def eye(self, n: int) -> np.ndarray:
        if self._eye.shape[0] < n:
            self._eye = np.ascontiguousarray(np.broadcast_to(np.eye(3), (n, 3, 3)))
        return self._eye[:n]

    def lq(self, dt_s: float, com_height_m: float) -> SingularLQ:
        key = (dt_s, com_height_m)
        if key not in self._lq_cache:
            self._lq_cache[key] = SingularLQ(dt_s, com_height_m, self.gravity_mps2, 'euler')
        return self._lq_cache[key]

    def _frames(self, plan, seconds: float, n_frames) -> int:
        m = n_frames if n_frames is not None else int(round(seconds / plan.dt_s))
        if int(m) != m or m < 1:
            raise InputError(f'n_frames must be a positive integer, got {n_frames!r}')
        return min(int(m), plan.n_samples)

    def problem(self, plan: RecoveryPlan, m: int, work=None) -> '_Problem':
        """Return the kernels' inputs for ``plan``, its first ``m`` frames filled."""
        return _Problem(self, plan, m, work)

    def _kernel_args(self, prob: _Problem):
        return (prob.lq, prob.trajectory, self.legs, self.com_ik, self.kin.arrays,
                self._scratch, prob.work)

    def _check(self, plan: RecoveryPlan, follows_window: bool = False) -> None:
        """``_check_plan``, except for the job of the plan whose first window was just made
        (the trigger tick asks for both; a check takes 15 us)."""
        if not (follows_window and plan is self._checked_plan):
            _check_plan(plan)
        self._checked_plan = None

    # -------------------------------------------------------------- public
    def first_window(self, plan: RecoveryPlan, n_frames: int | None = None) -> JointPlan:
        """Return the first ``n_frames`` (default ``window_s`` worth) corrected, in one call."""
        self._check(plan)
        self._checked_plan = plan
        m = self._frames(plan, self.params['whole_body.window_s'], n_frames)
        ext = plan.n_samples + 2
        if ext not in self._window_work:  # the work arrays are reused in every trigger tick
            self._window_work[ext] = zc.allocate_work(ext)
        prob = _Problem(self, plan, m, self._window_work[ext])
        return self._solve(plan, prob, m)

    def full(self, plan: RecoveryPlan) -> JointPlan:
        """Return the whole horizon (``horizon_s``, at most the plan) corrected, in one call."""
        self._check(plan)
        m = self._frames(plan, self.params['whole_body.horizon_s'], None)
        return self._solve(plan, _Problem(self, plan, m), m)

    def job(self, plan: RecoveryPlan) -> 'WholeBodyJob':
        """Return the whole horizon as a resumable job (``step(budget_s)`` until it returns True)."""
        self._check(plan, follows_window=True)
        return WholeBodyJob(self, plan, self._frames(plan, self.params['whole_body.horizon_s'],
                                                     None))

    def warm_up(self) -> None:
        """Compile and touch every kernel and Python path (seconds the first time, cached on
        disk after), with a tolerance no plan meets so the correction branches run too."""
        plan = standing_plan(n_samples=300)
        plan.zmp_ref[100:, 0] = 0.02   # a small ZMP shift: the COM moves, the legs follow
        plan.com[:], plan.com_vel[:] = 0.0, 0.0
        saved = dict(self.params)
        self.params['whole_body.zmp_tolerance_m'] = 1e-5
        self.params['whole_body.max_iterations'] = 2
        try:
            self.first_window(plan)
            self.full(plan)
            job = self.job(plan)
            while not job.step(1.0):
                pass
        finally:
            self.params.update(saved)

    # ------------------------------------------------------------ internals
    def _solve(self, plan, prob: _Problem, m: int) -> JointPlan:
        p = self.params
        history = np.empty(p['whole_body.max_iterations'] + 1)
        lq, traj, legs, com_ik, arrays, scratch, work = self._kernel_args(prob)
        its, stop = zc.correct(m, p['whole_body.max_iterations'], p['whole_body.zmp_tolerance_m'],
                               p['whole_body.ilc_gain'], prob.x0, prob.xdot0, prob.pplan, lq,
                               traj, legs, com_ik, arrays, scratch, work, plan.dt_s,
                               self.gravity_mps2,
                               p['whole_body.floor_height_m'], self.kin.total_mass_kg, history,
                               p['whole_body.stall_ratio'], p['whole_body.height_gain'])
        return self._result(plan, prob, m, int(its), int(stop), float(history[its]))

    def _result(self, plan, prob: _Problem, m: int, its: int, stop: int, err: float) -> JointPlan:
        q_all, status, zmp = prob.work[5], prob.work[6], prob.work[9]
        q = q_all[:m].copy()
        vel = np.empty_like(q)
        bad_k, bad_j, kind = limits_kernel(q_all, m, plan.dt_s, self.lower, self.upper,
                                           self.velocity_limit, vel)
        converged = stop == zc.STOP_CONVERGED
        tol = self.params['whole_body.zmp_tolerance_m']
        feasible, reason = True, ''
        ik_bad = -1
        if stop == zc.STOP_IK_FAILED:
            ik_bad = int(np.flatnonzero(np.any(status[:m + 2] != 0, axis=1))[0])
        if stop == zc.STOP_IK_FAILED and not (kind != LIMIT_OK and bad_k < ik_bad):
            leg = 0 if status[ik_bad, 0] != 0 else 1
            feasible = False
            reason = (f'{("left", "right")[leg]} leg unreachable at '
                      f't={plan.t0_s + ik_bad * plan.dt_s:.3f} s (frame {ik_bad}): '
                      f'{STATUS_TEXT[int(status[ik_bad, leg])]}')
        elif stop == zc.STOP_FLOOR_PULL:
            h = prob.work[8]
            fz = np.diff(h[:m + 1, 2]) / plan.dt_s + self.kin.total_mass_kg * self.gravity_mps2
            bad = int(np.argmin(fz))
            feasible = False
            t = plan.t0_s + bad * plan.dt_s
            reason = (f'the motion needs the floor to pull at t={t:.3f} s '
                      f'(frame {bad}): normal force {fz[bad]:.0f} N')
        elif kind != LIMIT_OK:
            feasible = False
            reason = describe_violation(kind, self.joint_names[bad_j],
                                        plan.t0_s + bad_k * plan.dt_s, q[bad_k, bad_j],
                                        vel[bad_k, bad_j], self.lower[bad_j],
                                        self.upper[bad_j], self.velocity_limit[bad_j])
        elif err > self.params['whole_body.max_zmp_error_m']:
            feasible = False
            reason = (f'ZMP correction: {zc.STOP_TEXT[stop]} after {its} iterations, the '
                      f'multi-link ZMP is still {err * 1e3:.1f} mm off the plan (limit '
                      f'{self.params["whole_body.max_zmp_error_m"] * 1e3:.0f} mm)')
        com_ml, h = prob.work[7], prob.work[8]
        rho = 1.0 / prob.lq[1]
        offset = np.array(zc.zmp_offset(prob.pplan, prob.work, m, rho))
        beyond = zc.beyond_offset(prob.pplan, prob.work, m, rho)[0]
        if feasible and not converged:
            reason = (f'ZMP correction: {zc.STOP_TEXT[stop]} after {its} iterations, '
                      f'error {err * 1e3:.2f} mm > {tol * 1e3:.2f} mm, of which '
                      f'{math.hypot(*offset) * 1e3:.1f} mm is the weighted mean offset no '
                      f'correction removes (the rest: {beyond * 1e3:.2f} mm)')
        return WholeBodyPlan(t0_s=plan.t0_s, dt_s=plan.dt_s, joint_names=self.joint_names,
                             positions=q, velocities=vel, zmp_multilink=zmp[:, :m].T.copy(),
                             zmp_error_m=err, ilc_iterations=its, converged=converged,
                             feasible=feasible, reason=reason,
                             com_multilink=com_ml[:m, :2].copy(),
                             com_vel_multilink=h[:m, :2] / self.kin.total_mass_kg,
                             zmp_offset_m=offset, zmp_error_beyond_offset_m=beyond)


@dataclass
class WholeBodyPlan(JointPlan):
    """A JointPlan plus the multi-link COM (M, 2) m and its velocity (M, 2) m/s (from the
    momentum, forward differences) of the same frames: what the robot's COM does when it
    executes the joints, which is not the plan's point mass (the swing leg, the ZMP
    correction). The trigger compares the measured state with it (``trigger``).

    ``zmp_offset_m`` (2,) m: the eq. 30-weighted mean of the multi-link ZMP's error over
    the M frames (``zmp_correction.zmp_offset``); always ``zmp_error_m >= |zmp_offset_m|``.
    Over a horizon much longer than 1/omega (the full 5 s) it is the part of the error set
    by the initial state and the legs' angular momentum, which no correction removes.
    ``zmp_error_beyond_offset_m``: how far the error is from the correction's fixed point
    (``zmp_correction.beyond_offset``), i.e. what more iterations could still remove."""

    com_multilink: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    com_vel_multilink: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    zmp_offset_m: np.ndarray = field(default_factory=lambda: np.full(2, np.nan))
    zmp_error_beyond_offset_m: float = math.nan


def standing_plan(n_samples: int = 1000, dt_s: float = 0.005, t0_s: float = 0.0) -> RecoveryPlan:
    """Return a plan that stands still in the nominal posture (warm-up, tests, benchmarks)."""
    n = int(n_samples)
    y = hrp.HIP_OFFSET_Y_M
    zeros2 = np.zeros((n, 2))
    left = np.tile([0.0, y, 0.0], (n, 1))
    right = np.tile([0.0, -y, 0.0], (n, 1))
    ones = np.ones(n, dtype=bool)
    return RecoveryPlan(t0_s=t0_s, dt_s=dt_s, com_height_m=hrp.NOMINAL_COM_HEIGHT_M,
                        footsteps=(), zmp_ref=zeros2.copy(), com=zeros2.copy(),
                        com_vel=zeros2.copy(), left_sole=left, right_sole=right,
                        left_contact=ones, right_contact=ones.copy(), cost=0.0, evaluations=0,
                        feasible=True)
