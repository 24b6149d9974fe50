# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
What a recorded walking demo shows: its landings, the plan's steps, the DCM and a verdict.

Read from the bag of ``footstep-planner demo --walk`` (what went over DDS): the bridge's
driver status (contacts, sole positions, the fall flag; 10 Hz in the walking demo), each
``/planned_footsteps`` (a newer plan revises the steps it covers) and the planner's
``footstep_planner: walking`` status (walking or not, and ``dcm_to_command_max_mm``: the
measured DCM's largest distance from the commanded multi-link DCM since the last report,
what the replanning trigger compares). The verdict is IHMC's push-recovery walking
protocol's (``sim/walking_pushes.py``) plus the walk going on: no fall, at least
``min_steps_after`` landings after the recovery, and at rest at the end with the COM (the
mock's waist) inside +-``BOX_M`` in x and y around the midpoint of the last two steps.
"""
from __future__ import annotations

from dataclasses import dataclass, field
import math

from footstep_planner.bags.reader import BagReader
from footstep_planner.sim.walking_pushes import BOX_M
import msg_adapters as ma
import numpy as np

TOPICS = ('/diagnostics', '/planned_footsteps', '/planner_decision')
WALKING_STATUS = 'footstep_planner: walking'
#: a landing seen in a driver report is matched to a planned step of its side landing
#: within this much of the report interval before it (s)
MATCH_SLACK_S = 0.05
REST_SPEED_MPS = 0.05
REST_S = 0.5


@dataclass
class WalkRecording:
    """The walking topics of one run; times in s since ``t_zero_s`` (epoch s)."""

    t_zero_s: float
    driver: list = field(default_factory=list)    # [(t s, values)] by header stamp
    walking: list = field(default_factory=list)   # [(t s, values)] by header stamp
    planned: dict = field(default_factory=dict)   # (side, landing ms) -> Footstep, newest
    decisions: list = field(default_factory=list)  # [(act time s, what)]: the replans
    decode_errors: int = 0


def read_walk(bag_path, t_zero_s: float) -> WalkRecording:
    """Load the driver and walking statuses and the planned steps of a walking demo's bag."""
    rec = WalkRecording(t_zero_s=t_zero_s)
    with BagReader(bag_path) as reader:
        for raw in reader.messages(TOPICS):
            try:
                msg = reader.decode(raw)
                if raw.topic == '/planned_footsteps':
                    _revise(rec, ma.path_to_footsteps(msg), raw.log_time_ns * 1e-9 - t_zero_s)
                elif raw.topic == '/planner_decision':
                    d = ma.time_reference_to_decision(msg)
                    rec.decisions.append((d.act_time_s - t_zero_s, d.what))
                else:
                    _add_status(rec, msg)
            except Exception:  # noqa: BLE001 -- a damaged message is counted, not fatal
                rec.decode_errors += 1
    return rec


def _revise(rec: WalkRecording, steps, t_log_s: float) -> None:
    """Take a plan's steps: they replace every step not landed before its first one."""
    shifted = [_shift(s, rec.t_zero_s) for s in steps]
    first_s = min((s.t_land_s for s in shifted), default=t_log_s + 0.1) - 1e-6
    rec.planned = {k: s for k, s in rec.planned.items() if s.t_land_s < first_s}
    for step in shifted:
        rec.planned[(step.side, int(round(step.t_land_s * 1e3)))] = step


def _shift(step, t_zero_s: float):
    from dataclasses import replace
    return replace(step, t_land_s=step.t_land_s - t_zero_s)


def _add_status(rec: WalkRecording, msg) -> None:
    stamp, statuses = ma.diagnostics_from_msg(msg)
    for name, _level, _message, values in statuses:
        if name.endswith(': driver'):
            rec.driver.append((stamp - rec.t_zero_s, values))
        elif name == WALKING_STATUS:
            rec.walking.append((stamp - rec.t_zero_s, values))


def _true(values: dict, key: str) -> bool:
    return str(values.get(key, 'false')).lower() == 'true'


def _sole(values: dict, side: str) -> tuple:
    return float(values[f'{side}_sole_x']), float(values[f'{side}_sole_y'])


def landings(rec: WalkRecording) -> list:
    """
    Return the landings the driver reported: contact regained between two reports.

    Returns:
        ``[(previous report s, report s, side, (x m, y m) of the sole then)]``.

    """
    out, previous = [], None
    for t, values in rec.driver:
        if previous is not None:
            for side in ('left', 'right'):
                if _true(values, f'{side}_contact') and not _true(previous[1],
                                                                  f'{side}_contact'):
                    out.append((previous[0], t, side, _sole(values, side)))
        previous = (t, values)
    return out


def landing_errors(rec: WalkRecording) -> list:
    """
    Return each reported landing against the planned step it executed.

    The step is the newest plan's step of that side whose landing time falls in the
    interval of the two reports around the landing (widened by ``MATCH_SLACK_S``); a
    landing no plan had there is unplanned.

    Returns:
        ``[{'t_s', 'side', 'x_m', 'y_m', 'planned': bool, 'error_m'}]`` (error NaN when
        unplanned).

    """
    out = []
    for t0, t1, side, (x, y) in landings(rec):
        near = [s for s in rec.planned.values() if s.side == side
                and t0 - MATCH_SLACK_S <= s.t_land_s <= t1 + MATCH_SLACK_S]
        err = min((math.hypot(x - s.x, y - s.y) for s in near), default=math.nan)
        out.append({'t_s': t1, 'side': side, 'x_m': x, 'y_m': y, 'planned': bool(near),
                    'error_m': err})
    return out


def resume_time_s(rec: WalkRecording, push_s: float):
    """
    Return when the walk went on after the push at ``push_s`` (s), or None if it did not.

    The first walking report after the push that follows a report standing (the trigger
    ended the walk and the recovery stood); the push's time if no report after it said
    standing before the walk was stopped (the walk never broke off).
    """
    broke = False
    for t, values in rec.walking:
        if t <= push_s:
            continue
        walking = _true(values, 'walking')
        if not walking:
            broke = True
        elif broke:
            return t
    return None if broke else push_s


def _dcm_max_m(rec: WalkRecording, lo_s: float, hi_s: float) -> float:
    values = [float(v['dcm_to_command_max_mm']) * 1e-3 for t, v in rec.walking
              if lo_s < t <= hi_s and 'dcm_to_command_max_mm' in v]
    return max(values, default=math.nan)


def at_rest_in_box(com_t, com, com_vel, final_soles_xy) -> tuple:
    """
    Return (at rest in the box, COM - box centre (x, y) m at the end).

    The box is IHMC's: +-``BOX_M`` in x and y around the midpoint of the final soles; at
    rest: slower than ``REST_SPEED_MPS`` over the last ``REST_S`` of the recording.
    """
    if len(com_t) == 0 or final_soles_xy is None or any(s is None for s in final_soles_xy):
        return False, (math.nan, math.nan)
    centre = np.mean(np.asarray(final_soles_xy, dtype=float), axis=0)
    err = np.asarray(com[-1, :2]) - centre
    tail = com_t >= com_t[-1] - REST_S
    still = bool(np.all(np.linalg.norm(com_vel[tail, :2], axis=1) <= REST_SPEED_MPS))
    inside = bool(abs(err[0]) <= BOX_M and abs(err[1]) <= BOX_M)
    return still and inside, (float(err[0]), float(err[1]))


def walk_figures(rec: WalkRecording, timing: dict, com) -> dict:
    """
    Return the walking figures of a run (times in s of the recording).

    Args:
        rec: the walking topics (:func:`read_walk`).
        timing: the run's timing (``walk.walk_experiment``): ``t_zero_s``, ``t_push_s``,
            ``t_stop_s`` (epoch s).
        com: ``(times (n,) s, xyz (n, 3) m, velocity (n, 3) m/s)`` of ``/com_state``.

    Returns:
        Steps taken (landings reported), landing errors against the plan (max, m), the
        DCM to the command (max before the push and after the walk resumed, m), the replans
        before the push and after the walk resumed (none is asked for), whether the walk
        resumed and the steps after, the fall flag and the box figures.

    """
    push_s = timing['t_push_s'] - timing['t_zero_s']
    stop_s = timing['t_stop_s'] - timing['t_zero_s']
    errors = landing_errors(rec)
    planned = [e['error_m'] for e in errors if e['planned']]
    resume_s = resume_time_s(rec, push_s)
    after = [e for e in errors if resume_s is not None and resume_s < e['t_s'] <= stop_s]
    final = (tuple(_sole(rec.driver[-1][1], s) for s in ('left', 'right'))
             if rec.driver else None)
    rest, box_err = at_rest_in_box(com[0], com[1], com[2], final)
    progress = _progress_m(com[0], com[1], timing.get('command', (1.0, 0.0, 0.0)),
                           push_s, stop_s)
    return {
        'steps_taken': len(errors),
        'steps_before_push': sum(1 for e in errors if e['t_s'] <= push_s),
        'landing_error_max_m': max(planned, default=math.nan),
        'unplanned_landings': sum(1 for e in errors if not e['planned']),
        'dcm_error_max_m': _dcm_max_m(rec, -math.inf, math.inf),
        'dcm_error_before_push_max_m': _dcm_max_m(rec, -math.inf, push_s),
        'dcm_error_after_resume_max_m': (
            _dcm_max_m(rec, resume_s + 1.0, stop_s) if resume_s is not None else math.nan),
        'replans_before_push': sum(1 for t, _ in rec.decisions if t < push_s),
        'replans_after_resume': sum(1 for t, _ in rec.decisions
                                    if resume_s is not None and t > resume_s + 0.05),
        'walk_resumed': resume_s is not None,
        'resume_time_s': resume_s,
        'steps_after_recovery': len(after),   # the walk's, up to the stop command
        'stop_time_s': stop_s,
        'progress_m': progress,
        'fallen': any(_true(v, 'fallen') for _, v in rec.driver),
        'at_rest_in_box': rest,
        'box_error_m': list(box_err),
        'final_soles_xy': [list(s) for s in final] if final else None,
        'landings': errors,
    }


def _progress_m(com_t, com, command, push_s: float, stop_s: float) -> float:
    """Return how far (m) the COM went along the command's direction from push to stop."""
    if len(com_t) == 0 or math.hypot(command[0], command[1]) == 0.0:
        return math.nan
    i, j = (min(int(np.searchsorted(com_t, t)), len(com_t) - 1) for t in (push_s, stop_s))
    u = np.asarray(command[:2], dtype=float) / math.hypot(command[0], command[1])
    return float(np.dot(com[j, :2] - com[i, :2], u))


def walk_verdict(fig: dict, min_steps_after: int, min_progress_m: float = 0.0) -> tuple:
    """
    Return (recovered, reasons it did not) of a walk's figures (:func:`walk_figures`).

    Recovered: no fall, at least ``min_steps_after`` landings after the walk resumed, the
    COM ``min_progress_m`` (m) or more along the command from the push to the stop (it
    walked on, not back), at rest inside IHMC's box at the end.
    """
    reasons = []
    if not fig['progress_m'] >= min_progress_m:
        reasons.append(f"the COM went {fig['progress_m']:+.3f} m along the command from the "
                       f'push to the stop, < {min_progress_m:.3f} m')
    if fig['fallen']:
        reasons.append('the driver reported a fall')
    if not fig['walk_resumed']:
        reasons.append('the walk did not resume after the push')
    elif fig['steps_after_recovery'] < min_steps_after:
        reasons.append(f"{fig['steps_after_recovery']} steps after the recovery "
                       f'< {min_steps_after}')
    if not fig['at_rest_in_box']:
        ex, ey = fig['box_error_m']
        reasons.append(f"not at rest inside +-{BOX_M} m of the last two steps' midpoint "
                       f'(COM - centre = ({ex:+.3f}, {ey:+.3f}) m)')
    return not reasons, reasons
