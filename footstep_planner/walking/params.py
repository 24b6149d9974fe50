# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Every parameter of the walking pattern, declared once (ParamSpec), and their resolution.

The walking section (``walking.*``) holds what only walking needs: the step timing, the
per-step limits of the velocity command, the swing height and the preview horizon of the
singular-LQ pattern (paper eq. 28, 30). The kinematic limits that walking shares with
the recovery steps (step length and width, no crossing, reach, the nominal width, the
sole size) are the planner's ``limits.*`` (optimizer/params.py), so one file sets both.
"""
from __future__ import annotations

from footstep_planner.config import MODEL_PARAMS, ParamSpec, resolve
from footstep_planner.exceptions import ConfigurationError
from footstep_planner.optimizer.params import OPTIMIZER_PARAMS

# The section this module owns: an unknown name in it is a typo, refused by name.
STRICT_PREFIXES = ('walking.',)

WALKING_OWN_PARAMS = (
    ParamSpec('walking.step_duration_s', 0.8,
              'time from one landing to the next, double support included (s)',
              min=0.2, max=3.0),
    ParamSpec('walking.double_support_s', 0.2,
              'double-support time between a landing and the next lift-off (s)',
              min=0.0, max=1.5),
    ParamSpec('walking.start_shift_s', 0.8,
              'double support before the first lift-off and after the closing landing (s)',
              min=0.1, max=3.0),
    ParamSpec('walking.max_step_forward_m', 0.25,
              'largest forward or backward body advance per step from the command (m)',
              min=0.0, max=1.0),
    ParamSpec('walking.max_step_lateral_m', 0.12,
              'largest lateral opening beyond the nominal width per step (m)',
              min=0.0, max=0.5),
    ParamSpec('walking.max_yaw_per_step_rad', 0.3,
              'largest change of heading per step (rad)', min=0.0, max=1.0),
    ParamSpec('walking.swing_height_m', 0.04, 'peak swing-foot height of the walking cycloid (m)',
              min=0.0, max=0.3),
    ParamSpec('walking.swing_vertical_share', 0.15,
              'share of the swing at each end in which the sole moves only vertically (ratio)',
              min=0.0, max=0.3),
    ParamSpec('walking.preview_horizon_s', 3.0,
              'length of the regenerated pattern, the preview of eq. 28 and 30 (s)',
              min=0.5, max=10.0),
    ParamSpec('walking.max_goal_steps', 64,
              'most steps taken to walk a footstep goal list (count)', min=1, max=10000),
    ParamSpec('walking.recovery_steps', True,
              'a push in a walking double support is recovered by steps, no zero-step plan'),
)

#: the parameters a walking pattern reads: the model, the planner's limits, walking.*
WALKING_PARAMS = tuple(MODEL_PARAMS) + tuple(
    s for s in OPTIMIZER_PARAMS if s.name.startswith('limits.')) + WALKING_OWN_PARAMS


def resolve_walking_params(values: dict | None = None) -> dict:
    """
    Validate walking parameters (defaults filled) with their cross-parameter rules.

    Names of other sections (``planner.*``, ``whole_body.*``) are ignored, so a node's
    whole parameter set can be passed.

    Args:
        values: flat ``{dotted name: value}``.

    Returns:
        ``{name: value}`` for every spec of ``WALKING_PARAMS``.

    Raises:
        ConfigurationError: a bad value or an unknown ``walking.*`` name, named.

    """
    p = resolve(WALKING_PARAMS, values or {}, STRICT_PREFIXES)
    if p['walking.double_support_s'] >= p['walking.step_duration_s']:
        raise ConfigurationError('walking.double_support_s: must be below '
                                 'walking.step_duration_s (the swing needs time)')
    dt = p['dt_s']
    if (p['walking.step_duration_s'] - p['walking.double_support_s']) / dt < 4.0:
        raise ConfigurationError('walking.step_duration_s: the swing must last >= 4 samples')
    w_min = p['limits.sole_width_m'] + p['limits.min_inner_distance_m']
    if not w_min <= p['limits.nominal_width_m'] <= p['limits.step_width_max_m']:
        raise ConfigurationError(
            'limits.nominal_width_m: must lie between sole_width_m + min_inner_distance_m '
            f'({w_min:.3f}) and limits.step_width_max_m')
    if p['walking.preview_horizon_s'] < 2.0 * p['walking.step_duration_s']:
        raise ConfigurationError('walking.preview_horizon_s: must cover two steps '
                                 '(2 x walking.step_duration_s)')
    return p
