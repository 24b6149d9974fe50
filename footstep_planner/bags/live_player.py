# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Publish a bag on DDS at its recorded pace, with ``/clock`` (``replay BAG --live``).

For a planner node running elsewhere, like ``ros2 bag play --clock``. Messages are
published raw (the stored CDR bytes, never decoded) at their log time scaled by ``rate``,
on their recorded topic names after ``remap``, with the QoS their publishers offered when
they were recorded. ``/clock`` (rosgraph_msgs/Clock) carries the bag time at ``clock_hz``
so a node with ``use_sim_time:=true`` runs on the recording's clock; a ``/clock`` recorded
in the bag is not replayed over it.
"""
from __future__ import annotations

import time

from footstep_planner.bags import typesupport

CLOCK_TOPIC = '/clock'
#: the longest wait for matching subscriptions before playing anyway (s)
MATCH_TIMEOUT_S = 60.0


def _qos_for(profiles):
    """
    Return a publisher QoS like the recorded publisher's.

    Reliable and volatile with depth 10 where the bag does not say.
    """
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
              clock_hz: float = 100.0, start_delay_s: float = 1.0,
              wait_matching_subscriptions: int = 0, progress=None) -> dict:
    """
    Publish every readable message of ``reader`` on DDS at its recorded pace, with ``/clock``.

    Ctrl-C stops it (``interrupted`` in the result); the publishers wait for their last
    messages to be acknowledged before the node goes.

    Args:
        reader: the open ``BagReader``.
        remap: recorded topic -> topic to publish on.
        rate: bag seconds per wall-clock second.
        clock_hz: rate of ``/clock`` in bag time (Hz).
        start_delay_s: wait for subscribers to discover the publishers first (s).
        wait_matching_subscriptions: before playing, also wait until every bag topic has
            at least this many matched subscriptions (as ``ros2 topic pub -w``), up to
            ``MATCH_TIMEOUT_S``; topics still short of them are listed in ``unmatched``.
        progress: called with the fraction of the bag's time span played, or None.

    Returns:
        Plain data: ``bag``, ``messages``, ``published`` and ``skipped`` per topic,
        ``damage``, ``wall_time_s`` (s), ``interrupted``, ``unmatched`` (topics that had
        fewer matched subscriptions than asked when playing began) and ``match_wait_s`` (s).

    """
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    remap = dict(remap or {})
    result: dict = {'bag': str(reader.path), 'messages': 0, 'published': {}, 'skipped': {},
                    'damage': [], 'wall_time_s': 0.0, 'interrupted': False,
                    'unmatched': [], 'match_wait_s': 0.0}
    context = rclpy.Context()
    # args=[]: the CLI's own argv (e.g. --remap A:=B) must not reach rcl as ROS arguments
    rclpy.init(args=[], context=context, signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node('footstep_planner_player', context=context)
    try:
        publishers = _bag_publishers(node, reader, remap, result['skipped'])
        clock_pub = _clock_publisher(node)
        time.sleep(start_delay_s)  # let subscribers discover the new publishers
        result['unmatched'], result['match_wait_s'] = _wait_for_matches(
            publishers, wait_matching_subscriptions)
        wall0 = time.monotonic()
        try:
            _play(reader, publishers, clock_pub, remap, rate, clock_hz, progress, result)
        except KeyboardInterrupt:
            result['interrupted'] = True
        result['wall_time_s'] = time.monotonic() - wall0
        _wait_for_acks(list(publishers.values()) + [clock_pub])
        if progress is not None:
            progress(1.0)
        result['damage'] = [str(d) for d in reader.damage]
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)
    return result


def _bag_publishers(node, reader, remap: dict, skipped: dict) -> dict:
    """Create a publisher per playable topic (recorded name -> publisher); note the others."""
    publishers = {}
    for name, info in reader.topics.items():
        if name == CLOCK_TOPIC:
            skipped[name] = "replaced by the player's own /clock"
            continue
        if info.problem or not typesupport.is_installed(info.type_name):
            skipped[name] = info.problem or f'{info.type_name} not installed'
            continue
        publishers[name] = node.create_publisher(
            typesupport.message_class(info.type_name), remap.get(name, name),
            _qos_for(info.offered_qos_profiles))
    return publishers


def _clock_publisher(node):
    """Create the ``/clock`` publisher (reliable, depth 1)."""
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rosgraph_msgs.msg import Clock
    return node.create_publisher(
        Clock, CLOCK_TOPIC, QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE))


def _play(reader, publishers: dict, clock_pub, remap: dict, rate: float, clock_hz: float,
          progress, result: dict) -> None:
    """Publish the messages at their log time over ``rate``, ``/clock`` ticking between them."""
    from rosgraph_msgs.msg import Clock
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

    published = result['published']
    for raw in reader.messages(topics=list(publishers)):
        while next_clock_ns <= raw.log_time_ns:
            wait_until(next_clock_ns)
            clock_msg.clock.sec, clock_msg.clock.nanosec = divmod(next_clock_ns, 10**9)
            clock_pub.publish(clock_msg)
            next_clock_ns += clock_period_ns
        wait_until(raw.log_time_ns)
        publishers[raw.topic].publish(raw.data)
        result['messages'] += 1
        name = remap.get(raw.topic, raw.topic)
        published[name] = published.get(name, 0) + 1
        if progress is not None and result['messages'] % 500 == 0:
            progress((raw.log_time_ns - first_ns) / span_ns)


def _wait_for_matches(publishers: dict, wanted: int) -> tuple:
    """
    Wait until every publisher has ``wanted`` matched subscriptions, or the timeout.

    Returns:
        The topics still short of them (sorted) and the time waited (s).

    """
    t0 = time.monotonic()
    if wanted <= 0:
        return [], 0.0
    while True:
        short = sorted(pub.topic_name for pub in publishers.values()
                       if pub.get_subscription_count() < wanted)
        waited_s = time.monotonic() - t0
        if not short or waited_s >= MATCH_TIMEOUT_S:
            return short, waited_s
        time.sleep(0.01)


def _wait_for_acks(publishers: list) -> None:
    """
    Wait (up to 1 s each) until reliable subscribers acknowledged the last messages.

    Leaving at once would drop the messages still in flight for them, as ``ros2 bag play
    --wait-for-all-acked`` avoids.
    """
    from rclpy.duration import Duration
    for pub in publishers:
        pub.wait_for_all_acked(Duration(seconds=1.0))
