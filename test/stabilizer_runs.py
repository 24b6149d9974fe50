# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Runs of the MuJoCo robot with and without the stabiliser, for the tests and the design note.

``stand``: the standing posture held; ``push``: a half-sine push on the waist at 0.803 m
with the posture held; ``recovery``: the paper's push with the planner's own recovery
(``PlannerRuntime`` through ``SimulatedRobotLoop``'s chain, its driver swapped for the
MuJoCo one). Judged from ``ground_truth()`` only. ``python test/stabilizer_runs.py``
prints the figures of doc/design/stabiliser.md.
"""
from __future__ import annotations

import math
from pathlib import Path

from footstep_planner.bridge.drivers.mujoco.driver import MujocoDriver
from footstep_planner.bridge.drivers.mujoco.sensors import contact_wrenches
from footstep_planner.bridge.drivers.stabilizer import StabilizerParams
import hrp3l_description as hrp
import mujoco
import numpy as np

DT_S = 0.001
#: the planner parameters of the MuJoCo runs, laid over the packaged planner.yaml
MUJOCO_PLANNER_PARAMS = Path(__file__).resolve().parents[1] / 'config' / 'planner_mujoco.yaml'
PUSH_AT_S = 0.5
BLEND_S = 0.05


def tilt_deg(truth) -> float:
    """Return the waist's tilt from upright (deg) of a ``GroundTruth``."""
    x, y, _, _ = truth.base_quat_xyzw
    return math.degrees(math.acos(max(-1.0, min(1.0, 1.0 - 2.0 * (x * x + y * y)))))


def soles_xy(driver) -> np.ndarray:
    """Return the true sole frames' positions (2, 2) m, left then right."""
    out = []
    for name in hrp.SOLE_FRAMES:
        b = mujoco.mj_name2id(driver.model, mujoco.mjtObj.mjOBJ_BODY, name)
        out.append(driver.data.xpos[b][:2].copy())
    return np.array(out)


def sole_centres_xy(driver) -> np.ndarray:
    """Return the true sole rectangles' centres (2, 2) m, left then right."""
    out = []
    for name in hrp.SOLE_FRAMES:
        b = mujoco.mj_name2id(driver.model, mujoco.mjtObj.mjOBJ_BODY, name)
        rot = driver.data.xmat[b].reshape(3, 3)
        out.append((driver.data.xpos[b] + rot @ (hrp.FOOT_CENTER_X_M, 0.0, 0.0))[:2])
    return np.array(out)


def upright(truth) -> bool:
    """Return whether the robot stands: waist above 0.45 m, tilt below 20 deg."""
    return bool(truth.base_position[2] > 0.45 and tilt_deg(truth) < 20.0)


def make_driver(stabilized: bool, model, driver_kwargs=None, **gains):
    """
    Return an enabled MujocoDriver, with the stabiliser and the entry blend or bare.

    ``driver_kwargs``: more of the driver's arguments (friction, servo gains, ...).
    """
    st = StabilizerParams(**gains) if stabilized else None
    kwargs = {'entry_blend_s': BLEND_S if stabilized else 0.0, **(driver_kwargs or {})}
    driver = MujocoDriver(model=model, stabilizer=st, **kwargs)
    driver.enable()
    return driver


def stand(model, stabilized: bool, seconds: float = 10.0) -> dict:
    """Hold the standing posture; return the ZMP (true and estimated) and COM logs."""
    d = make_driver(stabilized, model)
    q = hrp.standing_leg_angles()
    log = {'t': [], 'zmp_true': [], 'zmp_est': [], 'com': [], 'up': []}
    for k in range(int(round(seconds / DT_S))):
        d.write_positions(q)
        d.step(DT_S)
        truth = d.ground_truth()
        log['t'].append(d.time_s)
        log['zmp_true'].append(truth.zmp)
        log['zmp_est'].append(d.read_estimate()[1].position[:2])
        log['com'].append(truth.com)
        log['up'].append(upright(truth))
    out = {k: np.array(v) for k, v in log.items()}
    out['centre'] = soles_xy(d).mean(axis=0)
    return out


def push(model, force_n: float, stabilized: bool, direction=(1.0, 0.0),
         seconds: float = 5.0) -> bool:
    """Push the waist (half sine, 0.1 s) with the posture held; return whether it stood."""
    d = make_driver(stabilized, model)
    q = hrp.standing_leg_angles()
    for k in range(int(round(seconds / DT_S))):
        if k == int(round(PUSH_AT_S / DT_S)):
            d.apply_push([force_n * direction[0], force_n * direction[1], 0.0], 0.1)
        d.write_positions(q)
        d.step(DT_S)
        if not upright(d.ground_truth()):
            return False
    return True


def largest_survived(model, stabilized: bool, forces, direction=(1.0, 0.0)) -> float:
    """Return the largest of the increasing ``forces`` (N) survived before the first fall."""
    best = 0.0
    for f in forces:
        if not push(model, f, stabilized, direction):
            break
        best = f
    return best


def _turn(o, a, b) -> float:
    """Return the z of ``(a - o) x (b - o)``: > 0 for a left turn."""
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _hull(points) -> np.ndarray:
    """Return the convex hull (K, 2) of 2-D points, counter-clockwise (monotone chain)."""
    pts = sorted(map(tuple, np.round(points, 12)))
    lower, upper = [], []
    for chain, seq in ((lower, pts), (upper, reversed(pts))):
        for p in seq:
            while len(chain) >= 2 and _turn(chain[-2], chain[-1], p) <= 0:
                chain.pop()
            chain.append(p)
    return np.array(lower[:-1] + upper[:-1])


def edge_distance_m(point, driver, supporting) -> float:
    """Return how far (m) ``point`` lies inside the supporting soles' hull (< 0: outside)."""
    corners = []
    for i, name in enumerate(hrp.SOLE_FRAMES):
        if not supporting[i]:
            continue
        b = mujoco.mj_name2id(driver.model, mujoco.mjtObj.mjOBJ_BODY, name)
        rot, pos = driver.data.xmat[b].reshape(3, 3), driver.data.xpos[b]
        for sx in (-0.5, 0.5):
            for sy in (-0.5, 0.5):
                local = np.array([hrp.FOOT_CENTER_X_M + sx * hrp.FOOT_LENGTH_M,
                                  sy * hrp.FOOT_WIDTH_M, 0.0])
                corners.append((pos + rot @ local)[:2])
    hull = _hull(np.array(corners))
    dist = math.inf
    for a, b in zip(hull, np.roll(hull, -1, axis=0)):
        edge = b - a
        normal = np.array([-edge[1], edge[0]]) / np.linalg.norm(edge)  # inwards (CCW)
        dist = min(dist, float((np.asarray(point) - a) @ normal))
    return dist


def recovery(runtime, model, force_n: float, direction, stabilized: bool = True,
             seconds: float = 5.0, driver_kwargs=None, shadows=None, **gains) -> dict:
    """
    Push the waist with the planner's recovery running; return the figures judged.

    The chain is ``SimulatedRobotLoop``'s (PlannerRuntime, JointTrajectory messages,
    BridgeCore, sensor messages back), its mock driver replaced by the MuJoCo one.
    ``driver_kwargs`` go to the driver, ``gains`` to the stabiliser. Besides the verdict's
    figures: the estimate's largest COM error (m) and its error at the end, the true soles'
    slip (m, summed while MuJoCo's contacts carry them), the estimator's slip and flight
    updates. ``shadows``: ``{name: KinematicEstimator}`` fed the driver's readings beside its
    own estimator; ``shadow_error_max_m`` gives each one's largest COM error (m) while the
    waist tilts less than 10 deg.
    """
    runtime.reset()
    replans0 = runtime.replans
    reasons0 = dict(runtime.replan_reasons)
    t = 100.0
    loop, d = _chain(runtime, model, stabilized, driver_kwargs, gains, t)
    log = {'near_edge': 0, 'ticks': 0, 'airborne_ms': 0, 'est_error_max_m': 0.0,
           'est_vel_error_max_mps': 0.0, 'slip_m': 0.0, 'landings': [], 'first_plan': None,
           'last_soles': soles_xy(d), 'shadow_error_max_m': dict.fromkeys(shadows or {}, 0.0),
           'dcm_off_plan_m': []}
    for shadow in (shadows or {}).values():
        shadow.update(*d._readings)
    fell_at = None
    contact = list(d.estimator.in_contact)
    for k in range(int(round(seconds / DT_S))):
        t += DT_S
        if k == int(round(PUSH_AT_S / DT_S)):
            d.apply_push([force_n * direction[0], force_n * direction[1], 0.0], 0.1)
        running = runtime.plan
        _, result = loop.step(t)
        if result.replanned and log['first_plan'] is None:
            log['first_plan'] = result.plan
        truth = d.ground_truth()
        if result.replanned and running is not None:
            log['dcm_off_plan_m'].append(dcm_off_plan_m(running, truth, t))
        if not upright(truth):
            fell_at = k * DT_S
            break
        _record(log, d, truth, contact, runtime.plan, t)
        _shadow(log['shadow_error_max_m'], shadows or {}, d, truth)
    counts = (runtime.replans - replans0,
              {r: n - reasons0.get(r, 0) for r, n in runtime.replan_reasons.items()
               if n > reasons0.get(r, 0)})
    return _result(d, log, fell_at, counts)


def _result(d, log: dict, fell_at, counts: tuple) -> dict:
    """Return a recovery's figures from its driver and log; ``counts``: (replans, reasons)."""
    truth = d.ground_truth()
    soles = soles_xy(d)
    first = log.pop('first_plan')
    log.pop('last_soles')
    planned = None if first is None else np.array([first.left_sole[-1][:2],
                                                   first.right_sole[-1][:2]])
    ticks = max(log.pop('ticks'), 1)
    return {'fell_at_s': fell_at, 'upright': upright(truth), 'tilt_deg': tilt_deg(truth),
            'base_z_m': float(truth.base_position[2]), 'soles': soles, 'planned': planned,
            'com_from_centre_m': float(np.linalg.norm(truth.com[:2]
                                                      - sole_centres_xy(d).mean(axis=0))),
            'com_from_frames_m': float(np.linalg.norm(truth.com[:2] - soles.mean(axis=0))),
            'com_speed_mps': float(np.linalg.norm(truth.com_velocity[:2])),
            'near_edge_share': log.pop('near_edge') / ticks,
            'replans': counts[0], 'reasons': counts[1],
            'blends': d.blend.blends if d.blend is not None else 0,
            'est_error_end_m': float(np.linalg.norm(d.read_estimate()[0].position[:2]
                                                    - truth.com[:2])),
            'slip_updates': d.estimator.slip_updates,
            'flight_updates': d.estimator.flight_updates, **log}


def dcm_off_plan_m(plan, truth, t_s: float) -> float:
    """Return how far (m) the true DCM is from ``plan``'s DCM at ``t_s`` (s, plan clock)."""
    omega = math.sqrt(9.80665 / plan.com_height_m)
    k = min(max(int(round((t_s - plan.t0_s) / plan.dt_s)), 0), plan.n_samples - 1)
    planned = plan.com[k] + plan.com_vel[k] / omega
    true = truth.com[:2] + truth.com_velocity[:2] / omega
    return float(np.linalg.norm(true - planned))


def summary(run: dict) -> str:
    """Return a recovery's table row: verdict, replans (off plan), slip, DCM off plan."""
    verdict = ('recovered' if recovered(run) else 'upright, not at rest'
               if run['fell_at_s'] is None else f'fell at {run["fell_at_s"]:.2f} s')
    off = np.array(run['dcm_off_plan_m'])
    dcm = (f'{np.median(off) * 100:.1f} cm median, {int((off > 0.03).sum())} of {off.size} > 3 cm'
           if off.size else '-')
    off_plan = sum(n for r, n in run['reasons'].items() if 'off' in r)
    return (f'{verdict} | {run["replans"]} ({off_plan}) | '
            f'{run["slip_m"] * 100:.1f} cm | {run["airborne_ms"]} ms | {dcm}')


def _chain(runtime, model, stabilized: bool, driver_kwargs, gains: dict, t_s: float):
    """Return ``(SimulatedRobotLoop, MujocoDriver)``: the chain armed at ``t_s`` (s)."""
    from footstep_planner.bridge.core import BridgeCore
    from footstep_planner.bridge.params import load_bridge_params
    from footstep_planner.sim.robot_loop import SimulatedRobotLoop
    loop = SimulatedRobotLoop(runtime)
    values = dict(load_bridge_params(), driver='mujoco')
    loop.driver = d = make_driver(stabilized, model, driver_kwargs, **gains)
    d.disable()
    loop.core = BridgeCore(d, values, hrp.joint_limits(model))
    loop.arm(t_s)
    return loop, d


def _record(log: dict, d, truth, contact: list, plan, t_s: float) -> None:
    """Add one tick to a recovery's log: ZMP near an edge, flight, estimate, landings."""
    supporting = [bool(c) for c in d.estimator.in_contact]
    if np.all(np.isfinite(truth.zmp)) and any(supporting):
        log['ticks'] += 1
        log['near_edge'] += edge_distance_m(truth.zmp, d, supporting) < 0.01
    if not np.all(np.isfinite(truth.zmp)):
        log['airborne_ms'] += 1
    estimate = d.read_estimate()[0]
    error = float(np.linalg.norm(estimate.position[:2] - truth.com[:2]))
    log['est_error_max_m'] = max(log['est_error_max_m'], error)
    error = float(np.linalg.norm(estimate.velocity[:2] - truth.com_velocity[:2]))
    log['est_vel_error_max_mps'] = max(log['est_vel_error_max_mps'], error)
    soles = soles_xy(d)
    carried = contact_wrenches(d.model, d.data)
    for i, side in enumerate(('left', 'right')):
        if side in carried and carried[side][0][2] > 30.0:
            log['slip_m'] += float(np.linalg.norm(soles[i] - log['last_soles'][i]))
    log['last_soles'] = soles
    for i, side in enumerate(('left', 'right')):
        if supporting[i] and not contact[i] and plan is not None:
            k = min(max(int((t_s - plan.t0_s) / plan.dt_s), 0), plan.n_samples - 1)
            sole = (plan.left_sole if i == 0 else plan.right_sole)[k, :2]
            log['landings'].append((side, round(d.time_s, 3),
                                    np.round(soles_xy(d)[i], 3).tolist(),
                                    np.round(sole, 3).tolist()))
        contact[i] = supporting[i]


def _shadow(errors: dict, shadows: dict, d, truth) -> None:
    """Feed the shadow estimators this period's readings; keep their largest COM error (m)."""
    for name, estimator in shadows.items():
        com, _ = estimator.update(*d._readings)
        if tilt_deg(truth) < 10.0:
            error = float(np.linalg.norm(com.position[:2] - truth.com[:2]))
            errors[name] = max(errors[name], error)


def recovered(run: dict) -> bool:
    """
    Return the brief's verdict: upright, at rest within 3 cm of the support centre.

    The support centre is the middle of the true sole rectangles' centres, not of the
    sole frames (``com_from_frames_m``), 2 cm behind them.
    """
    return bool(run['fell_at_s'] is None and run['upright'] and run['com_from_centre_m'] < 0.03
                and run['com_speed_mps'] < 0.05)


def planner_params(**overrides) -> dict:
    """Return the packaged planner parameters, config/planner_mujoco.yaml's and ``overrides``."""
    from footstep_planner.config import load_param_file
    return {**load_param_file(), **load_param_file(MUJOCO_PLANNER_PARAMS), **overrides}


def _print_recoveries(pin_model) -> None:
    from footstep_planner.runtime.planner_runtime import PlannerRuntime
    rt = PlannerRuntime(planner_params())
    rt.warm_up()
    for direction in ((1.0, 0.0), (-1.0, 0.0)):
        for on in (True, False):
            run = recovery(rt, pin_model, 597.0, direction, on)
            print(f'recovery {direction} stabilised={on}: recovered {recovered(run)}', {
                k: (np.round(v, 4).tolist() if isinstance(v, np.ndarray) else v)
                for k, v in run.items()})


if __name__ == '__main__':
    import sys
    pin_model = hrp.load_model()
    if 'recovery' in sys.argv:
        _print_recoveries(pin_model)
        sys.exit(0)
    for on in (False, True):
        run = stand(pin_model, on)
        late = run['t'] >= 2.0
        dev = np.linalg.norm(run['zmp_est'][late] - run['centre'], axis=1)
        print(f'stand stabilised={on}: up {run["up"].all()}, ZMP from the support centre '
              f'after 2 s: max {dev.max() * 1e3:.2f} mm, COM x at 10 s '
              f'{(run["com"][-1, 0] - run["centre"][0]) * 1e3:.2f} mm')
    for direction in ((1.0, 0.0), (-1.0, 0.0), (0.0, 1.0)):
        for on in (False, True):
            forces = range(250, 1001, 25)
            print(f'push {direction} stabilised={on}: largest survived '
                  f'{largest_survived(pin_model, on, forces, direction):.0f} N')
