# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The recovery cases of doc/design/mujoco_recovery.md, one table row each, from the shell.

``python test/recovery_case.py FORCES DIRECTIONS [name=value ...]``: FORCES (N) and
DIRECTIONS (+1 forward, -1 backward) comma-separated; ``name=value`` sets a stabiliser gain
(``swing_world_weight=0``), ``drv.name=value`` a driver argument (``drv.impact_hold_s=0.01``),
``plan.name=value`` a planner parameter over config/planner_mujoco.yaml
(``plan.trigger.plan_tolerance_m=0.03``), ``seconds=`` the run's length (s),
``runtime=swing_hold`` / ``runtime=kinematic_soles`` the prototypes
``recovery_prototypes.SwingHoldRuntime`` / ``KinematicSolesRuntime``. Each row: the
verdict, replans (of them ``off plan``), true sole slip, both feet off, the true DCM off the
running plan at the replans.
"""
from __future__ import annotations

import sys
import time

from footstep_planner.runtime.planner_runtime import PlannerRuntime
import hrp3l_description as hrp
import stabilizer_runs as runs


def _arguments(argv) -> tuple:
    """Return ``(gains, driver kwargs, planner overrides, seconds)`` of ``name=value`` args."""
    gains, driver, planner, seconds = {}, {}, {}, 5.0
    for arg in argv:
        name, value = arg.split('=')
        if name == 'runtime':
            continue
        if name == 'seconds':
            seconds = float(value)
        elif name.startswith('drv.'):
            driver[name[4:]] = float(value)
        elif name.startswith('plan.'):
            planner[name[5:]] = float(value)
        else:
            gains[name] = float(value)
    return gains, driver, planner, seconds


def main(argv) -> None:
    """Run every force in every direction; print one row each."""
    forces = [float(f) for f in argv[1].split(',')]
    directions = [float(d) for d in argv[2].split(',')]
    gains, driver, planner, seconds = _arguments(argv[3:])
    model = hrp.load_model()
    kind = PlannerRuntime
    if 'runtime=swing_hold' in argv:
        from recovery_prototypes import SwingHoldRuntime as kind
    elif 'runtime=kinematic_soles' in argv:
        from recovery_prototypes import KinematicSolesRuntime as kind
    runtime = kind(runs.planner_params(**planner))
    runtime.warm_up()
    for direction in directions:
        for force in forces:
            start = time.time()
            run = runs.recovery(runtime, model, force, (direction, 0.0), True, seconds,
                                driver, **gains)
            print(f'{force:.0f} N {direction:+.0f} {argv[3:]} | {runs.summary(run)} | '
                  f'COM from the centre {run["com_from_centre_m"]:.3f} m at '
                  f'{run["com_speed_mps"]:.3f} m/s | {time.time() - start:.0f} s', flush=True)


if __name__ == '__main__':
    main(sys.argv)
