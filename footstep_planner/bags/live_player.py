# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""``footstep-planner replay BAG --live``: publish a bag on DDS at its recorded pace, with
``/clock``, for a planner node running elsewhere (like ``ros2 bag play --clock``).

Messages are published raw (the stored CDR bytes, never decoded) at their log time scaled
by ``rate``, on their recorded topic names after ``remap``, with the QoS their publishers
offered when they were recorded. ``/clock`` (rosgraph_msgs/Clock) carries the bag time at
``clock_hz`` so a node with ``use_sim_time:=true`` runs on the recording's clock; a
``/clock`` recorded in the bag is not replayed over it.
"""
from __future__ import annotations

import time

from footstep_planner.bags import typesupport

CLOCK_TOPIC = '/clock'


def _qos_for(profiles):
    """Publish QoS like the recorded publisher's (reliable + volatile, depth 10 if the
    bag does not say)."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    profile = profiles[0] if profiles else {}
    reliable = profile.get('reliability', 'reliable') != 'best_effort'
    latched = profile.get('durability', 'volatile') == 'transient_local'
    return QoSProfile(depth=max(int(profile.get('depth', 10) or 10), 1),
                      reliability=ReliabilityPolicy.RELIABLE if reliable
                      else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if latched
                      else DurabilityPolicy.VOLATILE)


def play_live(reader, *, remap: dict | None = None, rate: float = 1.0,
              clock_hz: float = 100.0, start_delay_s: float = 1.0, progress=None) -> dict:
    """
    Publish every readable message of ``reader``; returns counts as plain data.

    Ctrl-C stops it (``interrupted`` in the result).
    """
    import rclpy
    from rclpy.duration import Duration
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rclpy.signals import SignalHandlerOptions
    from rosgraph_msgs.msg import Clock

    remap = dict(remap or {})
    result = {'bag': str(reader.path), 'messages': 0, 'published': {}, 'skipped': {},
              'damage': [], 'wall_time_s': 0.0, 'interrupted': False}
    context = rclpy.Context()
    # args=[]: the CLI's own argv (e.g. --remap A:=B) must not reach rcl as ROS arguments
    rclpy.init(args=[], context=context, signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node('footstep_planner_player', context=context)
    try:
        publishers = {}
        for name, info in reader.topics.items():
            if name == CLOCK_TOPIC:
                result['skipped'][name] = 'replaced by the player\'s own /clock'
                continue
            if info.problem or not typesupport.is_installed(info.type_name):
                result['skipped'][name] = info.problem or f'{info.type_name} not installed'
                continue
            publishers[name] = node.create_publisher(
                typesupport.message_class(info.type_name), remap.get(name, name),
                _qos_for(info.offered_qos_profiles))
        clock_pub = node.create_publisher(
            Clock, CLOCK_TOPIC, QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE))
        time.sleep(start_delay_s)  # let subscribers discover the new publishers
        first_ns, last_ns = reader.time_range_ns()
        span_ns = max(last_ns - first_ns, 1)
        clock_period_ns = int(1e9 / clock_hz)
        next_clock_ns = first_ns
        clock_msg = Clock()
        wall0 = time.monotonic()

        def wait_until(t_ns):
            delay = (t_ns - first_ns) * 1e-9 / rate - (time.monotonic() - wall0)
            if delay > 0:
                time.sleep(delay)

        try:
            for raw in reader.messages(topics=list(publishers)):
                while next_clock_ns <= raw.log_time_ns:
                    wait_until(next_clock_ns)
                    clock_msg.clock.sec, clock_msg.clock.nanosec = divmod(next_clock_ns,
                                                                          10**9)
                    clock_pub.publish(clock_msg)
                    next_clock_ns += clock_period_ns
                wait_until(raw.log_time_ns)
                publishers[raw.topic].publish(raw.data)
                result['messages'] += 1
                name = remap.get(raw.topic, raw.topic)
                result['published'][name] = result['published'].get(name, 0) + 1
                if progress is not None and result['messages'] % 500 == 0:
                    progress((raw.log_time_ns - first_ns) / span_ns)
        except KeyboardInterrupt:
            result['interrupted'] = True
        result['wall_time_s'] = time.monotonic() - wall0
        # the last messages may still be in flight: leaving now would drop them for
        # reliable subscribers (as ros2 bag play --wait-for-all-acked avoids)
        for pub in list(publishers.values()) + [clock_pub]:
            pub.wait_for_all_acked(Duration(seconds=1.0))
        if progress is not None:
            progress(1.0)
        result['damage'] = [str(d) for d in reader.damage]
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)
    return result
