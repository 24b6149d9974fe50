# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
FootPlacementPlanner: the public entry point of the foot placement optimizer.

``replan(state)`` takes the measured state (ZMP, COM position and velocity, both soles,
contacts, time) and returns a RecoveryPlan (paper section IV): three recovery steps chosen
by DIRECT over (x1, y1, t1) with the second step solved from eq. 30, or a zero-step plan
(only a ZMP shift) when the divergent component is already inside the support.
``should_replan(state)`` is the trigger (section V). Everything hot is numba-compiled;
``warm_up()`` pays the compilation before the first real replan.

The state is moved to a frame centred on the stance sole before the search, so the
result does not depend on where in the world the robot stands (and no precision is lost
far from the origin). The search runs on the sole rectangles' centres,
``limits.sole_center_x_m`` ahead of the sole frames the state and the plan name
(``sole_geometry``).
"""
from __future__ import annotations

from dataclasses import dataclass
import math

from footstep_planner.config import load_param_file
from footstep_planner.exceptions import InputError
from footstep_planner.lipm.singular_lq import SingularLQ
from footstep_planner.optimizer import problem as pb
from footstep_planner.optimizer.cost import evaluate_parts
from footstep_planner.optimizer.direct import DirectWorkspace
from footstep_planner.optimizer.params import PLANNER_PARAMS, resolve_planner_params
from footstep_planner.optimizer.plan_builder import (build_step_plan, build_zero_step_plan,
                                                     inside_double_support, zero_step_target)
from footstep_planner.optimizer.sole_geometry import to_sole_centres, to_sole_frames
from footstep_planner.optimizer.steps import first_foot, search_box
from footstep_planner.optimizer.trigger import ReplanTrigger
from footstep_planner.types import RecoveryPlan
import numpy as np

__all__ = ['FootPlacementPlanner', 'PlannerState', 'PLANNER_PARAMS']

MAX_ABS_VELOCITY_MPS = 100.0   # beyond this a "measurement" is a fault, not a push
MAX_SPAN_M = 100.0             # largest plausible distance between COM, ZMP and soles
MAX_FOOT_SPEED_MPS = 20.0      # beyond this an airborne foot's velocity is a fault
SWING_HEIGHT_RANGE_M = (-0.02, 1.0)  # plausible heights of an airborne sole
MAX_SWING_TIME_S = 10.0        # longest plausible time a foot has been in the air
SOLE_MATCH_M = 1e-6            # the airborne sole and swing_pos name one point


@dataclass(frozen=True)
class PlannerState:
    """
    Measured state of the robot, in the world frame.

    ZMP, COM (m), COM velocity (m/s), soles (m), ``time_s`` (s) on the clock the plan will
    use, and which feet are on the floor. With one foot in the air, ``swing_pos`` (x, y, z)
    m and ``swing_vel`` (m/s) are where that foot is and how it moves (its sole's (x, y)
    is the same point), and ``lift_off_s`` (s) when it left the floor: a replan then moves
    its landing instead of putting it back on the floor. None: not known (the foot lifts
    again from its sole with zero velocity, as before a swing).
    """

    zmp: tuple
    com: tuple
    com_vel: tuple
    left_sole: tuple
    right_sole: tuple
    time_s: float
    left_contact: bool = True
    right_contact: bool = True
    swing_pos: tuple | None = None
    swing_vel: tuple | None = None
    lift_off_s: float | None = None

    def validated(self) -> 'PlannerState':
        """
        Return a copy with plain floats; InputError naming the field for bad values.

        A state that came out of here is returned as it is (the runtime checks once per sample and
        hands the same state to ``should_replan`` and ``replan``).
        """
        if getattr(self, '_checked', False):
            return self
        vals: dict = {}
        for name in ('zmp', 'com', 'com_vel', 'left_sole', 'right_sole'):
            raw = getattr(self, name)
            # the runtime's per-tick state: plain float pairs, checked without numpy (design
            # note, "planner"); the generic path below gives the same answers
            if type(raw) is tuple and len(raw) == 2 and type(raw[0]) is float \
                    and type(raw[1]) is float:
                if not (math.isfinite(raw[0]) and math.isfinite(raw[1])):
                    raise InputError(f'PlannerState.{name} is not finite: {raw!r}')
                vals[name] = raw
                continue
            try:
                arr = np.asarray(raw, dtype=np.float64).reshape(-1)
            except (TypeError, ValueError):
                raise InputError(f'PlannerState.{name} must be (x, y) numbers, got {raw!r}') \
                    from None
            if arr.size < 2:
                raise InputError(f'PlannerState.{name} must have x and y, got {raw!r}')
            if not np.all(np.isfinite(arr[:2])):
                raise InputError(f'PlannerState.{name} is not finite: {raw!r}')
            vals[name] = (float(arr[0]), float(arr[1]))
        try:
            t = float(self.time_s)
        except (TypeError, ValueError):
            raise InputError(f'PlannerState.time_s must be a number, got {self.time_s!r}') \
                from None
        if not math.isfinite(t):
            raise InputError(f'PlannerState.time_s is not finite: {self.time_s!r}')
        if math.hypot(*vals['com_vel']) > MAX_ABS_VELOCITY_MPS:
            raise InputError(f'PlannerState.com_vel {vals["com_vel"]} exceeds '
                             f'{MAX_ABS_VELOCITY_MPS} m/s: not a plausible measurement')
        ref = vals['com']
        for name in ('zmp', 'left_sole', 'right_sole'):
            if math.hypot(vals[name][0] - ref[0], vals[name][1] - ref[1]) > MAX_SPAN_M:
                raise InputError(f'PlannerState.{name} is more than {MAX_SPAN_M} m from '
                                 'the COM: not a plausible measurement')
        left_c, right_c = bool(self.left_contact), bool(self.right_contact)
        airborne = (None if left_c == right_c else
                    vals['left_sole'] if right_c else vals['right_sole'])
        swing = self._validated_swing(airborne, t)
        out = PlannerState(time_s=t, left_contact=left_c, right_contact=right_c, **vals,
                           **swing)
        object.__setattr__(out, '_checked', True)
        return out

    def _validated_swing(self, airborne_sole, time_s: float) -> dict:
        """
        Return the checked swing fields (plain floats); InputError naming a bad one.

        ``airborne_sole``: (x, y) m of the one foot in the air, None when none or both are.
        """
        out: dict = {'swing_pos': None, 'swing_vel': None, 'lift_off_s': None}
        if self.lift_off_s is not None:
            lift = _finite_floats('lift_off_s', self.lift_off_s, 1)[0]
            if not time_s - MAX_SWING_TIME_S <= lift <= time_s:
                raise InputError(f'PlannerState.lift_off_s {lift} is not within '
                                 f'{MAX_SWING_TIME_S} s before time_s {time_s}')
            out['lift_off_s'] = lift
        if self.swing_pos is None:
            if self.swing_vel is not None:
                raise InputError('PlannerState.swing_vel is given without swing_pos')
            return out
        if airborne_sole is None:
            raise InputError('PlannerState.swing_pos is given but not exactly one foot is '
                             'in the air')
        pos = _finite_floats('swing_pos', self.swing_pos, 3)
        if math.hypot(pos[0] - airborne_sole[0], pos[1] - airborne_sole[1]) > SOLE_MATCH_M:
            raise InputError(f'PlannerState.swing_pos {pos} is not above the airborne '
                             f'sole {airborne_sole}')
        if not SWING_HEIGHT_RANGE_M[0] <= pos[2] <= SWING_HEIGHT_RANGE_M[1]:
            raise InputError(f'PlannerState.swing_pos height {pos[2]} m is outside '
                             f'{SWING_HEIGHT_RANGE_M} m: not a plausible measurement')
        vel = (0.0, 0.0, 0.0) if self.swing_vel is None else \
            _finite_floats('swing_vel', self.swing_vel, 3)
        if math.sqrt(sum(v * v for v in vel)) > MAX_FOOT_SPEED_MPS:
            raise InputError(f'PlannerState.swing_vel {vel} exceeds {MAX_FOOT_SPEED_MPS} '
                             'm/s: not a plausible measurement')
        out['swing_pos'], out['swing_vel'] = pos, vel
        return out


def _finite_floats(name: str, raw, size: int) -> tuple:
    """Return ``raw`` as ``size`` plain floats; InputError naming PlannerState.``name``."""
    try:
        arr = np.asarray(raw, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise InputError(f'PlannerState.{name} must be {size} numbers, got {raw!r}') from None
    if arr.size != size or not np.all(np.isfinite(arr)):
        raise InputError(f'PlannerState.{name} must be {size} finite numbers, got {raw!r}')
    return tuple(float(v) for v in arr)


class FootPlacementPlanner:
    """
    Online foot placement (paper section IV) with the parameters of ``PLANNER_PARAMS``.

    Args:
        params: flat ``{dotted name: value}``; missing names take their defaults, bad
            values raise ConfigurationError naming the parameter.

    """

    def __init__(self, params: dict | None = None):
        self.params = resolve_planner_params(params)
        p = self.params
        self.lq = SingularLQ(dt_s=p['dt_s'], com_height_m=p['com_height_m'],
                             gravity_mps2=p['gravity_mps2'], discretization=p['discretization'])
        self.omega = self.lq.omega
        self.n_samples = int(p['planner.horizon_samples'])
        # samples t0 .. t0 + output_horizon_s inclusive (1001 at 5 ms for 5 s)
        self.n_out = max(self.n_samples, int(math.ceil(p['planner.output_horizon_s']
                                                       / p['dt_s'] - 1e-9)) + 1)
        self.problem = pb.new_problem(p, self.lq.omega, self.lq.lam, self.lq.mu)
        self.max_evaluations = int(p['planner.direct_max_evaluations'])
        self.max_iterations = int(p['planner.direct_max_iterations'])
        self.epsilon = float(p['planner.direct_epsilon'])
        self.polish = int(p['planner.direct_polish_divisions'])
        self.workspace = DirectWorkspace(3, self.max_evaluations)
        self.trigger = ReplanTrigger(p['trigger.body_shift_m'], p['trigger.plan_tolerance_m'],
                                     p['trigger.settle_time_s'], self.omega)
        self.last_plan: RecoveryPlan | None = None

    @classmethod
    def from_yaml(cls, path=None) -> 'FootPlacementPlanner':
        """Planner from a ROS 2 parameter file (default: the packaged config/planner.yaml)."""
        return cls(load_param_file(path))

    # ------------------------------------------------------------------ trigger
    def should_replan(self, state: PlannerState) -> bool:
        """Return True when ``state`` calls for a new plan (body shift, or off the plan)."""
        s = state.validated()
        return self.trigger.observe(s.com, s.com_vel, s.time_s)

    # ------------------------------------------------------------------ search
    def prepare(self, state: PlannerState, first_step_time_min_s: float | None = None):
        """
        Fill the problem array for a step plan from ``state``.

        Args:
            state: the measured (or predicted) state.
            first_step_time_min_s: the earliest first landing (s after the state's time)
                instead of the parameters' (kept below ``planner.first_step_time_max_s``),
                or None.

        Returns:
            (validated state, first foot 'left'/'right', local-frame origin = stance sole
            (m), search box lo, hi in that frame: x1 m, y1 m, t1 s after the state's time).

        """
        s = state.validated()
        p = self.params
        w = self.omega
        xi = (s.com[0] + s.com_vel[0] / w, s.com[1] + s.com_vel[1] / w)
        side = first_foot(xi[1], s.left_sole[1], s.right_sole[1], s.left_contact,
                          s.right_contact, p['planner.first_foot_deadband_m'])
        sole_a, sole_b = ((s.left_sole, s.right_sole) if side == 'left'
                          else (s.right_sole, s.left_sole))
        origin = sole_b

        def local(v):
            return (v[0] - origin[0], v[1] - origin[1])

        eta = (s.com[0] - s.com_vel[0] / w, s.com[1] - s.com_vel[1] / w)
        swinging = not (s.left_contact and s.right_contact) and (s.left_contact or
                                                                 s.right_contact)
        t_min = p['planner.first_step_time_min_swinging_s' if swinging
                  else 'planner.first_step_time_min_s']
        t_max = p['planner.first_step_time_max_s']
        later = [] if first_step_time_min_s is None else [float(first_step_time_min_s)]
        if s.swing_pos is not None and s.lift_off_s is not None:
            # the swing lasts at least swing_time_min_s from its lift-off
            later.append(s.lift_off_s + p['planner.swing_time_min_s'] - s.time_s)
        if later:
            t_min = min(max(t_min, *later), 0.9 * t_max)
        swing = (None if s.swing_pos is None or s.swing_vel is None
                 else (s.swing_pos[2],) + s.swing_vel)
        pb.set_state(self.problem, local(s.zmp), local(xi), local(eta), local(sole_a),
                     (0.0, 0.0), side == 'left', t_min, t_max, swing)
        lo, hi = search_box(self.problem, p['planner.search_margin_fraction'])
        return s, side, origin, lo, hi

    def optimize(self, lo, hi):
        """DIRECT on the prepared problem: (z_best, cost, evaluations)."""
        z, f, count, _ = self.workspace.minimize_placement(
            self.problem, lo, hi, self.max_iterations, self.epsilon, self.max_evaluations,
            self.polish)
        return z, f, count

    def _zero_step(self, s: PlannerState):
        """
        Return the zero-step plan when it suffices, else None.

        The ZMP moves to a target inside the support at sample 2 and back to the support
        centre at the end of the optimised horizon, so the COM is caught and returns to the
        centre (eq. 30 holds).
        """
        if not (s.left_contact and s.right_contact):
            return None
        p = self.params
        w = self.omega
        rho = self.lq.rho
        k_return = self.n_samples - 1
        centre = tuple(0.5 * (s.left_sole[i] + s.right_sole[i]) for i in range(2))
        target = tuple(zero_step_target(s.zmp[i], s.com[i] + s.com_vel[i] / w, rho,
                                        centre[i], rho ** k_return) for i in range(2))
        if not inside_double_support(target, s.left_sole, s.right_sole,
                                     p['limits.sole_length_m'], p['limits.sole_width_m'],
                                     p['planner.zero_step_margin_m']):
            return None
        return build_zero_step_plan(self.lq, s.time_s, self.n_out, s.zmp, target, centre,
                                    k_return, s.left_sole, s.right_sole, s.com, s.com_vel,
                                    'zero-step: the divergent component is inside the support')

    def replan(self, state: PlannerState, first_step_time_min_s: float | None = None,
               zero_step: bool = True) -> RecoveryPlan:
        """
        Return a RecoveryPlan from ``state`` (see the module docstring); never NaN.

        An unrecoverable push gives the least-bad plan with ``feasible=False``.

        Args:
            state: the measured (or predicted) state: ZMP, COM (m, m/s), soles (m),
                contacts, time (s).
            first_step_time_min_s: the earliest first landing (s), when the caller needs
                a slower first step than ``planner.first_step_time_min_s`` allows.
            zero_step: False never returns a zero-step plan: the caller needs steps even
                when the DCM is supported (``walking.recovery_steps``).

        Returns:
            The RecoveryPlan: footsteps, landing times, sampled ZMP/COM/soles (section IV),
            or a zero-step plan (only a ZMP shift) when the DCM is already supported and
            ``zero_step`` allows it.

        Raises:
            InputError: a non-finite or implausible state, before any work.

        """
        centre_x_m = self.params['limits.sole_center_x_m']
        s = to_sole_centres(state.validated(), centre_x_m)
        plan = self._zero_step(s) if zero_step else None
        if plan is None:
            s, side, origin, lo, hi = self.prepare(s, first_step_time_min_s)
            z, f, count = self.optimize(lo, hi)
            acc, v_step, v_reach = evaluate_parts(z, self.problem)
            feasible = v_step + v_reach == 0.0
            reason = ''
            if not feasible:
                parts = []
                if v_step > 0.0:
                    parts.append(f'step length/width/first-landing-time limits exceeded by '
                                 f'{v_step:.3f} (m, s)')
                if v_reach > 0.0:
                    parts.append(f'leg reach exceeded by {v_reach:.3f} m')
                reason = 'no candidate within the limits (least-bad plan): ' + '; '.join(parts)
            com0 = (s.com[0] - origin[0], s.com[1] - origin[1])
            plan = build_step_plan(self.problem, z, self.lq, s.time_s, self.n_out, side,
                                   origin, f, count, feasible, reason, com0, s.com_vel)
            if s.swing_pos is not None:
                plan.lift_off_s = s.time_s if s.lift_off_s is None else s.lift_off_s
        plan = to_sole_frames(plan, centre_x_m)
        self.last_plan = plan
        self.trigger.plan_started(plan)
        return plan

    def warm_up(self) -> None:
        """
        Compile and run every path once (both feet, swinging, zero-step).

        So the first real replan is fast; the trigger and last plan are reset afterwards.
        """
        h = 0.5 * self.params['limits.nominal_width_m']
        for vel, contacts in (((0.6, 0.2), (True, True)), ((0.6, -0.2), (True, True)),
                              ((0.3, 0.0), (True, False)), ((0.0, 0.0), (True, True))):
            st = PlannerState(zmp=(0.0, 0.0), com=(0.0, 0.0), com_vel=vel,
                              left_sole=(0.0, h), right_sole=(0.0, -h), time_s=0.0,
                              left_contact=contacts[0], right_contact=contacts[1])
            self.replan(st)
            self.should_replan(st)
        self.reset()

    def reset(self) -> None:
        """Forget the running plan and the trigger's origin: the robot stands again."""
        self.trigger.reset()
        self.last_plan = None
