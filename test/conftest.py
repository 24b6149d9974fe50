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


@pytest.fixture(scope='module')
def model():
    """Return a fresh Pinocchio model of HRP3L-JSK, one per test module (tests may modify it)."""
    import hrp3l_description as hrp
    return hrp.load_model()
