# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Parameters of the planner node's tick (``node.*``), and every spec the node declares."""
from __future__ import annotations

from footstep_planner.config import ParamSpec

RUNTIME_PARAMS = (
    ParamSpec('node.tick_period_s', 0.001, 'control period of the tick (s)',
              min=0.0002, max=0.02),
    ParamSpec('node.input_timeout_s', 0.05,
              'an input not received for this long stops replanning with an error (s)',
              min=0.002, max=5.0),
    ParamSpec('node.clock_offset_s', 0.0,
              "the robot's clock minus the planner's (s): stamps and plans are on the "
              "robot's clock", min=-1.0e9, max=1.0e9),
    ParamSpec('node.max_input_age_s', 0.25,
              'a COM sample stamped longer ago than this is not planned from (s)',
              min=0.005, max=5.0),
    ParamSpec('node.output_delay_s', 0.01,
              'publication-to-execution delay of a trajectory until echoes measure it (s)',
              min=0.0, max=1.0),
    ParamSpec('node.probe_period_s', 0.1,
              'an output probe goes to the bridge this often from start-up on, so the '
              'output delay is measured before the first plan (s; 0: no probes)',
              min=0.0, max=10.0),
    ParamSpec('node.output_delay_window', 50,
              'measured output delays (probes and trajectory echoes, newest) the estimate '
              'is taken over', min=1, max=1000),
    ParamSpec('node.output_delay_percentile', 75.0,
              'the output delay planned with is this percentile of its window (%)',
              min=0.0, max=100.0),
    ParamSpec('node.command_margin_s', 0.005,
              'margin added to the output delay when dating a new plan (s)',
              min=0.0, max=0.5),
    ParamSpec('node.retry_first_step_time_min_s', 0.25,
              "with a new plan's first window infeasible and nothing running, plan again "
              "with the first landing no earlier than this, down to the first plan's own, "
              'and send the first feasible window (s; 0: no retry)',
              min=0.0, max=2.0),
    ParamSpec('node.continue_swing', False,
              "a replan while the running plan has a foot in the air continues that foot's "
              'swing from its commanded position and velocity instead of restarting it'),
    ParamSpec('node.echo_wait_s', 0.1,
              'after a new plan acts, wait this long for its echo before judging (s)',
              min=0.0, max=1.0),
    ParamSpec('node.pair_wait_s', 0.005,
              'a COM sample waits at most this long (s, from its arrival) for the ZMP and '
              'force samples of its stamp before it is judged with older ones',
              min=0.0, max=0.05),
    ParamSpec('node.frame_id', 'odom', 'fixed frame of inputs and plans (REP-105)'),
    ParamSpec('node.window_period_s', 0.1,
              'a new overlapping window of the 5 s trajectory is sent this often (s)',
              min=0.01, max=1.0),
    ParamSpec('node.window_lead_s', 0.5,
              'each streamed window reaches this far ahead of its start, at least two '
              'window periods, so a stalled planner leaves the robot trajectory (s)',
              min=0.02, max=5.0),
    ParamSpec('node.work_budget_s', 0.0005,
              'time a non-trigger tick may spend on the rest of the whole body (s)',
              min=0.00005, max=0.01),
    ParamSpec('node.deterministic_work', False,
              'count the deferred whole-body work in pieces per tick, not seconds, so the '
              'same inputs publish the same outputs in the same ticks (bag replay)'),
    ParamSpec('node.work_pieces_per_tick', 1,
              'with deterministic_work: whole-body pieces done per tick (pieces)',
              min=1, max=1000),
    ParamSpec('node.path_stride', 4, 'plan samples per pose in the planned paths',
              min=1, max=100),
    ParamSpec('node.contact_force_n', 60.0,
              'vertical force (N) above which a foot counts as in contact', min=1.0, max=2000.0),
    ParamSpec('node.diagnostics_period_s', 1.0, 'period of /diagnostics (s)',
              min=0.1, max=10.0),
    ParamSpec('node.stats_window_ticks', 2000, 'ticks kept for the p50/p99/max statistics',
              min=100, max=100000),
    ParamSpec('node.cmd_vel_timeout_s', 0.5,
              'a walk started by cmd_vel stops when no Twist has come for this long (s)',
              min=0.05, max=60.0),
)


def all_param_specs() -> tuple:
    """
    Every parameter the planner node declares: model, optimizer, whole body, walking, node.

    Walking adds only its own ``walking.*``: the kinematic ``limits.*`` and the model it
    reads are the planner's (one file sets recovery and walking alike).
    """
    from footstep_planner.optimizer.params import PLANNER_PARAMS
    from footstep_planner.walking.params import WALKING_OWN_PARAMS
    from footstep_planner.whole_body.generator import WHOLE_BODY_PARAMS
    return (tuple(PLANNER_PARAMS) + tuple(WHOLE_BODY_PARAMS) + tuple(WALKING_OWN_PARAMS)
            + RUNTIME_PARAMS)
