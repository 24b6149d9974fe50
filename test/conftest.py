# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Shared test set-up: each test run gets its own ROS domain, discovery stays on localhost."""
import os
import random

import pytest

# Before any rclpy import: this run must not see, or be seen by, any other run on the machine.
os.environ.setdefault('ROS_DOMAIN_ID', str(random.SystemRandom().randint(1, 200)))
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.setdefault('RCUTILS_LOGGING_BUFFERED_STREAM', '1')
#: Fast DDS maps a domain to UDP ports: above 232 the ports overflow and the run died silently
MAX_ROS_DOMAIN_ID = 232
if not os.environ['ROS_DOMAIN_ID'].isdigit() or \
        int(os.environ['ROS_DOMAIN_ID']) > MAX_ROS_DOMAIN_ID:
    raise pytest.UsageError(f"ROS_DOMAIN_ID={os.environ['ROS_DOMAIN_ID']!r}: the tests need a "
                            f'domain in 0..{MAX_ROS_DOMAIN_ID} (Fast DDS)')


@pytest.fixture(scope='module')
def model():
    """Return a fresh Pinocchio model of HRP3L-JSK, one per test module (tests may modify it)."""
    import hrp3l_description as hrp
    return hrp.load_model()


@pytest.fixture(scope='module')
def planner():
    """Return a FootPlacementPlanner with the node's parameter file, compiled and warm."""
    from footstep_planner.optimizer.planner import FootPlacementPlanner
    planner = FootPlacementPlanner.from_yaml()
    planner.warm_up()
    return planner


@pytest.fixture
def pushed_state(planner):
    """
    Return a factory of pushed states: standing on both feet at the nominal width.

    ``pushed_state(vel, com=(0.03, 0.0), t=2.0, offset=(0.0, 0.0), contacts=(True, True))``:
    the COM just past the 0.03 m trigger with velocity ``vel`` (m/s), the ZMP and the soles
    around ``offset`` (m), at time ``t`` (s).
    """
    from footstep_planner.optimizer.planner import PlannerState
    width_m = planner.params['limits.nominal_width_m']

    def make(vel, com=(0.03, 0.0), t=2.0, offset=(0.0, 0.0), contacts=(True, True)):
        ox, oy = offset
        return PlannerState(zmp=(ox, oy), com=(com[0] + ox, com[1] + oy), com_vel=vel,
                            left_sole=(ox, oy + width_m / 2), right_sole=(ox, oy - width_m / 2),
                            time_s=t, left_contact=contacts[0], right_contact=contacts[1])
    return make


@pytest.fixture(scope='module')
def warm_runtime():
    """Return a PlannerRuntime with the default parameters, compiled and warm (one a module)."""
    from runtime_ticks import warmed_runtime
    return warmed_runtime()


@pytest.fixture
def runtime(warm_runtime):
    """Return the module's warm PlannerRuntime, standing and without inputs (each test)."""
    from runtime_ticks import fresh
    return fresh(warm_runtime)
