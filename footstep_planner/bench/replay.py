# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Bench section ``replay``: offline replay throughput as a multiple of real time.

The recording is the demo at full rate (1 kHz bridge, five planner inputs plus the IMU every
millisecond, the planner's own outputs), made offline by
:func:`footstep_planner.bags.offline_demo.record_offline_demo`: 60 s (10 s with --quick).
It is replayed through the real planner runtime as ``footstep-planner replay`` does, output
bag included. The factor is recorded duration / wall time of the whole replay as the command
runs it after parsing its arguments -- :func:`~footstep_planner.bags.replay.replay_bag` on
the bag's path: open and scan the bag, check its inputs, warm a fresh runtime up (caches
already loaded in this process), replay, close the output bag. Not included: starting the
process and importing (a fixed cost per command, whatever the bag's length). Target: >= 20x.
``loop_only_factor`` is the figure of the replay loop alone (what the replay's own summary
reports as ``realtime_factor``); ``open_scan_s`` is what opening the bag costs.

Same-run baselines, so the figure can be read on a noisy shared machine, each reading the bag
as the replay does (``BagReader.batches`` of the planner inputs): the factor of reading
alone, of reading + ``rclpy`` deserialising the planner inputs (what the node's
subscriptions pay), and of reading + ``msg_adapters.cdr_inputs`` (what the replay pays to get
the same samples from the bytes); the replay's ratio to the latter says how much the rest
(opening, planner, output bag) adds.
"""
from __future__ import annotations

from pathlib import Path
import statistics
import tempfile
import time

TARGET_FACTOR = 20.0
INPUT_TOPICS = ('/com_state', '/zmp', '/lfsensor', '/rfsensor', '/joint_states')


def _baselines(bag: Path, duration_s: float) -> dict:
    from footstep_planner.bags.reader import BagReader, RawMessage
    t0 = time.perf_counter()
    reader = BagReader(bag)
    open_s = time.perf_counter() - t0
    counts: dict = {}   # every message read, as the replay counts them
    t0 = time.perf_counter()
    inputs = sum(len(batch) for batch in reader.batches(topics=INPUT_TOPICS, counts=counts))
    read_s = time.perf_counter() - t0
    types = {name: info.type_name for name, info in reader.topics.items()}
    t0 = time.perf_counter()
    for batch in reader.batches(topics=INPUT_TOPICS):
        for log_ns, pub_ns, topic, data in batch:
            reader.decode(RawMessage(topic, types[topic], log_ns, pub_ns, data))
    decode_s = time.perf_counter() - t0
    from msg_adapters.cdr_inputs import (com_state_from_cdr, joint_state_from_cdr, wrench_from_cdr,
                                         zmp_from_cdr)
    fast = dict(zip(INPUT_TOPICS, (com_state_from_cdr, zmp_from_cdr, wrench_from_cdr,
                                   wrench_from_cdr, joint_state_from_cdr)))
    t0 = time.perf_counter()
    for batch in reader.batches(topics=INPUT_TOPICS):
        for _, _, topic, data in batch:
            fast[topic](data)
    fast_s = time.perf_counter() - t0
    return {'messages': sum(counts.values()), 'inputs': inputs, 'open_scan_s': open_s,
            'read_only_factor': duration_s / read_s,
            'read_decode_factor': duration_s / decode_s,
            'read_cdr_inputs_factor': duration_s / fast_s,
            'decode_us_per_input': decode_s / max(inputs, 1) * 1e6}


def _timed_replay(bag: Path, out: Path, **kwargs) -> tuple:
    """
    Time one replay as ``footstep-planner replay`` runs it, from bag path to closed output.

    Returns:
        (the replay's summary, wall time in s).

    """
    from footstep_planner.bags.replay import replay_bag
    t0 = time.perf_counter()
    summary = replay_bag(bag, out, **kwargs)
    return summary, time.perf_counter() - t0


def run(quick: bool = False) -> dict:
    from footstep_planner.bags.offline_demo import record_offline_demo, steps_close
    from footstep_planner.config import load_param_file
    duration_s = 10.0 if quick else 60.0
    runs = 1 if quick else 3
    params = load_param_file()
    with tempfile.TemporaryDirectory(prefix='bench_replay_') as tmp:
        bag = Path(tmp) / 'demo'
        t0 = time.perf_counter()
        recorded = record_offline_demo(bag, duration_s=duration_s, planner_params=params)
        make_s = time.perf_counter() - t0
        base = _baselines(bag, duration_s)
        factors, loop_factors, same = [], [], True
        for i in range(runs):
            summary, wall_s = _timed_replay(bag, Path(tmp) / f'out{i}', params=params)
            factors.append(summary.duration_s / wall_s)
            loop_factors.append(summary.duration_s / summary.wall_time_s)
            same = same and steps_close(recorded['replans'], summary.replans, 0.0, 0.0)
    median = statistics.median(factors)
    return {'replay_realtime_factor': {
        'median': median, 'min': min(factors), 'max': max(factors), 'runs': runs,
        'target': TARGET_FACTOR, 'meets_target': median >= TARGET_FACTOR,
        'loop_only_factor': {'median': statistics.median(loop_factors),
                             'min': min(loop_factors), 'max': max(loop_factors)},
        'open_scan_s': base['open_scan_s'],
        'recording_s': duration_s, 'messages': base['messages'],
        'replans': len(recorded['replans']), 'same_decisions_as_recorded': same,
        'read_only_factor': base['read_only_factor'],
        'read_decode_factor': base['read_decode_factor'],
        'decode_us_per_input': base['decode_us_per_input'],
        'read_cdr_inputs_factor': base['read_cdr_inputs_factor'],
        'ratio_to_read_decode': median / base['read_decode_factor'],
        'ratio_to_read_cdr_inputs': median / base['read_cdr_inputs_factor'],
        'recording_made_in_s': make_s}}
