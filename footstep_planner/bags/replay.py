"""Replay a recorded bag through the planner on a simulated clock.

The bag's planner inputs are fed, in log-time order, to the same ``PlannerRuntime`` the
node runs, converted by the same ``msg_adapters`` functions the node's subscriptions use
(``planner_node.INPUTS``). The clock is the recording's: a message is delivered at its log
time (when the recorder received it, which is when a node listening beside it would have),
and the tick runs every ``node.tick_period_s`` of bag time, after the messages logged up to
that instant -- the order of events the node's executor sees. Offline it runs as fast as
it can; ``rate`` paces it against the wall clock.

Everything the tick publishes goes to the output bag at its tick's time, with the inputs,
so the output bag plays back like a live run. The output bag is closed by the caller
(``replay_bag`` does it in ``finally``), so it is finished even when interrupted.

Determinism: the replay itself adds nothing that varies (bag order, integer-ns clock), so
the same bag and parameters give the same decisions (triggers, replans, footsteps, costs,
the trigger tick's trajectory). ``PlannerRuntime`` spends a wall-clock budget per tick on
the deferred whole-body work, so *which* later tick a deferred output (full-horizon windows,
planned paths) goes out in can vary with the machine's load -- in a replay as live.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from footstep_planner.bags import typesupport
from footstep_planner.bags.reader import BagReader, DecodeError
from footstep_planner.bags.writer import BagWriter, default_qos
from footstep_planner.exceptions import BagError, InputError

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
        next_tick_ns, count = None, 0
        try:
            for raw in reader.messages():
                t_ns = raw.log_time_ns
                if next_tick_ns is None:
                    next_tick_ns = t_ns
                while next_tick_ns < t_ns:  # ticks due before this message arrives
                    self._tick(next_tick_ns, first_ns, wall0)
                    next_tick_ns += self.period_ns
                s.messages_read[raw.topic] = s.messages_read.get(raw.topic, 0) + 1
                role = self.roles.get(raw.topic)
                if role is not None:
                    self._deliver(role, raw)
                count += 1
                if self.progress is not None and count % 2000 == 0:
                    self.progress((t_ns - first_ns) / span_ns)
            if next_tick_ns is not None:
                self._tick(next_tick_ns, first_ns, wall0)  # the last inputs get their tick
        except KeyboardInterrupt:
            s.interrupted = True
        finally:
            s.wall_time_s = time.perf_counter() - wall0
            s.damage = [str(d) for d in reader.damage]
            if self.progress is not None:
                self.progress(1.0)
        return s

    def _deliver(self, role: str, raw) -> None:
        s = self.summary
        if self.writer is not None:
            self.writer.write(self.remap.get(raw.topic, raw.topic), raw.data, raw.log_time_ns,
                              raw.publish_time_ns)
        try:
            msg = self.reader.decode(raw)
        except DecodeError as exc:
            s.undecodable += 1
            self._rejected(role, f'undecodable: {exc}')
            self.runtime.reject(role, 'undecodable message')
            return
        _, convert = self.inputs[role]
        try:
            sample = convert(msg)
        except InputError as exc:  # msg_adapters' AdapterError, as the node catches it
            self._rejected(role, str(exc))
            self.runtime.reject(role, str(exc))
            return
        if not self.runtime.on_input(role, sample, raw.log_time_ns * 1e-9):
            self._rejected(role, getattr(self.runtime, 'last_rejection', 'rejected'))

    def _rejected(self, role: str, reason: str) -> None:
        s = self.summary
        s.rejected[role] = s.rejected.get(role, 0) + 1
        if len(s.rejection_reasons) < self.MAX_REASONS:
            s.rejection_reasons.append(f'{role}: {reason}')

    def _tick(self, t_ns: int, first_ns: int, wall0: float) -> None:
        if self.rate is not None:  # pace bag time against the wall clock
            ahead = (t_ns - first_ns) * 1e-9 / self.rate - (time.perf_counter() - wall0)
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
    return {'t_s': now_s, 'cost': float(plan.cost), 'feasible': bool(plan.feasible),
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
    """(runtime, tick period s): the node's runtime, warmed up like the node does."""
    from footstep_planner.runtime import PlannerRuntime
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
