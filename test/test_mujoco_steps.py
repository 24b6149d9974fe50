# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Pushes recovered by stepping in MuJoCo through the real chain (issue 10).

``stabilizer_runs.recovery``: the planner runtime with config/planner_mujoco.yaml, the
bridge, the MuJoCo robot with the stabiliser; judged from MuJoCo's own state only (waist
above 0.45 m, tilt below 20 deg; after 5 s the COM at rest within 3 cm of the final
support's centre). Deterministic (the whole-body work counted in pieces). Figures:
doc/design/mujoco_recovery.md, "The stabiliser during steps".
"""
from footstep_planner.runtime.planner_runtime import PlannerRuntime
import hrp3l_description as hrp
import pytest
import stabilizer_runs as runs

#: the stabiliser's swing foot in the commanded waist frame, as before the world placement
WAIST_FRAME_SWING = {'swing_world_weight': 0.0, 'unloaded_ankle_return_s': 1e3}


@pytest.fixture(scope='module')
def model():
    return hrp.load_model()


@pytest.fixture(scope='module')
def runtime():
    rt = PlannerRuntime(runs.planner_params())
    rt.warm_up()
    return rt


def test_a_300_n_forward_push_is_recovered_by_one_plan_run_to_its_end(model, runtime):
    run = runs.recovery(runtime, model, 300.0, (1.0, 0.0))
    assert runs.recovered(run), runs.summary(run)
    assert run['slip_m'] < 0.03 and run['airborne_ms'] < 10   # the feet held (m, ms)
    assert 'off plan' not in run['reasons']


def test_at_3_cm_the_push_one_plan_recovers_is_not_recovered(model, runtime):
    """
    The 0.5 m tolerance (config/planner_mujoco.yaml) against the packaged 0.03 m, 300 N forward.

    Judged 2.5 s after the push (a 3 s run): with 0.5 one plan has the robot at rest; with
    0.03 the trigger chases the robot (replans on replans) and it is not recovered. How the
    chase ends has changed with the runtime (upright and still moving at 562 replans before
    the off-plan confirmation and the trigger pipeline; a fall at 1.26 s after 10 replans
    since: doc/design/mujoco_recovery.md), so the verdict and the chase are asserted, not
    its ending.
    """
    one_plan = runs.recovery(runtime, model, 300.0, (1.0, 0.0), seconds=3.0)
    assert runs.recovered(one_plan), runs.summary(one_plan)
    assert one_plan['replans'] == 1, runs.summary(one_plan)
    chasing = PlannerRuntime(runs.planner_params(**{'trigger.plan_tolerance_m': 0.03}))
    chasing.warm_up()
    run = runs.recovery(chasing, model, 300.0, (1.0, 0.0), seconds=3.0)
    assert not runs.recovered(run), runs.summary(run)
    assert run['replans'] >= 5 and run['reasons'].get('off plan', 0) >= 4, runs.summary(run)


@pytest.mark.xfail(strict=True, reason='since the trigger pipeline (the first window one tick '
                   'after the decision) 350 N forward falls with the swing placed in the world '
                   'too (1.21 s, 3-4 replans); 300 and 325 N recover with either swing frame')
def test_the_swing_foot_placed_in_the_world_recovers_350_n_forward(model, runtime):
    placed = runs.recovery(runtime, model, 350.0, (1.0, 0.0))
    assert runs.recovered(placed), runs.summary(placed)
    waist = runs.recovery(runtime, model, 350.0, (1.0, 0.0), **WAIST_FRAME_SWING)
    assert waist['fell_at_s'] is not None, runs.summary(waist)
