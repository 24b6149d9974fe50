# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Read rosbag2 bags, MCAP (Iron and later) or sqlite3 (Humble and earlier).

A bag directory (``metadata.yaml`` + one or more ``.mcap`` or ``.db3`` files, split bags in
order) or a bare ``.mcap`` or ``.db3``, as ``ros2 bag record`` writes them
(:mod:`bag_files`).

Messages come out as serialised CDR bytes in log-time order; :meth:`BagReader.decode` turns
one into the rclpy message with ``rclpy.serialization``, the exact decoder the live node's
subscriptions use, so a replay sees what the node would have seen. Damaged files give up
everything readable; :attr:`BagReader.damage` says where the damage starts and why (see
:mod:`mcap_scan` and :mod:`sqlite_scan`). What each storage supports is in
:mod:`mcap_storage` and :mod:`sqlite_storage`, the storage-specific halves of the reader.
:meth:`BagReader.batches` gives the same messages a chunk (MCAP) or a block of rows (sqlite3)
at a time, for a replay's loop.
"""
from __future__ import annotations

from dataclasses import dataclass
import heapq
from pathlib import Path
from typing import NamedTuple

from footstep_planner.bags import mcap_storage, sqlite_storage, typesupport
from footstep_planner.bags.bag_files import declared_topics, resolve_files
from footstep_planner.bags.qos import parse_qos
from footstep_planner.exceptions import BagError


class DecodeError(BagError):
    """A message's bytes do not deserialise as its type (or the type is unknown)."""


@dataclass
class TopicInfo:
    """
    One topic of a bag.

    ``message_count`` counts messages that can be read (from the files, not from
    ``metadata.yaml``); ``problem`` says why they cannot be decoded, if so.
    """

    name: str
    type_name: str
    serialization_format: str
    offered_qos_profiles: list
    message_count: int
    definition: str
    definition_encoding: str
    type_hash: str
    problem: str = ''


class RawMessage(NamedTuple):
    """One message as stored: topic, ``pkg/msg/Type``, log and publish time (ns), CDR bytes."""

    topic: str
    type_name: str
    log_time_ns: int
    publish_time_ns: int
    data: bytes


class BagReader:
    """
    An open bag: scanned here (one pass per file); iterate :meth:`messages`.

    Args:
        path: a bag directory, or a bare ``.mcap`` or ``.db3`` file.

    Raises:
        BagError: no such bag, not a bag, or a storage or compression not supported.

    """

    def __init__(self, path) -> None:
        self.path = Path(path)
        self.damage: list = []
        self.files, self.storage, self.metadata = resolve_files(self.path, self.damage)
        self._storage = sqlite_storage if self.storage == 'sqlite3' else mcap_storage
        self._scans = [self._storage.scan_file(f) for f in self.files]
        for scan in self._scans:
            self.damage.extend(scan.damage)
        # (file index, channel id) -> (topic, type, problem)
        self._channels: dict = {}
        self.topics = self._collect_topics()

    # -- topics ---------------------------------------------------------------------------
    def _collect_topics(self) -> dict:
        """Return the bag's topics by name (sorted), from every file's channels."""
        declared = declared_topics(self.metadata)
        topics: dict = {}
        for index, scan in enumerate(self._scans):
            channels = self._storage.channels(scan, declared, self.damage)
            for channel_id, channel in channels.items():
                self._add_channel(topics, index, channel_id, channel,
                                  scan.counts.get(channel_id, 0))
            orphans = sum(n for cid, n in scan.counts.items() if cid not in channels)
            if orphans:
                self.damage.append(self._storage.orphans_damage(scan.path, orphans))
        for name, tm in declared.items():  # declared topics that had no channel (0 msgs)
            if name not in topics:
                topics[name] = TopicInfo(name, str(tm.get('type', '')),
                                         str(tm.get('serialization_format', 'cdr')),
                                         parse_qos(tm.get('offered_qos_profiles', '')), 0,
                                         '', '', str(tm.get('type_description_hash', '')))
        return dict(sorted(topics.items()))

    def _add_channel(self, topics: dict, index: int, channel_id: int, channel: tuple,
                     count: int) -> None:
        """Record one channel of file ``index``; its ``count`` messages go to its topic."""
        name, type_name, problem, qos, definition, encoding, type_hash = channel
        try:
            type_name = typesupport.normalize_type_name(type_name)
        except typesupport.UnknownTypeError:
            problem = problem or f'schema name {type_name!r} is not a ROS type'
        self._channels[(index, channel_id)] = (name, type_name, problem)
        info = topics.get(name)
        if info is None:
            info = topics[name] = TopicInfo(name, type_name, 'cdr', parse_qos(qos), 0,
                                            definition, encoding, type_hash, problem)
        info.message_count += count

    # -- summary properties ---------------------------------------------------------------
    @property
    def complete(self) -> bool:
        """Return True if every file was read to its footer without damage."""
        return not self.damage and all(s.complete for s in self._scans)

    @property
    def message_count(self) -> int:
        """Readable messages in the bag."""
        return sum(t.message_count for t in self.topics.values())

    def time_range_ns(self) -> tuple:
        """
        Return (first, last) log time (ns) of the readable messages; (0, 0) if none.

        Returns:
            ``(first_ns, last_ns)``, ns since the epoch.

        """
        starts, ends = [], []
        for scan in self._scans:
            starts += [c.start_ns for c in scan.chunks] + [m[0] for m in scan.loose]
            ends += [c.end_ns for c in scan.chunks] + [m[0] for m in scan.loose]
        return (min(starts), max(ends)) if starts else (0, 0)

    def describe_topics(self) -> str:
        """One line per topic: name, type, readable messages (and any problem)."""
        if not self.topics:
            return '  (no topics)'
        width = max(len(n) for n in self.topics)
        return '\n'.join(f'  {t.name:<{width}}  {t.type_name or "?"}  ({t.message_count} msgs)'
                         + (f'  [{t.problem}]' if t.problem else '')
                         for t in self.topics.values())

    def describe_damage(self) -> str:
        """Where the damage starts in each file, one line each ('' if none)."""
        return '\n'.join(f'  {d}' for d in self.damage)

    # -- messages -------------------------------------------------------------------------
    def messages(self, topics=None):
        """
        Yield every readable message (of ``topics`` if given) in log-time order.

        Ties come in file order. Chunks are loaded lazily and merged, so memory holds only the
        chunks that overlap in time.

        Args:
            topics: topic names to read; None: all.

        Yields:
            :class:`RawMessage` (log and publish time in ns, CDR bytes).

        """
        wanted = None if topics is None else set(topics)
        buffers = {}
        try:
            yield from self._merge(self._runs(), buffers, wanted)
        finally:
            for buf in buffers.values():
                buf.close()

    def _runs(self) -> list:
        """
        Return the readable chunks, and each file's messages outside chunks, in start order.

        Each as (start ns, file index, chunk index, ref, end ns); the messages outside chunks have
        chunk index -1 and their list (by log time) as ref. Ties in file order.
        """
        runs = []
        for index, scan in enumerate(self._scans):
            runs += [(c.start_ns, index, k, c, c.end_ns) for k, c in enumerate(scan.chunks)]
            if scan.loose:
                loose = sorted(scan.loose, key=lambda m: m[0])
                runs.append((loose[0][0], index, -1, loose, loose[-1][0]))
        runs.sort(key=lambda r: r[:3])
        return runs

    def _merge(self, runs, buffers, wanted):
        heap, next_run, channels = [], 0, self._channels
        while True:
            while next_run < len(runs) and (not heap or runs[next_run][0] <= heap[0][0]):
                _, index, k, ref, _ = runs[next_run]
                next_run += 1
                items = ref if k < 0 else self._load(buffers, index, ref)
                out = []
                for log_ns, pub_ns, channel_id, _, data in items:
                    topic, type_name, _ = channels.get((index, channel_id), (None, '', ''))
                    if topic is not None and (wanted is None or topic in wanted):
                        out.append(RawMessage(topic, type_name, log_ns, pub_ns, data))
                if out:
                    heapq.heappush(heap, (out[0].log_time_ns, index, k, 0, out))
            if not heap:
                return
            _, index, k, pos, out = heapq.heappop(heap)
            # stream this run while it stays ahead of every other run and unloaded chunk
            limit = heap[0][0] if heap else None
            if next_run < len(runs) and (limit is None or runs[next_run][0] < limit):
                limit = runs[next_run][0]
            n = len(out)
            while pos < n and (limit is None or out[pos].log_time_ns <= limit):
                yield out[pos]
                pos += 1
            if pos < n:
                heapq.heappush(heap, (out[pos].log_time_ns, index, k, pos, out))

    def batches(self, topics=None, counts=None, batch_size: int = 4096):
        """
        Yield the messages of :meth:`messages` in lists, in the same order when concatenated.

        When no two chunks overlap in time -- what one recorder writing in order gives -- each
        chunk is a list of its own, read straight from its records with no merge and no
        per-message objects beyond the tuple; otherwise the merge of :meth:`messages`.

        Args:
            topics: topic names to read; None: all.
            counts: if given, a dict: each message read adds 1 to ``counts[topic]``, of any
                topic (those not in ``topics`` too).
            batch_size: messages per list when merging.

        Yields:
            Lists of (log ns, publish ns, topic, CDR bytes) tuples.

        """
        wanted = None if topics is None else set(topics)
        counts = {} if counts is None else counts
        runs, last_end = self._runs(), None
        in_order = True
        for start, _, _, _, end in runs:
            if last_end is not None and start < last_end:
                in_order = False
                break
            last_end = end if last_end is None else max(last_end, end)
        if not in_order:
            yield from self._merged_batches(wanted, counts, batch_size)
            return
        names = {key: topic for key, (topic, _, _) in self._channels.items()}
        buffers: dict = {}
        try:
            for _, index, k, ref, _ in runs:
                keep = {cid: topic for (i, cid), topic in names.items()
                        if i == index and (wanted is None or topic in wanted)}
                if k < 0:
                    per_channel: dict = {}
                    items: list = []
                    for log_ns, pub_ns, cid, _, payload in ref:
                        per_channel[cid] = per_channel.get(cid, 0) + 1
                        if cid in keep:
                            items.append((log_ns, pub_ns, keep[cid], payload))
                else:
                    items, per_channel = self._select(buffers, index, ref, keep)
                for cid, n in per_channel.items():
                    topic = names.get((index, cid))
                    if topic is not None:
                        counts[topic] = counts.get(topic, 0) + n
                if items:
                    yield items
        finally:
            for buf in buffers.values():
                buf.close()

    # -- one chunk (MCAP) or block of rows (sqlite3) ---------------------------------------
    def _handle(self, handles: dict, index: int):
        """Return file ``index`` opened once per iteration (the caller closes ``handles``)."""
        if index not in handles:
            handles[index] = self._storage.open_file(self.files[index])
        return handles[index]

    def _load(self, handles: dict, index: int, ref) -> list:
        """Return (log, publish, channel id, sequence, bytes) of a chunk or block, by log time."""
        items, damage = self._storage.load(self._handle(handles, index), str(self.files[index]),
                                           ref)
        self._late_damage(damage)
        return items

    def _select(self, handles: dict, index: int, ref, keep: dict) -> tuple:
        """
        Return the messages of a chunk or block on the channels in ``keep``, and its counts.

        As ``mcap_scan.chunk_messages``: ([(log, publish, keep[channel id], bytes)],
        {channel id: messages}).
        """
        items, per_channel, damage = self._storage.select(
            self._handle(handles, index), str(self.files[index]), ref, keep)
        self._late_damage(damage)
        return items, per_channel

    def _late_damage(self, damage) -> None:
        """Add the damage of a block that no longer reads (the file changed since), once."""
        if damage is not None and all(str(d) != str(damage) for d in self.damage):
            self.damage.append(damage)

    def _merged_batches(self, wanted, counts, batch_size):
        batch = []
        for m in self.messages():
            counts[m.topic] = counts.get(m.topic, 0) + 1
            if wanted is None or m.topic in wanted:
                batch.append((m.log_time_ns, m.publish_time_ns, m.topic, m.data))
                if len(batch) >= batch_size:
                    yield batch
                    batch = []
        if batch:
            yield batch

    def decode(self, message: RawMessage):
        """
        Return the rclpy message of one :class:`RawMessage`.

        Args:
            message: a message of :meth:`messages`.

        Returns:
            The rclpy message, deserialised as the installed type of its name.

        Raises:
            DecodeError: the type is unknown here, or the bytes are not a valid CDR encoding of
                it.

        """
        from rclpy.serialization import deserialize_message
        try:
            cls = typesupport.message_class(message.type_name)
        except typesupport.UnknownTypeError as exc:
            raise DecodeError(str(exc)) from None
        try:
            return deserialize_message(message.data, cls)
        except Exception as exc:  # rclpy raises assorted types for malformed CDR
            raise DecodeError(f'{message.topic} at {message.log_time_ns} ns does not decode '
                              f'as {message.type_name}: {exc}') from None

    def close(self) -> None:
        """Nothing stays open between iterations; kept for the context-manager protocol."""

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()
