# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The estimator when the feet slide and fly: the paper's push with the planner's recovery.

The chain of ``stabilizer_runs.recovery`` (planner runtime, bridge, MuJoCo robot with the
stabiliser), with config/planner_mujoco.yaml's deterministic whole-body work so that the run
is the same on every machine load, and the run of that note's first table (the packaged
0.03 m plan tolerance, the swing foot not placed in the world). Pushed forward (597 N,
0.1 s), the feet bounce, leave the floor and slide by centimetres before the robot falls.
Two estimators beside the driver's read the same sensors: the one that trusts every loaded
foot (``slip_ratio`` inf) and the default one. Judged against MuJoCo's own COM while the
waist tilts < 10 deg. Figures: doc/design/mujoco_recovery.md.
"""
from footstep_planner.bridge.estimator import KinematicEstimator
from footstep_planner.runtime.planner_runtime import PlannerRuntime
import hrp3l_description as hrp
import pytest
import stabilizer_runs as runs


@pytest.fixture(scope='module')
def forward_run():
    model = hrp.load_model()
    runtime = PlannerRuntime(runs.planner_params(**{'trigger.plan_tolerance_m': 0.03}))
    runtime.warm_up()
    shadows = {'trusting': KinematicEstimator(model=model, slip_ratio=float('inf')),
               'default': KinematicEstimator(model=model)}
    run = runs.recovery(runtime, model, 597.0, (1.0, 0.0), True, seconds=1.5,
                        shadows=shadows, swing_world_weight=0.0, unloaded_ankle_return_s=1e3)
    return run, shadows


def test_in_the_push_run_the_feet_slide_and_leave_the_floor(forward_run):
    run, shadows = forward_run
    assert run['slip_m'] > 0.03               # true soles moved while loaded (m)
    assert run['airborne_ms'] > 20            # both feet off the floor (ms)
    assert shadows['default'].flight_updates > 20
    assert shadows['default'].slip_updates > 20
    assert shadows['trusting'].slip_updates == 0


def test_re_placing_sliding_and_landing_soles_keeps_the_com_within_3_cm(forward_run):
    errors = forward_run[0]['shadow_error_max_m']
    assert errors['trusting'] > 0.1, errors   # soles kept where they were last placed
    assert errors['default'] < 0.03, errors
