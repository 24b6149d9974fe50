# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``footstep-planner record OUT [topics...]``: record live topics to a rosbag2 MCAP bag.

Like ``ros2 bag record -s mcap`` for the topics we need (all topics if none are named),
without a full ROS install: raw (serialised) subscriptions, so messages are stored exactly
as they came off the wire, never decoded; each topic's type is discovered from the graph
when its first publisher appears, and its subscription QoS adapted to what the publishers
offer, as rosbag2 does (reliable only if every publisher is; transient-local likewise).
Log time is the DDS receive time, publish time the sender's source timestamp. Messages
are taken by polling the subscriptions in batches rather than through an executor, which
costs a fraction of the core time at 1 kHz topics (figures in the design note
doc/design/bags_demo.md): the demo's cores are needed for the bridge and the planner.

Ctrl-C (SIGINT) or SIGTERM stops it cleanly: the bag is flushed and closed (summary,
metadata.yaml) before exit. The bag is also flushed every second, so a crash loses at
most about a second.
"""
from __future__ import annotations

import signal
import sys
import time

from footstep_planner.bags.replay_inputs import absolute
from footstep_planner.exceptions import BagError

DISCOVERY_PERIOD_S = 0.2
FLUSH_PERIOD_S = 1.0
POLL_PERIOD_S = 0.002
DEPTH = 200  # 1 kHz topics: 0.2 s of room while the recorder writes or waits


def add_arguments(parser) -> None:
    parser.add_argument('out', help='bag directory to create')
    parser.add_argument('topics', nargs='*', help='topics to record (default: all)')
    parser.add_argument('--duration', type=float, default=None, metavar='S',
                        help='stop after S seconds (default: until Ctrl-C / SIGTERM)')
    parser.add_argument('--max-bag-size', type=int, default=None, metavar='BYTES',
                        help='split the bag into files of about this size')
    parser.add_argument('--quiet', action='store_true', help='no progress messages')


def adapted_qos(publishers):
    """Subscription QoS that matches every offered publisher QoS (rosbag2's rule)."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
    reliable = bool(publishers) and all(
        p.qos_profile.reliability == ReliabilityPolicy.RELIABLE for p in publishers)
    latched = bool(publishers) and all(
        p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in publishers)
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=DEPTH,
                      reliability=ReliabilityPolicy.RELIABLE if reliable
                      else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if latched
                      else DurabilityPolicy.VOLATILE)


class Recorder:
    """Subscribes (raw) to topics as they are discovered and writes what arrives."""

    def __init__(self, node, writer, topics, log=None) -> None:
        self.node, self.writer = node, writer
        self.wanted = [absolute(t) for t in topics] or None   # None: everything
        self.subscriptions: dict = {}
        self.skipped: dict = {}
        self.log = log or (lambda text: None)

    def discover(self) -> None:
        from footstep_planner.bags import typesupport
        for name, types in self.node.get_topic_names_and_types():
            if name in self.subscriptions or name in self.skipped:
                continue
            if self.wanted is not None and name not in self.wanted:
                continue
            type_name = types[0]
            try:
                cls = typesupport.message_class(type_name)
                typesupport.message_definition(type_name)
            except typesupport.UnknownTypeError as exc:
                self.skipped[name] = str(exc)
                self.log(f'not recording {name}: {exc}')
                continue
            publishers = self.node.get_publishers_info_by_topic(name)
            if not publishers:
                continue  # only subscribers so far: wait for a publisher's QoS
            self.writer.add_topic(name, type_name,
                                  offered_qos_profiles=[p.qos_profile for p in publishers])
            self.subscriptions[name] = self.node.create_subscription(
                cls, name, self._callback(name), adapted_qos(publishers), raw=True)
            self.log(f'recording {name} ({type_name})')

    def _callback(self, name):
        write = self.writer.write

        def callback(data, info):
            log_ns = info.get('received_timestamp') or time.time_ns()
            write(name, data, log_ns, info.get('source_timestamp') or log_ns)
        return callback

    def drain(self) -> int:
        """
        Take every message waiting in every subscription, through its own callback.

        An executor would do the same one message per wait-set rebuild, which at several
        1 kHz topics costs most of a core; the receive timestamps come from DDS either way,
        so polling adds no error to log times.

        Returns:
            How many messages were taken.

        """
        taken = 0
        for sub in self.subscriptions.values():
            while True:
                with sub.handle:
                    item = sub.handle.take_message(sub.msg_type, True)
                if item is None:
                    break
                sub.callback(*item)
                taken += 1
        return taken

    def missing(self) -> list:
        return [t for t in self.wanted or () if t not in self.subscriptions]


def run(args) -> int:
    from footstep_planner.bags.writer import BagWriter
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    def log(text):
        if not args.quiet:
            print(f'[record] {text}', file=sys.stderr, flush=True)

    stop = []
    handlers = {sig: signal.signal(sig, lambda signum, frame: stop.append(signum))
                for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        writer = BagWriter(args.out, max_file_bytes=args.max_bag_size)
    except BagError as exc:
        print(f'footstep-planner record: {exc}', file=sys.stderr)
        for sig, handler in handlers.items():
            signal.signal(sig, handler)
        return 2
    # our own handlers, not rclpy's: a signal must close the bag, not kill the context
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node('footstep_planner_recorder', start_parameter_services=False)
    recorder = Recorder(node, writer, args.topics, log)
    t_start = time.monotonic()
    next_discovery = next_flush = t_start
    wanted = '(all topics)' if not args.topics else f"({', '.join(recorder.wanted or ())})"
    log(f'recording to {args.out} {wanted}')
    try:
        while not stop:
            now = time.monotonic()
            if args.duration is not None and now - t_start >= args.duration:
                break
            if now >= next_discovery:
                recorder.discover()
                next_discovery = now + DISCOVERY_PERIOD_S
            if now >= next_flush:
                writer.flush()
                next_flush = now + FLUSH_PERIOD_S
            if not recorder.drain():
                time.sleep(POLL_PERIOD_S)
    finally:
        recorder.drain()
        writer.close()
        node.destroy_node()
        rclpy.try_shutdown()
        for sig, handler in handlers.items():
            signal.signal(sig, handler)
    for name, (type_name, count) in sorted(writer.topics.items()):
        print(f'{name}  {type_name}  {count} messages')
    print(f'bag: {args.out} ({writer.message_count} messages)')
    for name in recorder.missing():
        print(f'warning: {name} was never published', file=sys.stderr)
    return 0
