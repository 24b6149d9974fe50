# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""BridgeCore: validation, following, safety and the final command guard, on the mock."""
import math

from footstep_planner.bridge.core import BridgeCore
from footstep_planner.bridge.drivers.mock.driver import MockDriver
from footstep_planner.bridge.params import BRIDGE_PARAMS
from footstep_planner.config import resolve
from footstep_planner.types import CommandEcho, JointPlan, OutputProbe
import hrp3l_description as hrp
import msg_adapters as ma
import numpy as np
import pytest

DT = 0.001


@pytest.fixture
def core(model):
    params = resolve(BRIDGE_PARAMS, {'watchdog_timeout_s': 1.0})
    return BridgeCore(MockDriver(model=model), params, hrp.joint_limits(model))


def plan_to(target, seconds=0.3, n=31):
    q0 = hrp.standing_leg_angles()
    s = np.linspace(0.0, 1.0, n)[:, None]
    blend = 3 * s ** 2 - 2 * s ** 3  # zero velocity at both ends
    positions = q0 + blend * (target - q0)
    velocities = np.gradient(positions, seconds / (n - 1), axis=0)
    velocities[[0, -1]] = 0.0
    return JointPlan(t0_s=0.0, dt_s=seconds / (n - 1), joint_names=hrp.JOINT_NAMES,
                     positions=positions, velocities=velocities, zmp_multilink=np.zeros((n, 2)),
                     zmp_error_m=0.0, ilc_iterations=0, converged=True, feasible=True)


def knees(delta):
    q = hrp.standing_leg_angles()
    q[[3, 9]] += delta
    return q


def run(core, t0, seconds):
    t = t0
    for _ in range(int(round(seconds / DT))):
        t += DT
        core.tick(t)
    return t


def test_disarmed_bridge_ignores_valid_trajectories_and_keeps_servos_off(core):
    ok, reason = core.on_trajectory(ma.joint_plan_to_trajectory(plan_to(knees(0.2))), 0.0)
    assert not ok and 'disarmed' in reason and core.ignored == 1
    run(core, 0.0, 0.2)
    assert not core.driver.enabled
    np.testing.assert_allclose(core.driver.read_joints().positions, hrp.standing_leg_angles())


def test_a_good_trajectory_is_followed_and_held_at_its_end(core):
    core.arm(0.0)
    assert core.on_trajectory(ma.joint_plan_to_trajectory(plan_to(knees(0.2))), 0.0)[0]
    run(core, 0.0, 0.15)
    mid = core.driver.read_joints().positions[3]
    assert hrp.standing_leg_angles()[3] < mid < knees(0.2)[3]
    run(core, 0.15, 0.2)
    np.testing.assert_allclose(core.driver.read_joints().positions, knees(0.2), atol=1e-3)
    assert not core.buffer.active and core.accepted == 1


@pytest.mark.parametrize('corrupt', ['nan', 'names', 'limit', 'times'])
def test_rejected_trajectories_leave_the_current_one_running(core, corrupt):
    core.arm(0.0)
    core.on_trajectory(ma.joint_plan_to_trajectory(plan_to(knees(0.2), seconds=0.4, n=41)), 0.0)
    t = run(core, 0.0, 0.1)
    bad = ma.joint_plan_to_trajectory(plan_to(knees(-0.3)))
    if corrupt == 'nan':
        bad.points[5].positions[2] = math.nan
    elif corrupt == 'names':
        bad.joint_names[0] = 'l_elbow'
    elif corrupt == 'limit':
        bad.points[5].positions[3] = 10.0
    else:
        bad.points[5].time_from_start = bad.points[4].time_from_start
    ok, reason = core.on_trajectory(bad, t)
    assert not ok and core.rejected == 1 and core.last_rejection == reason
    run(core, t, 0.4)
    np.testing.assert_allclose(core.driver.read_joints().positions, knees(0.2), atol=1e-3)
    statuses = {s[0]: s for s in core.diagnostics(t)}
    assert statuses['hrp3l_bridge: trajectories'][3]['rejected'] == 1


def test_watchdog_holds_the_posture_on_silence_with_an_error(core):
    core.safety.watchdog_timeout_s = 0.2
    core.arm(0.0)
    core.on_trajectory(ma.joint_plan_to_trajectory(plan_to(knees(0.3), seconds=1.0, n=101)),
                       0.0)
    t = run(core, 0.0, 0.25)  # timeout 0.2 s: trips mid-trajectory
    assert core.safety.tripped and not core.buffer.active
    frozen = core.buffer.position.copy()
    run(core, t, 0.5)
    np.testing.assert_array_equal(core.buffer.position, frozen)
    assert frozen[3] < knees(0.3)[3] - 0.05  # it did not run on to the end
    watchdog = [s for s in core.diagnostics(t + 0.5) if s[0].endswith('watchdog')][0]
    assert watchdog[1] == ma.ERROR and 'interrupted' in watchdog[2]


def test_idle_silence_is_only_a_warning(core):
    core.arm(0.0)
    run(core, 0.0, 1.1)
    watchdog = [s for s in core.diagnostics(1.1) if s[0].endswith('watchdog')][0]
    assert core.safety.tripped and watchdog[1] == ma.WARN


def test_emergency_stop_freezes_and_refuses_commands_until_rearmed(core):
    core.arm(0.0)
    core.on_trajectory(ma.joint_plan_to_trajectory(plan_to(knees(0.3), seconds=0.4, n=41)), 0.0)
    t = run(core, 0.0, 0.1)
    core.emergency_stop()
    frozen = core.buffer.position.copy()
    assert not core.on_trajectory(ma.joint_plan_to_trajectory(plan_to(knees(0.1))), t)[0]
    assert not core.arm(t)[0]
    t = run(core, t, 0.2)
    np.testing.assert_array_equal(core.buffer.position, frozen)
    np.testing.assert_allclose(core.driver.read_joints().positions, frozen, atol=1e-6)
    core.disarm()
    assert not core.driver.enabled
    assert core.arm(t)[0] and core.driver.enabled


def test_pushes_are_bounded_and_reach_the_mock(core):
    ok, message = core.push([5000.0, 0.0, 0.0])
    assert not ok and 'max_force' in message
    assert not core.push([np.nan, 0.0, 0.0])[0]
    assert core.push([100.0, 0.0, 0.0])[0]
    core.arm(0.0)
    run(core, 0.0, 0.05)
    assert core.driver.read_estimate()[0].velocity[0] > 0.0


def test_the_tick_measures_itself(core):
    run(core, 0.0, 0.05)
    tick = [s for s in core.diagnostics(0.05) if s[0].endswith('tick')][0][3]
    assert tick['ticks'] == 50 and 0.0 < tick['work_p50_us'] <= tick['work_max_us']


@pytest.mark.parametrize('shape', ['jump', 'dense'])
def test_no_command_moves_a_joint_faster_than_its_velocity_limit(core, shape):
    """
    Slow a trajectory that asks for 1 rad at once to the velocity limit, and still reach it.

    Positions only, one point at t = 0 or in half a millisecond: slowed at the motor.
    """
    vmax = core.velocity_limits
    core.arm(0.0)
    target = knees(1.0)
    q0 = hrp.standing_leg_angles()
    if shape == 'jump':
        plan = JointPlan(t0_s=0.0, dt_s=0.005, joint_names=hrp.JOINT_NAMES,
                         positions=target[None, :], velocities=np.zeros((1, 12)),
                         zmp_multilink=np.zeros((1, 2)), zmp_error_m=0.0, ilc_iterations=0,
                         converged=True, feasible=True)
    else:
        plan = JointPlan(t0_s=0.0, dt_s=0.0005, joint_names=hrp.JOINT_NAMES,
                         positions=np.stack([q0, target]), velocities=np.zeros((2, 12)),
                         zmp_multilink=np.zeros((2, 2)), zmp_error_m=0.0, ilc_iterations=0,
                         converged=True, feasible=True)
    msg = ma.joint_plan_to_trajectory(plan)
    for p in msg.points:
        p.velocities = []
    assert core.on_trajectory(msg, 0.0)[0]
    t, last, fastest = 0.0, q0.copy(), 0.0
    for _ in range(200):
        t += DT
        core.tick(t)
        cmd = core._command.copy()
        fastest = max(fastest, float(np.max(np.abs(cmd - last) / vmax)) / DT)
        last = cmd
    assert fastest <= 1.0 + 1e-9            # never above the limit ...
    assert fastest > 0.99                   # ... but at it while catching up
    assert core.rate_limited > 0
    np.testing.assert_allclose(core._command, target, atol=1e-9)   # 1 rad in < 0.2 s


def test_state_samples_are_stamped_and_an_estimate_may_be_missing(core, monkeypatch):
    samples = core.state_samples(12.5)
    assert len(samples) == 6 and all(s.stamp_s == 12.5 for s in samples)
    monkeypatch.setattr(core.driver, 'read_estimate', lambda: None)
    joints, left, right, imu, com, zmp = core.state_samples(13.0)
    assert com is None and zmp is None and joints.stamp_s == imu.stamp_s == 13.0


def _probe_status(core):
    return next(s for s in core.diagnostics(0.0) if s[0].endswith('output probes'))


def test_a_probe_is_echoed_at_once_even_disarmed_and_moves_nothing(core):
    echo, reason = core.on_probe(ma.probe_to_time_reference(OutputProbe(41.5)), 41.55)
    assert reason == '' and echo.source == 'output_probe'
    assert echo.stamp_s == 41.55 and echo.trajectory_stamp_s == pytest.approx(41.5, abs=1e-9)
    assert core.probes_echoed == 1 and core.accepted == core.ignored == 0
    assert not core.buffer.active and not core.driver.enabled
    assert _probe_status(core)[1] == ma.OK


def test_a_malformed_probe_is_refused_counted_and_reported(core):
    bad = ma.echo_to_time_reference(CommandEcho(1.0, 1.0))   # a trajectory's echo
    echo, reason = core.on_probe(bad, 2.0)
    assert echo is None and 'output_probe' in reason
    name, level, message, values = _probe_status(core)
    assert level == ma.WARN and message == reason
    assert values['refused'] == 1 and values['echoed'] == 0


def test_after_an_executor_stall_the_simulated_robot_keeps_the_clock_s_time(core):
    # a late tick hands the mock the whole stall (up to max_step_s), so its physics runs
    # on the clock's time and a loaded machine does not make the robot lag its commands
    core.arm(0.0)
    t = run(core, 0.0, 0.1)
    sim0 = core.driver.time_s
    core.tick(t + 0.06)                    # 60 ms without a tick
    assert core.driver.time_s - sim0 == pytest.approx(0.06, abs=1e-9)
    core.tick(t + 0.06 + core.params['max_step_s'] + 0.5)   # past the bound: cut to it
    assert core.driver.time_s - sim0 == pytest.approx(0.06 + core.params['max_step_s'],
                                                      abs=1e-9)
