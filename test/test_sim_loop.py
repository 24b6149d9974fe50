"""SimulatedRobotLoop: the bridge, the mock and the planner on one simulated clock."""
import pytest

from footstep_planner.runtime import PlannerRuntime
from footstep_planner.sim_loop import SimulatedRobotLoop


@pytest.fixture(scope='module')
def runtime():
    rt = PlannerRuntime()
    rt.warm_up()
    return rt


def test_standing_loop_feeds_every_input_and_the_planner_stays_quiet(runtime):
    runtime.reset()
    loop = SimulatedRobotLoop(runtime)
    loop.arm(50.0)
    for k in range(30):
        sensors, res = loop.step(50.0 + k * 1e-3)
        assert not res.replanned
    assert [t for t, _ in sensors] == ['/joint_states', '/lfsensor', '/rfsensor', '/imu',
                                       '/com_state', '/zmp']
    assert runtime.diagnostics(50.03)['inputs_ok']
    assert loop.core.accepted == 0


def test_a_push_reaches_the_planner_and_its_trajectory_the_bridge(runtime):
    runtime.reset()
    loop = SimulatedRobotLoop(runtime)
    loop.arm(60.0)
    replanned_at = None
    for k in range(400):
        t = 60.0 + k * 1e-3
        if k == 10:
            loop.push([597.0, 0.0, 0.0])
        _, res = loop.step(t)
        if res.replanned and replanned_at is None:
            replanned_at = t
    assert replanned_at is not None and replanned_at > 60.01
    assert loop.core.accepted >= 1 and loop.core.rejected == 0


def test_a_refused_push_is_an_error():
    loop = SimulatedRobotLoop(PlannerRuntime())
    with pytest.raises(RuntimeError, match='push refused'):
        loop.push([float('nan'), 0.0, 0.0])
