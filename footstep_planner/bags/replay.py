"""Replay a recorded bag through the planner on a simulated clock.

The bag's planner inputs are fed to the same ``PlannerRuntime`` the node runs, converted
with the results of the same ``msg_adapters`` functions the node's subscriptions use
(``planner_node.INPUTS``). The clock is the sensors': each input arrives at its header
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
The planner's state time is the COM sample's header stamp (``PlannerRuntime.state_time_s``),
as live, so a replay plans from the same instant the live node did.

Inputs are read from their CDR bytes by ``msg_adapters.cdr_inputs`` (the adapters' exact
results, several times faster than rclpy messages) and copied to the output bag as read.
"""
from __future__ import annotations

import heapq
import time
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from footstep_planner.bags import typesupport
from footstep_planner.bags.reader import BagReader, DecodeError
from footstep_planner.bags.writer import BagWriter, default_qos
from footstep_planner.exceptions import BagError, InputError
from msg_adapters.cdr_inputs import cdr_reader_for, header_stamp_ns

#: a header stamp further than this from its log time is on another clock (ns); also how far
#: back in log time the replay looks for messages stamped earlier than later-logged ones
MAX_RECORDER_LAG_NS = 1_000_000_000
#: output topics published RELIABLE with depth 1 by the node (the others depth 10)
_DEPTH_ONE = ('/joint_trajectory',)


class MissingInputsError(BagError):
    """The bag lacks some planner inputs; the message lists what it has and what is needed."""


def absolute(topic: str) -> str:
    """Topic name as a node in the root namespace resolves it."""
    return topic if topic.startswith('/') else '/' + topic


def parse_remaps(items) -> dict:
    """``['FROM:=TO', ...]`` -> {'/FROM': '/TO'}; BagError on anything else."""
    out = {}
    for item in items or ():
        if ':=' not in item:
            raise BagError(f"--remap {item!r}: expected FROM:=TO")
        src, dst = (s.strip() for s in item.split(':=', 1))
        if not src or not dst:
            raise BagError(f"--remap {item!r}: empty topic name")
        out[absolute(src)] = absolute(dst)
    return out


def resolve_inputs(reader: BagReader, remap: dict, input_topics: dict, input_types: dict,
                   required=None) -> dict:
    """bag topic -> role for every planner input found; MissingInputsError if a required
    role (default: all) has no topic of the right type."""
    wanted = {absolute(topic): role for role, topic in input_topics.items()}
    found, wrong_type = {}, []
    for name, info in reader.topics.items():
        role = wanted.get(remap.get(name, name))
        if role is None:
            continue
        if info.problem:
            wrong_type.append(f'{name} ({role}) cannot be decoded: {info.problem}')
            continue
        if info.type_name != input_types[role]:
            wrong_type.append(f'{name} is {info.type_name or "of unknown type"}, the {role} '
                              f'input must be {input_types[role]}')
            continue
        found[name] = role
    required = list(input_topics) if required is None else list(required)
    missing = [r for r in required if r not in found.values()]
    if missing:
        width = max(len(absolute(t)) for t in input_topics.values())
        type_width = max(len(t) for t in input_types.values())
        needed = '\n'.join(
            f'  {absolute(input_topics[r]):<{width}}  {input_types[r]:<{type_width}}'
            + ('  <- missing' if r in missing else '') for r in input_topics)
        lines = [f'{reader.path}: the bag lacks planner inputs: {", ".join(missing)}',
                 'topics in the bag:', reader.describe_topics(),
                 'inputs the planner needs (use --remap BAG_TOPIC:=INPUT to map names):',
                 needed]
        if wrong_type:
            lines += ['unusable input topics:'] + [f'  {w}' for w in wrong_type]
        if reader.damage:
            lines += ['the bag is damaged; damage starts in:', reader.describe_damage()]
        raise MissingInputsError('\n'.join(lines))
    return found


@dataclass
class ReplaySummary:
    """What a replay did, as printed and as ``--json``. Times in s of bag time."""

    bag: str
    out: str = ''
    duration_s: float = 0.0
    start_time_s: float = 0.0
    messages_read: dict = field(default_factory=dict)      # bag topic -> count
    ticks: int = 0
    triggers_s: list = field(default_factory=list)
    replans: list = field(default_factory=list)            # dicts: t_s, cost, steps, ...
    rejected: dict = field(default_factory=dict)           # role -> count
    rejection_reasons: list = field(default_factory=list)  # first few, verbatim
    published: dict = field(default_factory=dict)          # output topic -> count
    events: list = field(default_factory=list)
    damage: list = field(default_factory=list)
    undecodable: int = 0
    interrupted: bool = False
    wall_time_s: float = 0.0

    @property
    def ok(self) -> bool:
        return not (self.damage or self.undecodable or self.interrupted)

    def to_dict(self) -> dict:
        out = dict(self.__dict__)
        out['ok'] = self.ok
        out['messages_total'] = sum(self.messages_read.values())
        out['realtime_factor'] = (self.duration_s / self.wall_time_s
                                  if self.wall_time_s > 0 else None)
        return out


class ReplayEngine:
    """One pass of a bag through a runtime. ``inputs`` maps role -> (message class,
    converter), as the node's; ``runtime`` has ``on_input``, ``reject``, ``tick``."""

    MAX_REASONS = 10

    def __init__(self, reader: BagReader, runtime, *, inputs: dict,
                 input_topics: dict, remap: dict | None = None, tick_period_s: float = 0.001,
                 rate: float | None = None, progress=None, required=None):
        self.reader, self.runtime, self.writer = reader, runtime, None
        self.inputs = inputs
        # msg_adapters.cdr_inputs gives the adapters' exact results ~10x faster from the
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

    # ------------------------------------------------------------------ run
    def run(self, writer: BagWriter | None = None) -> ReplaySummary:
        """Replay the whole bag (until Ctrl-C); inputs and outputs go to ``writer``, which
        the caller closes."""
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
        wall0 = time.perf_counter()
        self._next_tick_ns, self._first_ns, self._wall0 = None, first_ns, wall0
        pending, seq = [], 0   # heap of (arrival ns, order read, role, raw, sample, error)
        count = 0
        try:
            for raw in reader.messages():
                t_ns = raw.log_time_ns
                s.messages_read[raw.topic] = s.messages_read.get(raw.topic, 0) + 1
                role = self.roles.get(raw.topic)
                if role is not None:
                    arrival_ns, sample, error = self._decode(role, raw)
                    heapq.heappush(pending, (arrival_ns, seq, role, raw, sample, error))
                    seq += 1
                    # nothing read later can arrive before this: release what is due
                    horizon_ns = t_ns - MAX_RECORDER_LAG_NS
                    while pending and pending[0][0] <= horizon_ns:
                        self._release(*heapq.heappop(pending))
                count += 1
                if self.progress is not None and count % 2000 == 0:
                    self.progress((t_ns - first_ns) / span_ns)
            while pending:
                self._release(*heapq.heappop(pending))
            if self._next_tick_ns is not None:
                self._tick(self._next_tick_ns)  # the last inputs get their tick
        except KeyboardInterrupt:
            s.interrupted = True
        finally:
            s.wall_time_s = time.perf_counter() - wall0
            s.damage = [str(d) for d in reader.damage]
            if self.progress is not None:
                self.progress(1.0)
        return s

    def _decode(self, role: str, raw) -> tuple:
        """(arrival ns on the replay clock, sample or None, (reason, undecodable) or None).

        The arrival is the header stamp -- the sensor's time, which the planner plans from
        -- unless the stamp is on another clock than the recording (further than
        ``MAX_RECORDER_LAG_NS`` from the log time); then, and for a message without a usable
        sample, the log time. Log times carry the recorder's own delays (tens of ms on a
        loaded machine): a clock made of them would show the planner samples late, bunched
        or stale that the live node received in time."""
        fast = self._cdr_readers.get(role)
        sample = None
        try:
            if fast is not None:  # the node's own adapter: read its numbers from the bytes
                sample = fast(raw.data)
            if sample is None:
                try:
                    msg = self.reader.decode(raw)
                except DecodeError as exc:
                    return raw.log_time_ns, None, (f'undecodable: {exc}', True)
                _, convert = self.inputs[role]
                sample = convert(msg)
        except InputError as exc:  # msg_adapters' AdapterError, as the node catches it
            return raw.log_time_ns, None, (str(exc), False)
        stamp_ns = header_stamp_ns(raw.data)
        if stamp_ns is None:
            stamp_s = getattr(sample, 'stamp_s', None)
            if stamp_s is None:
                return raw.log_time_ns, sample, None
            stamp_ns = round(stamp_s * 1e9)
        if abs(stamp_ns - raw.log_time_ns) > MAX_RECORDER_LAG_NS:
            return raw.log_time_ns, sample, None
        # whole microseconds: stamps went through float seconds upstream (0.24 us steps at
        # today's epoch), and a sample stamped on a tick's microsecond comes before the tick
        return (stamp_ns + 500) // 1000 * 1000, sample, None

    def _release(self, arrival_ns: int, _seq: int, role: str, raw, sample, error) -> None:
        """Deliver one input at its arrival, after the ticks due before it."""
        next_tick_ns = self._next_tick_ns
        if next_tick_ns is None:
            next_tick_ns = arrival_ns
        while next_tick_ns < arrival_ns:  # ticks due before this message arrives
            self._tick(next_tick_ns)
            next_tick_ns += self.period_ns
        self._next_tick_ns = next_tick_ns
        if self.writer is not None:
            self.writer.write(self.remap.get(raw.topic, raw.topic), raw.data, arrival_ns,
                              raw.publish_time_ns)
        if error is not None:
            reason, undecodable = error
            if undecodable:
                self.summary.undecodable += 1
            self._rejected(role, reason)
            self.runtime.reject(role, 'undecodable message' if undecodable else reason)
            return
        if not self.runtime.on_input(role, sample, arrival_ns * 1e-9):
            self._rejected(role, getattr(self.runtime, 'last_rejection', 'rejected'))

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
        for topic, msg in result.outputs:
            name = absolute(topic)
            if self.writer is not None:
                if name not in self.writer.topics:
                    qos = default_qos()
                    if name in _DEPTH_ONE:
                        qos['depth'] = 1
                    self.writer.add_topic(name, typesupport.type_name_of(msg),
                                          offered_qos_profiles=[qos])
                self.writer.write_message(name, msg, t_ns)
            s.published[name] = s.published.get(name, 0) + 1
        if result.replanned:
            s.triggers_s.append(now_s)
            s.replans.append(_plan_record(now_s, result.plan))
        for event in result.events:
            if not event.startswith('replan '):
                s.events.append(f't={now_s - s.start_time_s:.3f}s {event}')


def _plan_record(now_s: float, plan) -> dict:
    if plan is None:
        return {'t_s': now_s}
    # t_s: the tick that replanned (bag log time); state_time_s: the instant planned from
    # (the COM sample's header stamp), which a live run and its replay share
    return {'t_s': now_s, 'state_time_s': float(plan.t0_s), 'cost': float(plan.cost),
            'feasible': bool(plan.feasible),
            'evaluations': int(plan.evaluations), 'reason': plan.reason,
            'steps': [{'side': f.side, 'x': float(f.x), 'y': float(f.y),
                       't_land_s': float(f.t_land_s)} for f in plan.footsteps]}


REPLAY_MARK = 'footstep_planner_replay_of'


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


def node_inputs() -> tuple:
    """The planner node's own input table (role -> (message class, msg_adapters
    converter)) and its default topic per role."""
    from footstep_planner.nodes.planner_node import INPUTS
    from footstep_planner.runtime import INPUT_TOPICS
    return INPUTS, INPUT_TOPICS


def planner_runtime(params: dict | None):
    """(runtime, tick period s): the node's runtime, warmed up like the node does, with its
    deferred work counted in pieces per tick (``node.deterministic_work``) so that every
    output goes out in the same tick on every replay."""
    from footstep_planner.runtime import PlannerRuntime
    params = dict(params or {})
    params['node.deterministic_work'] = True
    runtime = PlannerRuntime(params)
    runtime.warm_up()
    return runtime, runtime.params['node.tick_period_s']


def replay_bag(bag, out=None, *, params: dict | None = None, remap: dict | None = None,
               rate: float | None = None, progress=None, runtime=None, inputs=None,
               input_topics=None, tick_period_s: float = 0.001) -> ReplaySummary:
    """Open ``bag``, check its inputs, replay it into the output bag ``out`` (default
    beside it) and close that bag whatever happens. ``runtime``/``inputs``/``input_topics``
    default to the planner node's own (``params`` then configure it). ``bag`` may be a path
    or an open BagReader."""
    reader = bag if isinstance(bag, BagReader) else BagReader(bag)
    bag = reader.path
    out = Path(out) if out is not None else default_output_path(bag)
    if out.resolve() == bag.resolve():
        raise BagError(f'--out {out} is the input bag')
    if runtime is None:
        inputs, input_topics = node_inputs()
        # refuse an unusable bag before paying for the planner's warm-up
        resolve_inputs(reader, remap or {}, input_topics,
                       {r: typesupport.type_name_of(c) for r, (c, _) in inputs.items()})
        runtime, tick_period_s = planner_runtime(params)
    engine = ReplayEngine(reader, runtime, inputs=inputs, input_topics=input_topics,
                          remap=remap, tick_period_s=tick_period_s, rate=rate,
                          progress=progress)
    overwrite = out.is_dir() and _is_previous_replay(out)
    writer = BagWriter(out, overwrite=overwrite, custom_data={REPLAY_MARK: str(bag)})
    try:
        return engine.run(writer)
    finally:
        writer.close()
