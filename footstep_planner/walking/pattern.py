# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The walking pattern from the recovery machinery: ZMP, COM (eq. 28, 30), soles, contacts.

``WalkingPatternGenerator.generate(state, steps, stopping)`` builds one pattern over the
preview horizon (``walking.preview_horizon_s``) from the current state (ZMP, COM, COM
velocity, both soles, the swing in flight) and the footsteps to come:

* the reference ZMP at the stance sole during single support, moving linearly from one
  sole to the next during double support; when ``stopping``, from the closing landing
  to the centre of both soles over ``walking.start_shift_s``, then held;
* eq. 30 as the boundary condition: the reference's last sample is held after the
  horizon, and the residual of eq. 30 from the current state is removed by a ZMP shift
  over the first double-support window (``kernels.eq30_shift``), so the COM of eq. 28
  does not diverge; the shift is 0 to rounding when the state is the previous pattern's,
  and grows with a disturbance (a push: what the DIRECT replan is for);
* the COM of eq. 28 (``SingularLQ``'s stable recurrence), the soles' cycloids with yaw.

The result, a ``WalkingPattern``, is sampled by the tick (``sample``) and gives the
whole body a ``types.RecoveryPlan`` (``recovery_plan``). Lengths in m, times in s.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import NamedTuple, Sequence

from footstep_planner.exceptions import InputError
from footstep_planner.lipm.singular_lq import SingularLQ
from footstep_planner.types import RecoveryPlan
from footstep_planner.walking import kernels as kn
from footstep_planner.walking.footsteps import other_side, SolePose, WalkingStep
from footstep_planner.walking.params import resolve_walking_params
import numpy as np


class WalkingState(NamedTuple):
    """
    Where the walk starts a pattern from, at ``time_s`` (s).

    ZMP, COM (x, y) m, COM velocity (x, y) m/s; each sole's pose on the floor, or for a
    foot in the air the pose it lifted off from (the swing in flight is the first step
    of the pattern, its ``t_lift_s`` before ``time_s``).
    """

    time_s: float
    zmp: tuple
    com: tuple
    com_vel: tuple
    left: SolePose
    right: SolePose


class WalkingSample(NamedTuple):
    """
    One instant of a pattern: ZMP, COM (m), COM velocity (m/s), both soles, contacts.

    ``left``/``right`` are (x, y, z m, yaw rad) of the soles, interpolated linearly
    between the pattern's samples; contacts are those of the sample at or before.
    """

    time_s: float
    zmp: tuple
    com: tuple
    com_vel: tuple
    left: tuple
    right: tuple
    left_contact: bool
    right_contact: bool


@dataclass
class WalkingPattern:
    """
    A regenerated walking pattern: ``table`` (n, kernels.N_COLUMNS) at ``t0_s + k dt_s``.

    ``steps`` the footsteps it realises, ``stopping`` whether it ends standing,
    ``eq30_residual_m`` (2,) eq. 30's residual before the shift and ``zmp_shift_m`` (2,)
    the shift that removed it (m, x and y).
    """

    t0_s: float
    dt_s: float
    com_height_m: float
    table: np.ndarray
    steps: tuple
    stopping: bool
    eq30_residual_m: np.ndarray
    zmp_shift_m: np.ndarray

    @property
    def n_samples(self) -> int:
        return int(self.table.shape[0])

    def column(self, *cols: int) -> np.ndarray:
        """Return a contiguous copy of table columns ``cols``, shape (n, len(cols))."""
        return np.ascontiguousarray(self.table[:, list(cols)])

    def sample(self, time_s: float) -> WalkingSample:
        """
        Return the pattern at ``time_s`` (s), held before its start and after its end.

        Linear interpolation between samples: a 1 ms tick between the 5 ms samples.

        Args:
            time_s: the time (s, the pattern's clock).

        Returns:
            The WalkingSample (m, m/s, rad; contacts of the sample at or before).

        """
        f = (time_s - self.t0_s) / self.dt_s
        last = self.table.shape[0] - 1
        i = min(max(int(math.floor(f)), 0), last - 1)
        w = min(max(f - i, 0.0), 1.0)
        a = self.table[i]
        row = (a + w * (self.table[i + 1] - a)).tolist()
        contacts = a if w < 1.0 else self.table[i + 1]
        return WalkingSample(time_s, (row[kn.ZX], row[kn.ZY]), (row[kn.CX], row[kn.CY]),
                             (row[kn.VX], row[kn.VY]), tuple(row[kn.LX:kn.LYAW + 1]),
                             tuple(row[kn.RX:kn.RYAW + 1]), bool(contacts[kn.LC] > 0.5),
                             bool(contacts[kn.RC] > 0.5))

    def state_at(self, k: int) -> WalkingState:
        """
        Return the pattern's own state at sample ``k``, to regenerate from.

        The soles are the floor poses of the steps landed by then (a foot in the air:
        where it lifted off).

        Args:
            k: the sample index, 0 .. n_samples - 1.

        Returns:
            The WalkingState at ``t0_s + k dt_s`` (s, m, m/s, rad).

        """
        row = self.table[k].tolist()
        t = self.t0_s + k * self.dt_s
        feet = {'left': SolePose(row[kn.LX], row[kn.LY], row[kn.LYAW]),
                'right': SolePose(row[kn.RX], row[kn.RY], row[kn.RYAW])}
        for st in self.steps:
            if st.t_lift_s < t < st.t_land_s:
                feet[st.side] = self._lift_pose(st)
        return WalkingState(t, (row[kn.ZX], row[kn.ZY]), (row[kn.CX], row[kn.CY]),
                            (row[kn.VX], row[kn.VY]), feet['left'], feet['right'])

    def _lift_pose(self, step: WalkingStep) -> SolePose:
        k = min(max(int(round((step.t_lift_s - self.t0_s) / self.dt_s)), 0),
                self.n_samples - 1)
        c0 = kn.LX if step.side == 'left' else kn.RX
        r = self.table[k]
        return SolePose(float(r[c0]), float(r[c0 + 1]), float(r[c0 + 3]))

    def yaws_rad(self) -> tuple:
        """
        Return the left sole's, the right sole's and the waist's yaw (n,) each, rad.

        The waist's is the soles' mean (they differ by at most ``max_yaw_per_step_rad``
        and are unwrapped, so the mean is the bisector): what the whole body's waist
        rotation ``Rz`` follows until a planned body yaw replaces it (design note).
        """
        left = self.table[:, kn.LYAW].copy()
        right = self.table[:, kn.RYAW].copy()
        return left, right, 0.5 * (left + right)

    def recovery_plan(self) -> RecoveryPlan:
        """
        Return the pattern as a ``types.RecoveryPlan`` for the whole body and streaming.

        Soles (n, 3) m with their yaw and the waist's (``yaws_rad``, rad) for the whole
        body's rotations, footsteps as ``types.Footstep``; cost 0, feasible, ``params`` =
        the eq. 30 shift (m).
        """
        left_yaw, right_yaw, body_yaw = self.yaws_rad()
        return RecoveryPlan(
            t0_s=self.t0_s, dt_s=self.dt_s, com_height_m=self.com_height_m,
            footsteps=tuple(s.footstep() for s in self.steps),
            zmp_ref=self.column(kn.ZX, kn.ZY), com=self.column(kn.CX, kn.CY),
            com_vel=self.column(kn.VX, kn.VY), left_sole=self.column(kn.LX, kn.LY, kn.LZ),
            right_sole=self.column(kn.RX, kn.RY, kn.RZ),
            left_contact=self.table[:, kn.LC] > 0.5, right_contact=self.table[:, kn.RC] > 0.5,
            cost=0.0, evaluations=0, feasible=True,
            reason='walking' + (' (stopping)' if self.stopping else ''),
            params=self.zmp_shift_m.copy(), left_yaw_rad=left_yaw, right_yaw_rad=right_yaw,
            body_yaw_rad=body_yaw)


class WalkingPatternGenerator:
    """
    Walking patterns over the preview horizon (module docstring), one at a time.

    Not thread-safe: regenerations share work arrays.

    Args:
        params: flat ``{dotted name: value}`` (``WALKING_PARAMS``; other sections ignored).

    Raises:
        ConfigurationError: a bad parameter, named.

    """

    def __init__(self, params: dict | None = None):
        self.params = p = resolve_walking_params(params)
        self.lq = SingularLQ(dt_s=p['dt_s'], com_height_m=p['com_height_m'],
                             gravity_mps2=p['gravity_mps2'], discretization=p['discretization'])
        self.dt_s = p['dt_s']
        self.n = int(math.ceil(p['walking.preview_horizon_s'] / self.dt_s - 1e-9)) + 1
        self.period_s = p['walking.step_duration_s']
        self.double_support_s = p['walking.double_support_s']
        self.swing_s = self.period_s - self.double_support_s
        self.shift_s = p['walking.start_shift_s']
        self.buffers = kn.new_buffers(self.n)
        self._eq30 = np.zeros((2, 2))

    @property
    def horizon_s(self) -> float:
        return (self.n - 1) * self.dt_s

    def _k(self, t_rel_s: float) -> int:
        return int(round(t_rel_s / self.dt_s))

    def _knots_and_swings(self, state: WalkingState, steps: Sequence[WalkingStep],
                          stopping: bool):
        """Return the ZMP knots, the swing table and the soles after the steps."""
        t0 = state.time_s
        feet = {'left': SolePose(*state.left), 'right': SolePose(*state.right)}
        knots = [] if steps and steps[0].t_lift_s <= t0 else [(0.0, *state.zmp[:2])]
        rows = []
        for st in steps:
            stance = feet[other_side(st.side)]
            knots += [(st.t_lift_s - t0, stance.x, stance.y),
                      (st.t_land_s - t0, stance.x, stance.y)]
            start = feet[st.side]
            rows.append((0 if st.side == 'left' else 1, self._k(st.t_lift_s - t0),
                         self._k(st.t_land_s - t0), *start, st.x, st.y, st.yaw_rad))
            feet[st.side] = st.pose
        if stopping:
            t_end = (steps[-1].t_land_s - t0 if steps else 0.0) + self.shift_s
            knots.append((t_end, 0.5 * (feet['left'].x + feet['right'].x),
                          0.5 * (feet['left'].y + feet['right'].y)))
        k = np.array(knots, dtype=np.float64).reshape(-1, 3)
        zk = kn.ZmpKnots(np.ascontiguousarray(k[:, 0]), np.ascontiguousarray(k[:, 1]),
                         np.ascontiguousarray(k[:, 2]))
        s = np.array(rows, dtype=np.float64).reshape(-1, 9)
        ints = s[:, :3].astype(np.int64)
        cols = [np.ascontiguousarray(s[:, c]) for c in range(3, 9)]
        return zk, kn.SwingTable(ints[:, 0].copy(), ints[:, 1].copy(), ints[:, 2].copy(),
                                 *cols)

    def _shift_window(self, state: WalkingState, steps, stopping: bool) -> tuple:
        """
        Return the eq. 30 shift's window (samples): the double support that needs least.

        Of the double-support windows from sample 1 on (one step period from sample 1 when
        there is none), the one with the largest weight ``W`` of ``kernels.eq30_shift``,
        so the smallest shift removes the residual: the current double support unless
        little of it is left. Double support ends at a lift-off, so a regeneration inside
        it continues the previous shifted reference, a straight line to the lift-off,
        exactly.
        """
        t0 = state.time_s
        windows = []
        if not steps or steps[0].t_lift_s > t0:
            windows.append((0, self._k(steps[0].t_lift_s - t0) if steps else
                            self._k(self.shift_s)))
        for a, b in zip(steps, steps[1:]):
            windows.append((self._k(a.t_land_s - t0), self._k(b.t_lift_s - t0)))
        if stopping and steps:
            k_last = self._k(steps[-1].t_land_s - t0)
            windows.append((k_last, k_last + self._k(self.shift_s)))
        best, best_w = (1, min(self.n, 1 + max(self._k(self.period_s), 2))), 0.0
        for a, b in windows:
            a, b = max(a, 1), min(b, self.n)
            if b - a >= 2:
                w = self._shift_weight(a, b)
                if w > best_w:
                    best, best_w = (a, b), w
        return best

    def _shift_weight(self, a: int, b: int) -> float:
        """Return ``W`` of ``kernels.eq30_shift`` for the window a..b (closed form)."""
        rho, span = self.lq.rho, b - a
        return rho ** a - rho ** (a + 1) * (1.0 - rho ** span) / ((1.0 - rho) * span)

    def generate(self, state: WalkingState, steps: Sequence[WalkingStep],
                 stopping: bool = False) -> WalkingPattern:
        """
        Return the pattern from ``state`` realising ``steps`` (module docstring).

        Args:
            state: the current state (s, m, m/s, m and rad).
            steps: the footsteps to come in time order, the first possibly in flight;
                they should cover the horizon unless ``stopping``.
            stopping: the steps end with the closing step; the ZMP then goes to the
                centre of the soles and stays.

        Returns:
            The WalkingPattern over ``walking.preview_horizon_s``.

        Raises:
            InputError: a non-finite state, or steps out of time order.

        """
        self._check(state, steps)
        knots, swings = self._knots_and_swings(state, steps, stopping)
        k_from, k_to = self._shift_window(state, steps, stopping)
        lq = self.lq
        grid = kn.PatternGrid(
            self.n, self.dt_s, float(state.zmp[0]), float(state.zmp[1]), float(state.com[0]),
            float(state.com[1]), float(state.com_vel[0]), float(state.com_vel[1]),
            tuple(map(float, state.left)), tuple(map(float, state.right)),
            self.params['walking.swing_height_m'], lq.omega, lq.lam, lq.mu, lq.residual_tol_m,
            k_from, k_to, self.params['walking.swing_vertical_share'])
        table = np.empty((self.n, kn.N_COLUMNS))
        kn.fill_pattern(knots, swings, grid, table, self.buffers, self._eq30)
        return WalkingPattern(state.time_s, self.dt_s, lq.com_height_m, table, tuple(steps),
                              bool(stopping), self._eq30[:, 0].copy(), self._eq30[:, 1].copy())

    @staticmethod
    def _check(state: WalkingState, steps: Sequence[WalkingStep]) -> None:
        values = (state.time_s, *state.zmp[:2], *state.com[:2], *state.com_vel[:2],
                  *state.left, *state.right)
        if not all(math.isfinite(float(v)) for v in values):
            raise InputError(f'WalkingState is not finite: {state}')
        t_prev = -math.inf
        for st in steps:
            if not (t_prev <= st.t_lift_s < st.t_land_s):
                raise InputError(f'steps out of time order at {st}')
            t_prev = st.t_land_s
