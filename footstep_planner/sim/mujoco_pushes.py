# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``footstep-planner pushes --driver mujoco``: the paper's push on the MuJoCo robot, in process.

One case per push direction: the planner (``PlannerRuntime``) and the bridge
(``BridgeCore``) on ``SimulatedRobotLoop``'s shared 1 ms clock, the bridge's driver the
MuJoCo one with the packaged ``config/bridge.yaml`` (``driver: mujoco`` and its
``mujoco.*``/``stabilizer.*`` parameters, through ``bridge.params.driver_kwargs`` as the
bridge node does). The robot stands ``push_at_s`` (s), is pushed on the waist
(``mujoco.push_height_m``), and runs ``settle_s`` (s) more. The verdict is
:func:`footstep_planner.sim.truth_judge.judge` of the simulator's truth, sampled at the
bridge's ``ground_truth_rate_hz`` through the ``sim/ground_truth`` message adapter. Each
case also reports how the robot did what was planned (``plan_tracking``: the measured ZMP
against the plan's, the landings against the last plan's steps, the single-support time
with the ZMP on a sole edge; ``sim/plan_tracking.py``).
"""
from __future__ import annotations

import math
from pathlib import Path
import tempfile
import time

from footstep_planner.sim.plan_tracking import MujocoSoles, PlanTracking, sample_mujoco
from footstep_planner.sim.truth_judge import judge, truth_curves, TruthKinematics, TruthSeries
import yaml

DT_S = 0.001
#: the loop's clock at arming (s); the runtime wants positive stamps
T0_S = 100.0
#: a case stops this long (s) after the waist is below the fall height (nothing to recover)
AFTER_FALL_S = 0.3


def mujoco_params_file(directory, bridge_params=None, push_duration_s: float = 0.1) -> Path:
    """
    Write a bridge parameter file with ``driver: mujoco`` into ``directory``; return its path.

    Args:
        directory: where to write ``bridge_mujoco.yaml``.
        bridge_params: the bridge parameter file to start from (default: the packaged one).
        push_duration_s: the file's ``push.duration_s`` (s).

    Raises:
        ConfigurationError: a bad value in ``bridge_params``.

    """
    from footstep_planner.bridge.params import load_bridge_params, NODE_NAME
    values = dict(load_bridge_params(bridge_params), driver='mujoco')
    values['push.duration_s'] = float(push_duration_s)
    path = Path(directory) / 'bridge_mujoco.yaml'
    path.write_text(yaml.safe_dump({NODE_NAME: {'ros__parameters': values}}))
    return path


def run_case(runtime, params_path, direction_deg: float, force_n: float, push_at_s: float,
             settle_s: float, kinematics=None) -> tuple:
    """
    Run one push on the MuJoCo robot; return ``(case dict, TruthSeries)``.

    Args:
        runtime: a warmed-up ``PlannerRuntime`` (reset here).
        params_path: a bridge parameter file with ``driver: mujoco``.
        direction_deg: push direction (deg, 0 forward, 90 left).
        force_n: peak of the half-sine push (N); its duration is ``push.duration_s``.
        push_at_s: standing time before the push (s).
        settle_s: time after the push (s); the judge wants 5 s.
        kinematics: a ``truth_judge.TruthKinematics`` to reuse (made if None).

    """
    from footstep_planner.sim.robot_loop import SimulatedRobotLoop
    runtime.reset()
    replans0 = runtime.replans
    reasons0 = dict(getattr(runtime, 'replan_reasons', {}))  # counted since construction
    loop = SimulatedRobotLoop(runtime, params_path)
    period_s = 1.0 / loop.core.params['ground_truth_rate_hz']
    a = math.radians(direction_deg)
    force = (force_n * math.cos(a), force_n * math.sin(a), 0.0)
    series, tracking = TruthSeries(), PlanTracking()
    soles_ids = MujocoSoles(loop.driver.model)  # type: ignore[attr-defined]  # driver: mujoco
    loop.arm(T0_S)
    wall0 = time.perf_counter()
    fell_s, due_s = None, -math.inf
    n_push, n_end = round(push_at_s / DT_S), round((push_at_s + settle_s) / DT_S)
    for k in range(1, n_end + 1):
        t = T0_S + k * DT_S
        if k == n_push:
            loop.push(force)
        loop.step(t)
        sample_mujoco(tracking, t, runtime, loop.driver, soles_ids)
        if t >= due_s - 1e-9:
            series.add_driver_truth(loop.driver, t - T0_S)
            due_s = t + period_s
        if fell_s is None and loop.driver.status().get('fallen'):
            fell_s = t - T0_S
        if fell_s is not None and t - T0_S > fell_s + AFTER_FALL_S:
            break
    wall_s = time.perf_counter() - wall0
    verdict = judge(truth_curves(series, kinematics), push_at_s)
    case = {'direction_deg': direction_deg, 'force_n': force_n, 'push_at_s': push_at_s,
            'recovered': verdict['recovered'], 'judge': verdict,
            'stopped_at_s': series.t[-1] if len(series) else None,
            'driver_fallen_at_s': fell_s, 'replans': runtime.replans - replans0,
            'replan_reasons': {k: n - reasons0.get(k, 0) for k, n in
                               getattr(runtime, 'replan_reasons', {}).items()
                               if n > reasons0.get(k, 0)},
            'wall_s': wall_s, 'real_time_factor': (series.t[-1] / wall_s) if wall_s else None,
            'plan_tracking': tracking.report()}
    return case, series


def run_mujoco_pushes(args) -> dict:
    """
    Run ``args.directions`` (default forward and backward) on the MuJoCo robot.

    Returns:
        ``{'driver': 'mujoco', 'force_n', 'push_duration_s', 'cases': [...]}``; each case
        has ``frames``, the key-frame strip's report (``truth_frames.write_strip``), when
        ``args.frames`` names a directory.

    """
    from footstep_planner.config import load_param_file
    from footstep_planner.runtime.planner_runtime import PlannerRuntime
    if args.frames:
        from footstep_planner.sim.truth_frames import prefer_offscreen
        prefer_offscreen()  # before anything imports mujoco
    runtime = PlannerRuntime(load_param_file(args.params))
    runtime.warm_up()
    directions = args.directions if args.directions else (0.0, 180.0)
    cases, kinematics = [], TruthKinematics()
    with tempfile.TemporaryDirectory() as tmp:
        path = mujoco_params_file(tmp, args.bridge_params, args.duration)
        for deg in directions:
            case, series = run_case(runtime, path, float(deg), args.force_n, args.push_at_s,
                                    args.settle_s, kinematics)
            cases.append(case)
            if args.frames:
                from footstep_planner.sim.truth_frames import write_strip
                out = Path(args.frames) / f'pushes_{int(round(deg)):03d}deg.png'
                case['frames'] = write_strip(series, out, args.push_at_s)
    return {'driver': 'mujoco', 'force_n': args.force_n, 'push_duration_s': args.duration,
            'cases': cases}
