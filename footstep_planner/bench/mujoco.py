# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Benchmark of the MuJoCo driver's 1 kHz control period beside bare ``mj_step``.

Figures (medians and p99 over many calls, us), all measured in the same run:

- ``mj_step_us``: MuJoCo's bare physics step of the generated model (the baseline);
- ``driver_step_us``: ``MujocoDriver.step(0.001)`` holding the standing posture: servo
  setpoint, physics, ``mj_forward`` for the sensors, and the state estimator;
- ``sensors_us``: reading the joints, both force sensors and the IMU;
- ``estimator_us``: one ``KinematicEstimator.update`` on those readings;
- ``driver_step_ratio_vs_mj_step``: the driver's median over the bare step's, and
  ``real_time_factor``: 1 ms over the driver's median step.

Run it alone with ``python -m footstep_planner.bench.mujoco [--quick]``.
"""
from __future__ import annotations

import sys

from footstep_planner.bench.stats import summarize_us, time_calls

PERIOD_S = 0.001


def run(quick: bool = False) -> dict:
    """
    Time the MuJoCo driver's control period and its parts.

    Args:
        quick: fewer runs (a smoke test).

    Returns:
        ``{'mujoco': {figure: value}}`` with the figures of the module docstring.

    """
    from footstep_planner.bridge.drivers.mujoco.driver import MujocoDriver
    import hrp3l_description as hrp
    import mujoco

    runs = 300 if quick else 5000
    driver = MujocoDriver()
    driver.enable()
    posture = hrp.standing_leg_angles()

    def control_period():
        driver.write_positions(posture)
        driver.step(PERIOD_S)

    step = time_calls(control_period, runs)
    bare_data = mujoco.MjData(driver.model)
    bare_data.qpos[:] = driver.data.qpos
    bare_data.ctrl[:] = driver.data.ctrl
    bare = time_calls(lambda: mujoco.mj_step(driver.model, bare_data), runs)

    def read_sensors():
        return driver.read_joints(), driver.read_wrenches(), driver.read_imu()

    sensors = time_calls(read_sensors, runs)
    readings = read_sensors()
    estimator = time_calls(lambda: driver.estimator.update(*readings), runs)
    out: dict = {'mj_step_us': summarize_us(bare), 'driver_step_us': summarize_us(step),
                 'sensors_us': summarize_us(sensors), 'estimator_us': summarize_us(estimator)}
    median_step = out['driver_step_us']['median']
    out['driver_step_ratio_vs_mj_step'] = median_step / out['mj_step_us']['median']
    out['real_time_factor'] = PERIOD_S * 1e6 / median_step
    out['stood'] = not driver.fallen
    return {'mujoco': out}


def main(argv=None) -> int:
    """Print the figures of :func:`run` (``--quick``: fewer runs)."""
    import json
    args = sys.argv[1:] if argv is None else argv
    print(json.dumps(run(quick='--quick' in args), indent=2))
    return 0


if __name__ == '__main__':
    sys.exit(main())
