# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Nominal walking footsteps: from a velocity command or a goal list, within the limits.

Poses are sole poses in the world frame (REP-103: x forward, y left, yaw about z, rad).
A step's limits are checked in the stance sole's frame, the ones the recovery steps obey
(optimizer/params.py ``limits.*``): forward/backward distance <= ``step_length_max_m``,
lateral centre distance <= ``step_width_max_m``, no crossing (the landing sole's inner
corners stay ``min_inner_distance_m`` outside the stance sole's inner edge, whatever the
landing yaw), leg reach at mid double support, and the heading change per step <=
``walking.max_yaw_per_step_rad``.

Velocity command (vx, vy m/s, yaw rate rad/s): every step moves a walking frame, centred
half the nominal width beside the stance sole, by ``(vx T, m, yaw_rate T)`` (T the step
period, clipped per step); the swing sole lands half the nominal width beside the moved
frame. A lateral command opens only the foot on its side (``m = 2 vy T``), the other
closes, so the feet never cross. Turning in place the frame's centre stays put, and the
footstep yaws add ``yaw_rate T`` per step: they integrate to the commanded heading.

Start: the first swing foot is the one on the side of the lateral command (else of the
turn; left by convention, as ``optimizer.steps.first_foot``). Stop: a closing step puts
the last swing foot beside the last stance sole at the nominal width.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import NamedTuple, Sequence

from footstep_planner.exceptions import InputError
from footstep_planner.types import Footstep

SIDES = ('left', 'right')
_SIGN = {'left': 1.0, 'right': -1.0}


@dataclass(frozen=True)
class WalkingStep:
    """
    One walking landing: side, sole pose and timing.

    ``side`` 'left'/'right', sole position ``x``, ``y`` (m, world), landing time
    ``t_land_s`` (s), heading ``yaw_rad`` (rad about z) and lift-off time ``t_lift_s`` (s).
    The first four fields are ``types.Footstep``'s, in its order (the merge adds
    ``yaw_rad: float = 0.0`` to Footstep; see doc/design/walking.md).
    """

    side: str
    x: float
    y: float
    t_land_s: float
    yaw_rad: float = 0.0
    t_lift_s: float = 0.0

    @property
    def pose(self) -> 'SolePose':
        return SolePose(self.x, self.y, self.yaw_rad)

    def footstep(self) -> Footstep:
        """Return the ``types.Footstep`` of this landing, its yaw included."""
        return Footstep(self.side, self.x, self.y, self.t_land_s, self.yaw_rad)


class SolePose(NamedTuple):
    """A sole's pose on the floor: position x, y (m) and yaw (rad), world frame."""

    x: float
    y: float
    yaw: float


class VelocityCommand(NamedTuple):
    """What ``cmd_vel`` asks: forward vx (m/s), lateral vy (m/s), yaw rate (rad/s)."""

    vx_mps: float = 0.0
    vy_mps: float = 0.0
    yaw_rate_radps: float = 0.0


class StepLimits(NamedTuple):
    """The per-step limits (m, rad) in the stance sole's frame; see the module docstring."""

    length_max_m: float
    width_max_m: float
    nominal_width_m: float
    inner_gap_m: float
    sole_half_length_m: float
    sole_half_width_m: float
    reach_horizontal_m: float
    hip_offset_y_m: float
    forward_max_m: float
    lateral_max_m: float
    yaw_max_rad: float


def step_limits(params: dict) -> StepLimits:
    """Return the StepLimits of resolved walking parameters (``resolve_walking_params``)."""
    p = params
    reach = p['limits.leg_reach_ratio'] * (p['limits.thigh_length_m']
                                           + p['limits.shank_length_m'])
    vertical = p['com_height_m'] - p['limits.hip_below_com_m'] - p['limits.ankle_height_m']
    horizontal = math.sqrt(max(reach * reach - vertical * vertical, 0.0))
    return StepLimits(p['limits.step_length_max_m'], p['limits.step_width_max_m'],
                      p['limits.nominal_width_m'], p['limits.min_inner_distance_m'],
                      0.5 * p['limits.sole_length_m'], 0.5 * p['limits.sole_width_m'],
                      horizontal, p['limits.hip_offset_y_m'],
                      min(p['walking.max_step_forward_m'], p['limits.step_length_max_m']),
                      p['walking.max_step_lateral_m'], p['walking.max_yaw_per_step_rad'])


def wrap_angle(angle_rad: float) -> float:
    """Return the angle (rad) wrapped into [-pi, pi)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


def other_side(side: str) -> str:
    return 'right' if side == 'left' else 'left'


def compose(pose: SolePose, dx: float, dy: float, dyaw: float) -> SolePose:
    """Return ``pose`` moved by (dx, dy) m in its own frame and turned by dyaw (rad)."""
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    return SolePose(pose.x + c * dx - s * dy, pose.y + s * dx + c * dy, pose.yaw + dyaw)


def relative(stance: SolePose, pose: SolePose) -> tuple:
    """Return ``pose`` in ``stance``'s frame: (dx m, dy m, dyaw rad wrapped)."""
    c, s = math.cos(stance.yaw), math.sin(stance.yaw)
    ex, ey = pose.x - stance.x, pose.y - stance.y
    return c * ex + s * ey, -s * ex + c * ey, wrap_angle(pose.yaw - stance.yaw)


def _clip(value: float, low: float, high: float) -> float:
    return min(max(value, low), high)


def min_width_m(dyaw_rad: float, lim: StepLimits) -> float:
    """
    Return the smallest lateral centre distance (m) without crossing at relative yaw dyaw.

    The landing sole's innermost corner, ``hl |sin dyaw| + hw cos dyaw`` inside its
    centre, stays the inner gap outside the stance sole's inner edge.
    """
    turned = (lim.sole_half_length_m * abs(math.sin(dyaw_rad))
              + lim.sole_half_width_m * math.cos(dyaw_rad))
    return lim.sole_half_width_m + lim.inner_gap_m + turned


def clip_landing(stance: SolePose, side: str, landing: SolePose, lim: StepLimits) -> SolePose:
    """
    Return ``landing`` of the ``side`` sole clipped to the step limits around ``stance``.

    In the stance frame: the yaw change to +-``yaw_max_rad``, the forward distance to
    +-``length_max_m``, the lateral centre distance (towards ``side``) to
    [``min_width_m``, ``width_max_m``], then the forward distance so that the landing
    ankle is within the leg's horizontal reach of its hip at mid double support (COM at
    the feet's midpoint, hip ``hip_offset_y_m`` beside it).

    Args:
        stance: the stance sole's pose (m, rad).
        side: the landing foot, 'left' or 'right'.
        landing: the wanted landing pose (m, rad).
        lim: the step limits.

    Returns:
        The landing pose within the limits (m, rad); ``landing`` (to rounding) when it is.

    Raises:
        InputError: an unknown side or a non-finite pose.

    """
    if side not in _SIGN:
        raise InputError(f'side must be left or right, got {side!r}')
    if not all(math.isfinite(v) for v in (*stance, *landing)):
        raise InputError(f'non-finite pose: stance {stance}, landing {landing}')
    sgn = _SIGN[side]
    dx, dy, dyaw = relative(stance, landing)
    dyaw = _clip(dyaw, -lim.yaw_max_rad, lim.yaw_max_rad)
    dx = _clip(dx, -lim.length_max_m, lim.length_max_m)
    lateral = _clip(sgn * dy, min_width_m(dyaw, lim), lim.width_max_m)
    hip_y = 0.5 * lateral - lim.hip_offset_y_m
    dx_reach = 2.0 * math.sqrt(max(lim.reach_horizontal_m ** 2 - hip_y * hip_y, 0.0))
    dx = _clip(dx, -dx_reach, dx_reach)
    return compose(stance, dx, sgn * lateral, dyaw)


def first_side(cmd: VelocityCommand, deadband: float = 1e-6) -> str:
    """Return the foot that starts: towards the lateral command, else the turn, else left."""
    for value in (cmd.vy_mps, cmd.yaw_rate_radps):
        if value > deadband:
            return 'left'
        if value < -deadband:
            return 'right'
    return 'left'


def velocity_landing(stance: SolePose, side: str, cmd: VelocityCommand, period_s: float,
                     lim: StepLimits) -> SolePose:
    """
    Return the next landing of the ``side`` sole for ``cmd`` (see the module docstring).

    Args:
        stance: the stance sole's pose (m, rad).
        side: the swing foot, 'left' or 'right'.
        cmd: the velocity command (m/s, rad/s).
        period_s: the step period T, landing to landing (s).
        lim: the step limits.

    Returns:
        The clipped landing pose (m, rad).

    """
    sgn = _SIGN[side]
    half = 0.5 * lim.nominal_width_m
    centre = compose(stance, 0.0, sgn * half, 0.0)
    dx = _clip(cmd.vx_mps * period_s, -lim.forward_max_m, lim.forward_max_m)
    lateral = 2.0 * cmd.vy_mps * period_s if sgn * cmd.vy_mps > 0.0 else 0.0
    lateral = _clip(lateral, -lim.lateral_max_m, lim.lateral_max_m)
    dyaw = _clip(cmd.yaw_rate_radps * period_s, -lim.yaw_max_rad, lim.yaw_max_rad)
    moved = compose(centre, dx, lateral, dyaw)
    return clip_landing(stance, side, compose(moved, 0.0, sgn * half, 0.0), lim)


def closing_landing(stance: SolePose, side: str, lim: StepLimits) -> SolePose:
    """Return the stop step: the ``side`` sole beside ``stance`` at the nominal width."""
    target = compose(stance, 0.0, _SIGN[side] * lim.nominal_width_m, 0.0)
    return clip_landing(stance, side, target, lim)


def velocity_poses(feet: dict, side: str, cmd: VelocityCommand, count: int,
                   period_s: float, lim: StepLimits) -> list:
    """
    Return ``count`` nominal landings ``[(side, SolePose)]`` for ``cmd``, alternating.

    ``feet`` maps 'left'/'right' to the soles' current poses; ``side`` steps first.
    """
    feet = dict(feet)
    out = []
    for _ in range(int(count)):
        pose = velocity_landing(feet[other_side(side)], side, cmd, period_s, lim)
        out.append((side, pose))
        feet[side] = pose
        side = other_side(side)
    return out


def _reached(a: SolePose, b: SolePose, tol_m: float = 1e-4, tol_rad: float = 1e-4) -> bool:
    return (math.hypot(a.x - b.x, a.y - b.y) <= tol_m
            and abs(wrap_angle(a.yaw - b.yaw)) <= tol_rad)


def goal_poses(feet: dict, goals: Sequence, lim: StepLimits, max_steps: int = 64) -> list:
    """
    Return the landings ``[(side, SolePose)]`` that walk a goal list, closing at the end.

    Each goal ``(side, SolePose)`` is stepped to, clipped to the limits around the other
    sole; a goal out of reach is approached again after the other foot has followed
    (closing beside the clipped landing), and a goal for the foot that just stepped first
    lets the other foot follow. A closing step ends the list unless the feet are
    already closed.

    Args:
        feet: 'left'/'right' -> the soles' current poses (m, rad).
        goals: the goal sole poses in order, as ``(side, SolePose)``.
        lim: the step limits.
        max_steps: the most landings returned (the closing one included).

    Returns:
        The landings in order.

    Raises:
        InputError: an unknown side in the goal list.

    """
    feet = dict(feet)
    out: list = []
    last = None

    def land(side, target):
        pose = clip_landing(feet[other_side(side)], side, target, lim)
        out.append((side, pose))
        feet[side] = pose
        return pose

    budget = max_steps - 1   # one landing kept for the closing step
    for side, target in goals:
        if side not in _SIGN:
            raise InputError(f'goal side must be left or right, got {side!r}')
        target = SolePose(*map(float, target))
        while len(out) < budget:
            if last == side:
                follower = other_side(side)
                land(follower, closing_landing(feet[side], follower, lim))
                last = follower
                if len(out) >= budget:
                    break
            last = side
            if _reached(land(side, target), target):
                break
    if last is not None:
        closer = other_side(last)
        close = closing_landing(feet[last], closer, lim)
        if not _reached(feet[closer], close):
            out.append((closer, close))
    return out


def schedule(poses: Sequence, t_first_lift_s: float, swing_s: float,
             period_s: float) -> tuple:
    """
    Return the WalkingSteps of ``[(side, SolePose)]``: one lift-off every period.

    Step i lifts at ``t_first_lift_s + i period_s`` and lands ``swing_s`` later (s).

    Args:
        poses: the landings in order, ``(side, SolePose)`` (m, rad).
        t_first_lift_s: the first lift-off (s).
        swing_s: single-support time (s).
        period_s: lift-off to lift-off (s).

    Returns:
        The WalkingSteps, a tuple.

    """
    out = []
    for i, (side, pose) in enumerate(poses):
        t_lift = t_first_lift_s + i * period_s
        out.append(WalkingStep(side, float(pose.x), float(pose.y), t_lift + swing_s,
                               float(pose.yaw), t_lift))
    return tuple(out)
