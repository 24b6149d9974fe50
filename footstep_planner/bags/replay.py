# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Replay a recorded bag through the planner on a simulated clock.

The bag's planner inputs are fed to the same ``PlannerRuntime`` the node runs, converted
with the results of the same ``msg_adapters`` functions the node's subscriptions use
(``msg_adapters.planner_inputs``). The clock is the sensors': each input arrives at its header
stamp, in stamp order (ties in log order), and the tick runs every ``node.tick_period_s``
after the inputs stamped up to that instant. Not the log times: they are when the recorder
got round to a message, which on a loaded machine lags the sensor by up to tens of ms and
bunches samples -- a planner clocked by them would see stale or skipped inputs the live
node did not. A stamp on another clock (more than ``MAX_RECORDER_LAG_NS`` from its log
time) and a message that cannot be read arrive at their log time. Offline it runs as fast
as it can; ``rate`` paces it against the wall clock.

Everything the tick publishes goes to the output bag at its tick's time, with the inputs at
their arrival, so the output bag plays back like a live run. The output bag is closed by the caller
(``replay_bag`` does it in ``finally``), so it is finished even when interrupted.

Determinism: the replay itself adds nothing that varies (bag order, integer-ns clock), and
it runs the runtime with ``node.deterministic_work`` (the deferred whole-body work counted
in pieces per tick instead of a wall-clock budget), so the same bag and parameters give the
same outputs in the same ticks, every time; only the diagnostics' timing figures vary.
The planner's state time is the COM sample's header stamp, as live; a live plan is dated
when it would act (input age and measured output delay), which the replay takes from the
recorded ``/planner_decision`` when the bag has it, so it plans from the same instant to
the same act time as the live node did. The bridge's ``/command_echo`` and the live
``/output_probe`` are replayed when the bag has them (optional inputs): the runtime then
measures the output delay the live node measured. An echo answers what a tick published,
so it arrives just after the tick of its stamp (``_AFTER_ITS_TICK``).

Inputs are read from their CDR bytes by ``msg_adapters.cdr_inputs`` (the adapters' exact
results, several times faster than rclpy messages) and copied to the output bag as read.
The bag comes a chunk at a time (``BagReader.batches``); each chunk's inputs are decoded,
sorted by arrival with those still pending, and those due released in one go.
"""
from __future__ import annotations

import bisect
import contextlib
import gc
from operator import itemgetter
from pathlib import Path
import time

from footstep_planner.bags import typesupport
from footstep_planner.bags.qos import default_qos
from footstep_planner.bags.reader import BagReader, DecodeError, RawMessage
# re-exported: the replay's public names, as the command line and the tests import them
from footstep_planner.bags.replay_inputs import (absolute, MissingInputsError,  # noqa: F401
                                                 parse_remaps, resolve_inputs)
from footstep_planner.bags.replay_runtime import (live_delay_inputs, node_inputs, planner_runtime,
                                                  recorded_act_times)
from footstep_planner.bags.replay_summary import _plan_record, ReplaySummary
from footstep_planner.bags.writer import BagWriter
from footstep_planner.exceptions import BagError, InputError
from msg_adapters.cdr_inputs import cdr_reader_for, header_stamp_ns
import yaml

#: a header stamp further than this from its log time is on another clock (ns); also how far
#: back in log time the replay looks for messages stamped earlier than later-logged ones
MAX_RECORDER_LAG_NS = 1_000_000_000
#: output topics published RELIABLE with depth 1 by the node (the others depth 10)
_DEPTH_ONE = ('/joint_trajectory',)
#: roles whose message answers what a tick published at its stamp: they arrive 1 ns later
_AFTER_ITS_TICK = ('command_echo',)
_arrival = itemgetter(0)


def arrival_time_ns(stamp_ns: int, log_ns: int) -> int:
    """
    Return when an input arrives on the replay clock (ns).

    Its header stamp in whole microseconds -- stamps went through float seconds upstream, and
    a sample stamped on a tick's microsecond comes before the tick -- or its log time if the
    stamp is on another clock (further than ``MAX_RECORDER_LAG_NS`` from it).
    """
    if -MAX_RECORDER_LAG_NS <= stamp_ns - log_ns <= MAX_RECORDER_LAG_NS:
        return (stamp_ns + 500) // 1000 * 1000
    return log_ns


class ReplayEngine:
    """
    One pass of a bag through a runtime.

    ``inputs`` maps role -> (message class, converter), as the node's; ``runtime`` has
    ``on_input``, ``reject``, ``tick``. ``required`` names the roles the bag must have
    (default: all of ``input_topics``).
    """

    MAX_REASONS = 10

    def __init__(self, reader: BagReader, runtime, *, inputs: dict,
                 input_topics: dict, remap: dict | None = None, tick_period_s: float = 0.001,
                 rate: float | None = None, progress=None, required=None):
        self.reader, self.runtime = reader, runtime
        self.writer: BagWriter | None = None
        self.inputs = inputs
        # msg_adapters.cdr_inputs gives the adapters' exact results, faster, from the
        # bytes; a converter it does not know (tests, other robots) goes through rclpy
        self._cdr_readers = {role: fast for role, (_, convert) in inputs.items()
                             if (fast := cdr_reader_for(convert)) is not None}
        self.remap = dict(remap or {})
        types = {role: typesupport.type_name_of(cls) for role, (cls, _) in inputs.items()}
        self.roles = resolve_inputs(reader, self.remap, input_topics, types, required)
        self.period_ns = int(round(tick_period_s * 1e9))
        if self.period_ns <= 0:
            raise BagError(f'tick period must be positive, got {tick_period_s} s')
        if rate is not None and not rate > 0:
            raise BagError(f'--rate must be positive, got {rate}')
        self.rate = rate
        self.progress = progress
        self.summary = ReplaySummary(bag=str(reader.path))
        # offered QoS of the output topics, declared on first use (as the node's publishers)
        self._default_qos = [default_qos()]
        self._output_qos = {name: [dict(default_qos(), depth=1)] for name in _DEPTH_ONE}

    # ------------------------------------------------------------------ run
    def run(self, writer: BagWriter | None = None) -> ReplaySummary:
        """
        Replay the whole bag (until Ctrl-C) and return the summary.

        Inputs and outputs go to ``writer`` (None: nowhere), which the caller closes.
        """
        s, reader = self.summary, self.reader
        self.writer = writer
        s.out = str(writer.path) if writer is not None else ''
        first_ns, last_ns = reader.time_range_ns()
        s.start_time_s, s.duration_s = first_ns * 1e-9, (last_ns - first_ns) * 1e-9
        span_ns = max(last_ns - first_ns, 1)
        if self.writer is not None:
            for name, role in self.roles.items():
                info = reader.topics[name]
                self.writer.add_topic(self.remap.get(name, name), info.type_name,
                                      offered_qos_profiles=info.offered_qos_profiles or None)
        with _few_gc_passes():
            return self._run(s, reader, first_ns, span_ns)

    def _run(self, s, reader, first_ns: int, span_ns: int) -> ReplaySummary:
        wall0 = time.perf_counter()
        self._next_tick_ns, self._first_ns, self._wall0 = None, first_ns, wall0
        self._unwritten: list = []   # inputs released but not yet handed to the writer
        # inputs decoded but not yet due, as _decode gives them, in read order; sorted by
        # arrival once a batch (stably: ties stay in read order, as the log has them)
        pending = []
        roles, decode = self.roles, self._decode
        try:
            for batch in reader.batches(topics=roles, counts=s.messages_read):
                for log_ns, pub_ns, topic, data in batch:
                    pending.append(decode(roles[topic], topic, data, log_ns, pub_ns))
                # nothing read later can arrive before this: release what is due
                horizon_ns = batch[-1][0] - MAX_RECORDER_LAG_NS
                pending.sort(key=_arrival)
                due = bisect.bisect_right(pending, horizon_ns, key=_arrival)
                if due:
                    self._release(pending[:due])
                    del pending[:due]
                if self.progress is not None:
                    self.progress((batch[-1][0] - first_ns) / span_ns)
            self._release(pending)
            pending = []
            if self._next_tick_ns is not None:
                self._tick(self._next_tick_ns)  # the last inputs get their tick
        except KeyboardInterrupt:
            s.interrupted = True
        finally:
            self._flush()
            s.wall_time_s = time.perf_counter() - wall0
            s.damage = [str(d) for d in reader.damage]
            if self.progress is not None:
                self.progress(1.0)
        return s

    def _decode(self, role: str, topic: str, data: bytes, log_ns: int, pub_ns: int) -> tuple:
        """
        Return one input's bytes decoded, with its arrival on the replay clock.

        As (arrival ns, role, sample or None, (reason, undecodable) or None, topic, data,
        publish ns). The arrival is the header stamp -- the sensor's time, which the planner plans
        from -- unless the stamp is on another clock than the recording (further than
        ``MAX_RECORDER_LAG_NS`` from the log time); then, and for a message without a usable
        sample, the log time. Log times carry the recorder's own delays: a clock made of them
        would show the planner samples late, bunched or stale that the live node received in time.
        """
        fast = self._cdr_readers.get(role)
        if fast is not None:  # the node's own adapter: read its numbers from the bytes
            try:
                sample = fast(data)
            except InputError as exc:  # msg_adapters' AdapterError, as the node catches it
                return log_ns, role, None, (str(exc), False), topic, data, pub_ns
            if sample is not None:  # little-endian CDR with a header: it has a stamp
                stamp_ns: int = header_stamp_ns(data)  # type: ignore[assignment]
                return (arrival_time_ns(stamp_ns, log_ns), role, sample, None, topic, data,
                        pub_ns)
        return (*self._decode_rclpy(role, topic, data, log_ns), topic, data, pub_ns)

    def _decode_rclpy(self, role: str, topic: str, data: bytes, log_ns: int) -> tuple:
        """
        Return :meth:`_decode`'s first four fields, through an rclpy message and the adapter.

        For bytes the CDR readers leave to rclpy, or a converter they do not know.
        """
        try:
            raw = RawMessage(topic, self.reader.topics[topic].type_name, log_ns, log_ns, data)
            try:
                msg = self.reader.decode(raw)
            except DecodeError as exc:
                return log_ns, role, None, (f'undecodable: {exc}', True)
            _, convert = self.inputs[role]
            sample = convert(msg)
        except InputError as exc:
            return log_ns, role, None, (str(exc), False)
        stamp_ns = header_stamp_ns(data)
        if stamp_ns is None:
            stamp_s = getattr(sample, 'stamp_s', None)
            if stamp_s is None:
                return log_ns, role, sample, None
            stamp_ns = round(stamp_s * 1e9)
        # (the echoes come this way: no CDR reader; after the tick of their stamp)
        after = 1 if role in _AFTER_ITS_TICK else 0
        return arrival_time_ns(stamp_ns, log_ns) + after, role, sample, None

    def _release(self, due: list) -> None:
        """Deliver inputs (sorted by arrival) at their arrival, after the ticks due before."""
        next_tick_ns, period_ns = self._next_tick_ns, self.period_ns
        on_input, tick = self.runtime.on_input, self._tick
        unwritten = self._unwritten if self.writer is not None else None
        remap = self.remap
        for arrival_ns, role, sample, error, topic, data, pub_ns in due:
            if next_tick_ns is None:
                next_tick_ns = arrival_ns
            while next_tick_ns < arrival_ns:  # ticks due before this message arrives
                tick(next_tick_ns)
                next_tick_ns += period_ns
            if unwritten is not None:
                unwritten.append((remap.get(topic, topic), data, arrival_ns, pub_ns))
            if error is not None:
                reason, undecodable = error
                if undecodable:
                    self.summary.undecodable += 1
                self._rejected(role, reason)
                self.runtime.reject(role, 'undecodable message' if undecodable else reason)
            elif not on_input(role, sample, arrival_ns * 1e-9):
                self._rejected(role, getattr(self.runtime, 'last_rejection', 'rejected'))
        self._next_tick_ns = next_tick_ns

    def _flush(self) -> None:
        """
        Hand the released inputs to the output bag.

        Before any later output, so the file stays in time order.
        """
        if self._unwritten and self.writer is not None:
            try:
                self.writer.write_many(self._unwritten)
            finally:  # in place: _release holds the list
                self._unwritten.clear()

    def _rejected(self, role: str, reason: str) -> None:
        s = self.summary
        s.rejected[role] = s.rejected.get(role, 0) + 1
        if len(s.rejection_reasons) < self.MAX_REASONS:
            s.rejection_reasons.append(f'{role}: {reason}')

    def _tick(self, t_ns: int) -> None:
        if self.rate is not None:  # pace bag time against the wall clock
            ahead = ((t_ns - self._first_ns) * 1e-9 / self.rate
                     - (time.perf_counter() - self._wall0))
            if ahead > 0:
                time.sleep(ahead)
        s = self.summary
        now_s = t_ns * 1e-9
        result = self.runtime.tick(now_s)
        s.ticks += 1
        if result.outputs:
            self._flush()
        for topic, msg in result.outputs:
            name = absolute(topic)
            if self.writer is not None:
                self.writer.write_message(
                    name, msg, t_ns,
                    offered_qos_profiles=self._output_qos.get(name, self._default_qos))
            s.published[name] = s.published.get(name, 0) + 1
        if result.replanned:
            s.triggers_s.append(now_s)
            s.replans.append(_plan_record(now_s, result.plan))
        for event in result.events:
            if not event.startswith('replan '):
                s.events.append(f't={now_s - s.start_time_s:.3f}s {event}')


@contextlib.contextmanager
def _few_gc_passes():
    """
    Keep the cyclic garbage collector off the objects that exist before the replay.

    A replay allocates several objects per message and keeps a second of inputs pending, so
    they survive into the old generation, whose passes then walk every object of the process
    (rclpy, numpy, the planner). Frozen objects are skipped by those passes; garbage made
    during the replay is still collected. Young passes are made rarer, with a threshold low
    enough for one not to make a tick overrun. Restored afterwards (if something had frozen
    objects before us, ours stay frozen with them). Figures: doc/design/bags_demo.md.
    """
    frozen_before = gc.get_freeze_count()
    threshold = gc.get_threshold()
    gc.freeze()
    gc.set_threshold(max(threshold[0], 10_000), *threshold[1:])
    try:
        yield
    finally:
        gc.set_threshold(*threshold)
        if not frozen_before:
            gc.unfreeze()


REPLAY_MARK = 'footstep_planner_replay_of'
#: the output bag's chunks: lz4 writes faster than zstd for slightly larger files (figures:
#: doc/design/bags_demo.md); rosbag2, the mcap tools, Foxglove and rosbags read both
OUTPUT_COMPRESSION = 'lz4'


def default_output_path(bag) -> Path:
    """``<bag>_replay`` beside the input (for a bare ``x.mcap``: ``x_replay``)."""
    bag = Path(bag)
    stem = bag.stem if bag.is_file() else bag.name
    return bag.parent / f'{stem}_replay'


def _is_previous_replay(path: Path) -> bool:
    try:
        info = yaml.safe_load((path / 'metadata.yaml').read_text())
        return REPLAY_MARK in (info['rosbag2_bagfile_information'].get('custom_data') or {})
    except Exception:  # no or unreadable metadata: not something we may overwrite
        return False


def replay_bag(bag, out=None, *, params: dict | None = None, remap: dict | None = None,
               rate: float | None = None, progress=None, runtime=None, inputs=None,
               input_topics=None, tick_period_s: float = 0.001) -> ReplaySummary:
    """
    Replay ``bag`` through the planner into an output bag, closed whatever happens.

    Args:
        bag: a bag path, or an open ``BagReader``.
        out: output bag directory; default ``<bag>_replay`` beside it (a previous replay's
            output there is overwritten, nothing else).
        params: planner parameters (the node's), when ``runtime`` is not given.
        remap: recorded topic -> planner input topic.
        rate: pace against the wall clock (bag s per wall s); None: as fast as it can.
        progress: called with the fraction of the bag replayed, or None.
        runtime: a runtime to use instead of the node's (with ``inputs`` and
            ``input_topics``, and ``tick_period_s``).
        inputs: role -> (message class, converter), with ``runtime``.
        input_topics: role -> topic, with ``runtime``.
        tick_period_s: tick period (s), with ``runtime``.

    Returns:
        The :class:`ReplaySummary`.

    Raises:
        BagError: ``out`` is the input bag, a bad rate or period, or the bag cannot be read.
        MissingInputsError: the bag lacks planner inputs (checked before the warm-up).

    """
    reader = bag if isinstance(bag, BagReader) else BagReader(bag)
    bag = reader.path
    out = Path(out) if out is not None else default_output_path(bag)
    if out.resolve() == bag.resolve():
        raise BagError(f'--out {out} is the input bag')
    required = None
    if runtime is None:
        inputs, input_topics = node_inputs()
        # refuse an unusable bag before paying for the planner's warm-up
        resolve_inputs(reader, remap or {}, input_topics,
                       {r: typesupport.type_name_of(c) for r, (c, _) in inputs.items()})
        required = list(input_topics)
        optional, optional_topics = live_delay_inputs()
        inputs, input_topics = {**inputs, **optional}, {**input_topics, **optional_topics}
        runtime, tick_period_s = planner_runtime(params)
        if hasattr(runtime, 'recorded_act_times'):   # (tests substitute scripted runtimes)
            runtime.recorded_act_times.update(recorded_act_times(reader, remap or {}))
    engine = ReplayEngine(reader, runtime, inputs=inputs, input_topics=input_topics,
                          remap=remap, tick_period_s=tick_period_s, rate=rate,
                          progress=progress, required=required)
    overwrite = out.is_dir() and _is_previous_replay(out)
    writer = BagWriter(out, overwrite=overwrite, compression=OUTPUT_COMPRESSION,
                       custom_data={REPLAY_MARK: str(bag)})
    try:
        return engine.run(writer)
    finally:
        writer.close()
