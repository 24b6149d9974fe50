# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Offered QoS profiles as rosbag2 stores them, and read back."""
from footstep_planner.bags.qos import default_qos, parse_qos, qos_to_dict
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy


def test_a_profile_written_reads_back_the_same():
    profile = QoSProfile(depth=7, reliability=ReliabilityPolicy.BEST_EFFORT,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    stored = qos_to_dict(profile)
    assert parse_qos([stored]) == [stored]
    assert stored['depth'] == 7
    assert stored['reliability'] == 'best_effort'
    assert stored['durability'] == 'transient_local'


def test_the_default_is_reliable_and_volatile():
    assert default_qos()['reliability'] == 'reliable'
    assert default_qos()['durability'] == 'volatile'


def test_unreadable_profiles_are_only_a_hint():
    assert parse_qos('{not: [yaml') == []
    assert parse_qos(None) == []
