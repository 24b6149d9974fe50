# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
How well the MuJoCo robot does what was planned: ZMP, landings and sole edges (issue 10).

The whole-body quality measure made physical. From the first replan (the trigger) on, each
control period adds one sample of the simulator's state beside the running plan:

- the measured ZMP (the ankle sensors' estimate, the planner's world frame) against the
  plan's reference ZMP at the same time: rms and max over ``window_s`` after the trigger;
- each touchdown of a sole (its box carries more than ``touchdown_n`` after carrying less
  for ``lift_s``): the true sole frame's position against the footstep of that side in the
  last plan before the landing (the one due nearest in time), and the time error;
- in single support, the share of the time the true ZMP (MuJoCo's contact forces) lies
  within ``edge_m`` of the loaded sole box's edge (rolling on an edge, not standing on it).

The planner's world frame is the estimator's; it starts on the simulator's and drifts from
it only as far as the estimator does (the landing errors include that drift).
"""
from __future__ import annotations

import math

import numpy as np

SIDES = ('left', 'right')


def edge_distance_m(point_xy, centre_xy, rotation, half_size_xy) -> float:
    """
    Return how far ``point_xy`` lies inside a rectangle's edge (m, negative outside).

    Args:
        point_xy: the point (2,) m, world.
        centre_xy: the rectangle's centre (2,) m, world.
        rotation: the rectangle's orientation, a (2, 2) or (3, 3) rotation (world from box).
        half_size_xy: the half length and half width (2,) m.

    """
    r = np.asarray(rotation, dtype=float)[:2, :2]
    local = r.T @ (np.asarray(point_xy, dtype=float) - np.asarray(centre_xy, dtype=float))
    half = np.asarray(half_size_xy, dtype=float)
    return float(np.min(half - np.abs(local)))


def _stats(values) -> dict:
    """Return rms, max and count of ``values`` (m), NaN when empty."""
    v = np.asarray(values, dtype=float)
    if v.size == 0:
        return {'rms_m': math.nan, 'max_m': math.nan, 'samples': 0}
    return {'rms_m': float(np.sqrt(np.mean(v * v))), 'max_m': float(v.max()),
            'samples': int(v.size)}


class PlanTracking:
    """
    Accumulate the measured motion against the plan; :meth:`report` sums it up.

    Args:
        window_s: the ZMP comparison covers this long after the trigger (s).
        edge_m: a ZMP this close to the sole box's edge (m) counts as on the edge.
        touchdown_n: a sole box carrying more than this normal force (N) is loaded.
        lift_s: a sole counts as lifted after this long unloaded (s), so a touchdown is a
            landing and not a flicker of the contact force.

    """

    def __init__(self, window_s: float = 1.0, edge_m: float = 0.01,
                 touchdown_n: float = 30.0, lift_s: float = 0.02):
        self.window_s, self.edge_m = float(window_s), float(edge_m)
        self.touchdown_n, self.lift_s = float(touchdown_n), float(lift_s)
        self.trigger_s = math.nan
        self._zmp_errors: list = []
        self._landings: list = []
        self._single, self._on_edge = 0, 0
        self._unloaded_since: dict[str, float | None] = dict.fromkeys(SIDES)

    def add(self, t_s: float, plan, zmp_measured_xy, zmp_true_xy, normal_n: dict,
            soles: dict) -> None:
        """
        Add one sample; before the first plan (``plan`` None) nothing is counted.

        Args:
            t_s: the sample's time (s, the plan's clock).
            plan: the running ``RecoveryPlan`` (or None before the first replan).
            zmp_measured_xy: the sensors' ZMP (2,) m, the planner's world frame.
            zmp_true_xy: the contact forces' ZMP (2,) m, simulator world (NaN off the floor).
            normal_n: ``{side: normal force N}`` of each sole box on the floor.
            soles: ``{side: (sole frame xy (2,) m, box centre xy (2,) m, rotation, half
                size xy (2,) m)}``, simulator world.

        """
        if plan is None:
            return
        if math.isnan(self.trigger_s):
            self.trigger_s = float(t_s)
        self._zmp(t_s, plan, zmp_measured_xy)
        loaded = [side for side in SIDES if normal_n.get(side, 0.0) > self.touchdown_n]
        self._touchdowns(t_s, plan, loaded, soles)
        if len(loaded) == 1 and np.all(np.isfinite(zmp_true_xy)):
            _, centre, rotation, half = soles[loaded[0]]
            self._single += 1
            if edge_distance_m(zmp_true_xy, centre, rotation, half) < self.edge_m:
                self._on_edge += 1

    def _zmp(self, t_s: float, plan, zmp_xy) -> None:
        """Compare the measured ZMP with the plan's reference at ``t_s`` (in the window)."""
        if t_s - self.trigger_s > self.window_s or not np.all(np.isfinite(zmp_xy)):
            return
        k = int(round((t_s - plan.t0_s) / plan.dt_s))
        if 0 <= k < plan.n_samples:
            self._zmp_errors.append(float(np.hypot(*(np.asarray(zmp_xy)[:2]
                                                     - plan.zmp_ref[k]))))

    def _touchdowns(self, t_s: float, plan, loaded: list, soles: dict) -> None:
        """Record each landing of a sole lifted for at least ``lift_s`` against ``plan``."""
        for side in SIDES:
            since = self._unloaded_since[side]
            if side not in loaded:
                if since is None:
                    self._unloaded_since[side] = t_s
                continue
            self._unloaded_since[side] = None
            if since is None or t_s - since < self.lift_s:
                continue
            steps = [s for s in plan.footsteps if s.side == side]
            if not steps:
                self._landings.append({'side': side, 't_s': t_s, 'planned': False})
                continue
            step = min(steps, key=lambda s: abs(s.t_land_s - t_s))
            sole_xy = np.asarray(soles[side][0], dtype=float)
            self._landings.append({
                'side': side, 't_s': t_s, 'planned': True,
                'error_m': float(np.hypot(sole_xy[0] - step.x, sole_xy[1] - step.y)),
                'time_error_s': float(t_s - step.t_land_s)})

    def report(self) -> dict:
        """
        Return the figures: ZMP error, landings, the single-support time on an edge.

        ``zmp``: rms/max (m) over the window; ``landings``: each touchdown (side, time s,
        position error m, time error s: positive late), ``landing_max_error_m``;
        ``edge_share``: the fraction of single-support samples with the ZMP on an edge.
        """
        planned = [x['error_m'] for x in self._landings if x['planned']]
        return {'trigger_s': self.trigger_s, 'window_s': self.window_s,
                'zmp': _stats(self._zmp_errors), 'landings': list(self._landings),
                'landing_max_error_m': max(planned) if planned else math.nan,
                'single_support_samples': self._single,
                'edge_share': self._on_edge / self._single if self._single else math.nan}


class MujocoSoles:
    """
    The MuJoCo ids ``sample_mujoco`` reads, looked up once per model.

    Args:
        model: the driver's compiled ``MjModel``.

    """

    def __init__(self, model):
        import mujoco

        import hrp3l_description as hrp
        body, geom = mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_GEOM
        self.model = model
        self.ids = [(side, mujoco.mj_name2id(model, body, frame),
                     mujoco.mj_name2id(model, geom, f'{frame}_box'))
                    for side, frame in zip(SIDES, hrp.SOLE_FRAMES)]
        self.half_sizes = {side: model.geom_size[g][:2].copy() for side, _, g in self.ids}


def sample_mujoco(tracking: PlanTracking, t_s: float, runtime, driver, soles_ids=None) -> None:
    """
    Add the MuJoCo driver's state now to ``tracking``, beside ``runtime``'s running plan.

    Args:
        tracking: the accumulator.
        t_s: the loop's clock now (s, the plan's clock).
        runtime: the ``PlannerRuntime`` (its ``plan``).
        driver: the ``MujocoDriver`` (its ``model``/``data``, the sensor estimate).
        soles_ids: the driver model's ``MujocoSoles`` (looked up here if None).

    """
    from footstep_planner.bridge.drivers.mujoco.sensors import contact_wrenches, \
        zmp_of_wrenches
    if runtime.plan is None:
        return
    ids = soles_ids if soles_ids is not None else MujocoSoles(driver.model)
    model, data = driver.model, driver.data
    wrenches = contact_wrenches(model, data)
    try:
        zmp_true = zmp_of_wrenches(wrenches)
    except ValueError:
        zmp_true = np.full(2, np.nan)
    soles = {side: (data.xpos[body][:2].copy(), data.geom_xpos[geom][:2].copy(),
                    data.geom_xmat[geom].reshape(3, 3).copy(), ids.half_sizes[side])
             for side, body, geom in ids.ids}
    normal = {side: float(f[2]) for side, (f, _) in wrenches.items()}
    _, zmp_sample = driver.read_estimate()
    tracking.add(t_s, runtime.plan, np.asarray(zmp_sample.position)[:2], zmp_true, normal,
                 soles)
