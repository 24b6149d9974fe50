# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Every parameter of the foot placement optimizer, declared once (ParamSpec).

The library (``FootPlacementPlanner.from_yaml``), the ROS node (which declares ROS
parameters from these same specs) and the CLI all read this list; values come from
``config/planner.yaml``. Units are in the names. Defaults follow the paper (section IV, V:
3 steps, ~175 evaluations in 8 DIRECT iterations, 0.03 m trigger, COM height 0.62 m,
0.3 m links); the robot's foot and hip geometry are assumptions (the paper gives none).
"""
from __future__ import annotations

from footstep_planner.config import MODEL_PARAMS, ParamSpec, resolve
import hrp3l_description as hrp

# Sections this module owns: an unknown name in them is a typo, refused by name.
STRICT_PREFIXES = ('planner.', 'limits.', 'swing.', 'trigger.')

OPTIMIZER_PARAMS = (
    ParamSpec('planner.horizon_samples', 300,
              'samples N of the optimised horizon (paper Table I: N = 300)', min=60, max=2000),
    ParamSpec('planner.output_horizon_s', 5.0,
              'length of the returned plan (s); the optimised horizon is held to it',
              min=0.5, max=30.0),
    ParamSpec('planner.direct_max_evaluations', 175,
              'DIRECT budget: cost evaluations per replan (paper: ~175)', min=7, max=20000),
    ParamSpec('planner.direct_max_iterations', 8,
              'DIRECT budget: iterations per replan (paper: 8)', min=1, max=1000),
    ParamSpec('planner.direct_epsilon', 1e-4,
              "DIRECT's epsilon of potential optimality (Jones 1993)", min=0.0, max=1.0),
    ParamSpec('planner.direct_polish_divisions', 0,
              'divisions of the best rectangle after the iterations, within the evaluation '
              'budget', min=0, max=50),
    ParamSpec('planner.step_duration_s', 0.3,
              'single-support time of the second and third recovery steps (s)',
              min=0.1, max=1.0),
    ParamSpec('planner.first_step_time_min_s', 0.15,
              'earliest landing of the first step after the replan (s)', min=0.02, max=2.0),
    ParamSpec('planner.first_step_time_max_s', 0.5,
              'latest landing of the first step after the replan (s)', min=0.03, max=3.0),
    ParamSpec('planner.first_step_time_min_swinging_s', 0.05,
              'earliest first landing when the stepping foot is already in the air (s)',
              min=0.015, max=2.0),
    ParamSpec('planner.swing_time_min_s', 0.2,
              'an airborne foot lands no earlier than this after its lift-off (s)',
              min=0.0, max=2.0),
    ParamSpec('planner.first_foot_deadband_m', 0.005,
              'lateral DCM offset (m) below which the left foot steps first by convention',
              min=0.0, max=0.2),
    ParamSpec('planner.zero_step_margin_m', 0.03,
              'a zero-step plan needs its ZMP this far inside the support polygon (m)',
              min=0.0, max=0.1),
    ParamSpec('planner.search_margin_fraction', 0.25,
              'fraction of each range the DIRECT box reaches past the limits '
              '(0 = the box equals the limits)', min=0.0, max=1.0),
    ParamSpec('planner.penalty_offset_mps2', 1000.0,
              'cost added to any candidate that violates a limit (m/s^2)', min=1.0, max=1e9),
    ParamSpec('planner.penalty_gain_mps2_per_m', 10000.0,
              'cost added per metre of limit violation (m/s^2/m)', min=0.0, max=1e9),
    ParamSpec('limits.step_length_max_m', 0.4,
              'largest forward/backward distance between a landing foot and the stance foot (m)',
              min=0.05, max=1.0),
    ParamSpec('limits.step_width_max_m', 0.45,
              'largest lateral centre distance between a landing foot and the stance foot (m)',
              min=0.1, max=1.0),
    ParamSpec('limits.min_inner_distance_m', 0.03,
              'smallest gap between the inner sole edges, no leg crossing (m)',
              min=0.0, max=0.3),
    ParamSpec('limits.nominal_width_m', 0.18,
              'lateral centre distance of the feet when standing / closed (m)',
              min=0.05, max=0.6),
    ParamSpec('limits.sole_length_m', hrp.FOOT_LENGTH_M, 'sole length (m)', min=0.05, max=0.5),
    ParamSpec('limits.sole_width_m', hrp.FOOT_WIDTH_M, 'sole width (m)', min=0.03, max=0.3),
    ParamSpec('limits.sole_center_x_m', 0.0,
              "sole rectangle's centre ahead of the sole frame (m; 0: a point-sole pendulum)",
              min=-0.1, max=0.1),
    ParamSpec('limits.thigh_length_m', 0.3, 'thigh link length (m, paper Table II)',
              min=0.05, max=1.0),
    ParamSpec('limits.shank_length_m', 0.3, 'shank link length (m, paper Table II)',
              min=0.05, max=1.0),
    ParamSpec('limits.leg_reach_ratio', 0.95,
              'usable hip-to-ankle distance as a fraction of thigh + shank', min=0.5, max=1.0),
    ParamSpec('limits.hip_below_com_m', 0.1, 'hip joints below the COM (m)',
              min=0.0, max=0.5),
    ParamSpec('limits.hip_offset_y_m', 0.09, 'lateral hip joint offset from the COM (m)',
              min=0.0, max=0.3),
    ParamSpec('limits.ankle_height_m', 0.08, 'ankle joint above the sole (m)',
              min=0.0, max=0.3),
    ParamSpec('swing.step_height_m', 0.05, 'peak swing-foot height of the cycloid (m)',
              min=0.0, max=0.3),
    ParamSpec('trigger.body_shift_m', 0.03,
              'replan when the COM has moved this far from its original position (m, paper V)',
              min=0.001, max=0.5),
    ParamSpec('trigger.plan_tolerance_m', 0.03,
              'while a plan runs, replan when the measured DCM leaves the planned one by this (m)',
              min=0.001, max=0.5),
    ParamSpec('trigger.settle_time_s', 0.5,
              'a plan counts as executed this long after its last landing (s)',
              min=0.0, max=10.0),
)

PLANNER_PARAMS = tuple(MODEL_PARAMS) + OPTIMIZER_PARAMS


def resolve_planner_params(values: dict | None = None) -> dict:
    """
    Validate parameters (defaults filled); ConfigurationError names a bad one.

    Cross-parameter rules are checked too, since each alone cannot see them.
    """
    from footstep_planner.exceptions import ConfigurationError

    p = resolve(PLANNER_PARAMS, values or {}, STRICT_PREFIXES)
    if p['planner.first_step_time_min_s'] >= p['planner.first_step_time_max_s']:
        raise ConfigurationError('planner.first_step_time_min_s: must be below '
                                 'planner.first_step_time_max_s')
    w_min = p['limits.sole_width_m'] + p['limits.min_inner_distance_m']
    if not w_min <= p['limits.nominal_width_m'] <= p['limits.step_width_max_m']:
        raise ConfigurationError(
            'limits.nominal_width_m: must lie between sole_width_m + min_inner_distance_m '
            f'({w_min:.3f}) and limits.step_width_max_m')
    dt = p['dt_s']
    last = p['planner.first_step_time_max_s'] + 2.0 * p['planner.step_duration_s']
    if last / dt + 2 >= p['planner.horizon_samples']:
        raise ConfigurationError(
            'planner.horizon_samples: the horizon must extend past the last landing '
            f'({last:.3f} s = {last / dt:.0f} samples)')
    vertical = p['com_height_m'] - p['limits.hip_below_com_m'] - p['limits.ankle_height_m']
    reach = p['limits.leg_reach_ratio'] * (p['limits.thigh_length_m'] + p['limits.shank_length_m'])
    if vertical <= 0.0 or vertical >= reach:
        raise ConfigurationError(
            f'limits.hip_below_com_m: hip-to-ankle height {vertical:.3f} m must be in '
            f'(0, leg reach {reach:.3f} m)')
    return p
