# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``footstep-planner demo --walk``: walk forward on ``cmd_vel``, get pushed, recover, walk on.

The same processes as the standing demo (the bridge with the mock driver, the planner, the
demo's operator, the recorder) on a private ROS domain; the bridge reports its driver
status at 10 Hz (``diagnostics_period_s``) so every landing is seen. The operator streams
``cmd_vel`` at 20 Hz from the recording's start, delivers the pushes (``--push``, times
after the recording starts), keeps walking until the walk has gone on for
``--walk-steps-after`` landings after the recovery, sends a zero Twist, and records until
the robot stands at rest. The summary is the standing demo's (``demo.summary``) with the
walking figures and verdict of ``walk_report`` in place of the standing judge.
"""
from __future__ import annotations

import math
from pathlib import Path
import time

from footstep_planner.demo.session import (keep_previous, progress, RECORDED_TOPICS,
                                           ros_env, with_nodes)

#: the walking demo's bridge: driver status at 10 Hz, so each landing is seen standing
BRIDGE_ARGS = ('-p', 'diagnostics_period_s:=0.1')
#: how long the walk may take to go on for the asked steps after the last push (s)
RESUME_TIMEOUT_S = 30.0
#: how long the robot may take to stand after the stop (s), and the rest recorded then
STAND_TIMEOUT_S = 15.0
REST_RECORD_S = 1.5
STEP_WAIT_SPIN_S = 0.1
#: a walk still on this long after the push (planner reports at 1 Hz) was not broken off (s)
UNBROKEN_S = 2.5


def _landings_after(op, t_s: float) -> int:
    return sum(1 for t, _side in op.landings if t > t_s)


def _walk_on(op, t_last_push_s: float, steps_after: int) -> float:
    """
    Spin until the walk resumed after the push and landed ``steps_after`` steps since.

    Returns:
        When the walk resumed (epoch s), or NaN if it did not within ``RESUME_TIMEOUT_S``
        (or the robot fell).

    """
    end = time.time() + RESUME_TIMEOUT_S
    broke, resumed_s = False, math.nan
    while time.time() < end and not op.fallen():
        op.spin_for(STEP_WAIT_SPIN_S)
        stamp, walking = op.walking_state
        if stamp is None or stamp <= t_last_push_s:
            continue
        if not walking:
            broke, resumed_s = True, math.nan
        elif broke and math.isnan(resumed_s):
            resumed_s = stamp
        elif not broke and time.time() > t_last_push_s + UNBROKEN_S:
            resumed_s = t_last_push_s   # the push did not end the walk
        if not math.isnan(resumed_s) and _landings_after(op, resumed_s) >= steps_after:
            return resumed_s
    return resumed_s


def _walk_push_stop(op, args, pushes) -> dict | None:
    """Walk, push, walk on, stop and rest (the run's body); return the run's timing."""
    from footstep_planner.demo.operator_node import deliver
    op.spin_for(0.2)
    t_zero = time.time()
    op.walk((args.walk_speed_mps, 0.0, 0.0))
    progress(f'walking at {args.walk_speed_mps} m/s on cmd_vel')
    sent: list = []
    for push in pushes:
        done = deliver(op, push, t_zero + push.time_s,
                       sent[-1]['t_s'] if sent else t_zero, progress)
        if done is None:
            op.stop_walking()
            return None
        sent.append(done)
    resumed_s = _walk_on(op, sent[-1]['t_s'], args.walk_steps_after)
    progress('walk resumed; ' if not math.isnan(resumed_s) else 'walk did NOT resume; ')
    op.stop_walking()
    t_stop = time.time()
    progress('stopping (zero Twist)')
    if not op.wait_standing(STAND_TIMEOUT_S):
        progress(f'not standing at rest {STAND_TIMEOUT_S} s after the stop')
    op.spin_for(REST_RECORD_S)
    return {'t_zero_s': t_zero, 't_push_s': sent[0]['t_s'], 'pushes': sent,
            't_stop_s': t_stop, 'command': [args.walk_speed_mps, 0.0, 0.0]}


def run_walk_once(args, out: Path, pushes: list, domain: int) -> dict:
    """
    Run the walking demo once into ``out``.

    Returns:
        The summary (:func:`summarize_walk`) plus ``exit_codes`` and ``ros_domain``;
        ``{'recovered': False, 'error': ...}`` plus those if the run did not finish.

    """
    from footstep_planner.demo.operator_node import operate
    out.mkdir(parents=True, exist_ok=True)
    bag = out / 'walk_push'
    kept = keep_previous(bag)
    if kept is not None:
        progress(f'kept the previous recording as {kept}')
    env = ros_env(domain)
    duration = pushes[0].duration_s
    timing, codes = with_nodes(out, env, duration, lambda procs: operate(
        env, procs, bag, RECORDED_TOPICS, out, progress, duration,
        lambda op: _walk_push_stop(op, args, pushes)), bridge_args=BRIDGE_ARGS)
    if timing is None:
        return {'recovered': False, 'error': f'the run did not finish; see the logs in {out}',
                'exit_codes': codes, 'ros_domain': domain}
    summary = summarize_walk(bag, timing, out, args)
    return dict(summary, exit_codes=codes, ros_domain=domain)


def min_progress_m(args) -> float:
    """
    Return the COM's least advance (m) from the push to the stop for a walk that walked on.

    Half the nominal advance of ``--walk-steps-after`` steps at ``--walk-speed-mps`` with
    the packaged planner's ``walking.step_duration_s``.
    """
    from footstep_planner.config import load_param_file
    step_s = float(load_param_file().get('walking.step_duration_s', 0.8))
    return 0.5 * args.walk_steps_after * args.walk_speed_mps * step_s


def summarize_walk(bag, timing: dict, out_dir, args) -> dict:
    """
    Return the walking demo's summary: the standing demo's, the walking figures, the verdict.

    ``recovered`` and ``judge`` are the walk's (``walk_report.walk_verdict``); the standing
    demo's per-push verdicts stay under ``pushes`` (each judged as a standing recovery).
    """
    from footstep_planner.demo.recovery_report import read_recording
    from footstep_planner.demo.summary import summarize
    from footstep_planner.demo.walk_plots import plot_walk
    from footstep_planner.demo.walk_report import read_walk, walk_figures, walk_verdict
    summary = summarize(bag, timing, out_dir, args)
    rec = read_recording(bag, t_zero_s=timing['t_zero_s'])
    walk = read_walk(bag, timing['t_zero_s'])
    fig = walk_figures(walk, timing, (rec.com_t, rec.com, rec.com_vel))
    ok, reasons = walk_verdict(fig, args.walk_steps_after, min_progress_m(args))
    pushes = [(p['t_s'] - timing['t_zero_s'], p['duration_s']) for p in timing['pushes']]
    plots = plot_walk(rec, walk, fig, pushes, out_dir)
    after = [t for t, _ in walk.decisions if t >= pushes[0][0]]
    reasons_by = {k: int(float(v)) for k, v in rec.planner_diagnostics.items()
                  if k.startswith('replans_')}
    return dict(summary, recovered=ok,
                judge={'judge': 'walk_box', 'recovered': ok, 'reasons': reasons,
                       'figures': {k: fig[k] for k in ('fallen', 'at_rest_in_box',
                                                       'box_error_m')}},
                standing_judge=summary['judge'], replan_reasons=reasons_by,
                trigger_time_s=after[0] if after else None,
                decisions=[{'act_time_s': t, 'what': w} for t, w in walk.decisions],
                walk={k: v for k, v in fig.items() if k != 'landings'},
                walk_landings=fig['landings'], command=timing['command'],
                plots=summary['plots'] + plots)


def print_walk_summary(s: dict) -> None:
    """Print the walking demo's summary as text (the standing demo's, then the walk)."""
    from footstep_planner.demo.session import print_summary
    print_summary(s)
    w = s.get('walk')
    if not w:
        return
    print(f"walk: {w['steps_taken']} steps ({w['steps_before_push']} before the push, "
          f"{w['steps_after_recovery']} after the recovery); resumed: {w['walk_resumed']}")
    print(f"landing error vs plan: max {w['landing_error_max_m'] * 1e3:.2f} mm "
          f"({w['unplanned_landings']} landings not in a plan)")
    print(f"DCM to the plan's: max {w['dcm_error_max_m'] * 1e3:.1f} mm; before the push "
          f"{w['dcm_error_before_push_max_m'] * 1e3:.1f} mm, after the walk resumed "
          f"{w['dcm_error_after_resume_max_m'] * 1e3:.1f} mm")
    print(f"COM advance along the command from the push to the stop: {w['progress_m']:+.3f} m")
    print(f"replans without a push: {w['replans_before_push']} before it, "
          f"{w['replans_after_resume']} after the walk resumed")
    ex, ey = w['box_error_m']
    print(f"at rest in the box: {w['at_rest_in_box']} (COM - centre ({ex:+.3f}, {ey:+.3f}) m)")
