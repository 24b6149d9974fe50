# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Offered QoS profiles as rosbag2 writes them in ``metadata.yaml`` (version 9) and MCAP.

rosbag2 v8 wrote the rmw policies as integers, v9 writes their names and durations as
``{sec, nsec}``; the writer writes v9, and the reader accepts both, from ``metadata.yaml``
or from an MCAP channel's ``offered_qos_profiles`` metadata (YAML text).
"""
from __future__ import annotations

import yaml

# rmw's "infinite" duration as rosbag2 v9 spells it: INT64_MAX ns split in sec/nsec.
_INFINITE_NS = 2 ** 63 - 1


def _duration_dict(nanoseconds: int) -> dict:
    ns = int(nanoseconds)
    return {'sec': ns // 1_000_000_000, 'nsec': ns % 1_000_000_000}


# rosbag2 v8 wrote the rmw enum values as integers; v9 writes the names. Map both to names.
_QOS_NAMES = {
    'history': {0: 'system_default', 1: 'keep_last', 2: 'keep_all', 3: 'unknown'},
    'reliability': {0: 'system_default', 1: 'reliable', 2: 'best_effort', 3: 'unknown',
                    4: 'best_available'},
    'durability': {0: 'system_default', 1: 'transient_local', 2: 'volatile', 3: 'unknown',
                   4: 'best_available'},
    'liveliness': {0: 'system_default', 1: 'automatic', 3: 'manual_by_topic', 4: 'unknown',
                   5: 'best_available'},
}


def qos_to_dict(profile) -> dict:
    """
    Return one offered QoS profile in rosbag2 v9 form.

    Args:
        profile: an ``rclpy.qos.QoSProfile``, or a dict as found in a v8 or v9 bag (integer
            or named policies).

    Returns:
        The v9 dict, keys in rosbag2's order (durations as ``{sec, nsec}``).

    """
    if isinstance(profile, dict):
        out: dict = {}
        for key in ('history', 'reliability', 'durability', 'liveliness'):
            value = profile.get(key, 'system_default')
            out[key] = _QOS_NAMES[key].get(value, 'unknown') if isinstance(value, int) \
                else str(value).lower()
        out['depth'] = int(profile.get('depth', 0))
        for key in ('deadline', 'lifespan', 'liveliness_lease_duration'):
            value = profile.get(key) or {'sec': 0, 'nsec': 0}
            out[key] = {'sec': int(value.get('sec', 0)), 'nsec': int(value.get('nsec', 0))}
        out['avoid_ros_namespace_conventions'] = bool(
            profile.get('avoid_ros_namespace_conventions', False))
    else:  # rclpy QoSProfile: policies are enums, durations rclpy Durations
        out = {
            'history': profile.history.name.lower(),
            'depth': int(profile.depth),
            'reliability': profile.reliability.name.lower(),
            'durability': profile.durability.name.lower(),
            'deadline': _duration_dict(profile.deadline.nanoseconds),
            'lifespan': _duration_dict(profile.lifespan.nanoseconds),
            'liveliness': profile.liveliness.name.lower(),
            'liveliness_lease_duration': _duration_dict(
                profile.liveliness_lease_duration.nanoseconds),
            'avoid_ros_namespace_conventions': bool(profile.avoid_ros_namespace_conventions),
        }
    order = ('history', 'depth', 'reliability', 'durability', 'deadline', 'lifespan',
             'liveliness', 'liveliness_lease_duration', 'avoid_ros_namespace_conventions')
    return {k: out[k] for k in order}


def default_qos() -> dict:
    """Return what an rclpy publisher with depth 10 offers: reliable, volatile, keep last 10."""
    return qos_to_dict({'history': 'keep_last', 'depth': 10, 'reliability': 'reliable',
                        'durability': 'volatile', 'liveliness': 'automatic',
                        'deadline': _duration_dict(_INFINITE_NS),
                        'lifespan': _duration_dict(_INFINITE_NS),
                        'liveliness_lease_duration': _duration_dict(_INFINITE_NS)})


def parse_qos(value) -> list:
    """
    Return offered QoS profiles as v9 dicts; [] if unreadable (they are only a hint).

    Args:
        value: as found in ``metadata.yaml`` (a v9 list, or older YAML text) or in MCAP
            channel metadata (YAML text).

    """
    try:
        items = yaml.safe_load(value) if isinstance(value, str) else value
        return [qos_to_dict(p) for p in items or []]
    except Exception:  # malformed QoS text never stops reading the messages
        return []
