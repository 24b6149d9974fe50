# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Read rosbag2 bags, MCAP (Iron and later) or sqlite3 (Humble and earlier).

A bag directory (``metadata.yaml`` + one or more ``.mcap`` or ``.db3`` files, split bags in
order) or a bare ``.mcap`` or ``.db3``, as ``ros2 bag record`` writes them.

Messages come out as serialised CDR bytes in log-time order; :meth:`BagReader.decode` turns
one into the rclpy message with ``rclpy.serialization``, the exact decoder the live node's
subscriptions use, so a replay sees what the node would have seen. Damaged files give up
everything readable; :attr:`BagReader.damage` says where the damage starts and why (see
:mod:`mcap_scan` and :mod:`sqlite_scan`). Supported: MCAP profile ``ros2``, schemas
``ros2msg``/``ros2idl`` (decoding uses the installed type of that name either way), message
encoding ``cdr``; sqlite3 schema versions 1 to 4 (their ``topics`` name each type, which is
decoded with the installed type; a definition is kept when the file has one), ``cdr``.
:meth:`BagReader.batches` gives the same messages a chunk (MCAP) or a block of rows (sqlite3)
at a time, for a replay's loop. An sqlite3 bag has one time per message, its receive time: it
is the log and the publish time both.
"""
from __future__ import annotations

from dataclasses import dataclass
import heapq
from pathlib import Path
import re
from typing import NamedTuple

from footstep_planner.bags import sqlite_scan, typesupport
from footstep_planner.bags.mcap_scan import (chunk_messages, Damage, load_chunk, open_buffer,
                                             read_chunk, scan_file)
from footstep_planner.bags.writer import qos_to_dict
from footstep_planner.exceptions import BagError
import yaml

SCHEMA_ENCODINGS = ('ros2msg', 'ros2idl')
#: storage identifier (metadata.yaml) -> file suffix
STORAGES = {'mcap': '.mcap', 'sqlite3': '.db3'}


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


def _natural_key(path: Path):
    return [int(t) if t.isdigit() else t for t in re.split(r'(\d+)', path.name)]


def _parse_qos(value) -> list:
    """
    Return offered_qos_profiles as v9 dicts; [] if unreadable (it is only a hint).

    As found in metadata.yaml (v9 list, older YAML text) or MCAP channel metadata (YAML text).
    """
    try:
        items = yaml.safe_load(value) if isinstance(value, str) else value
        return [qos_to_dict(p) for p in items or []]
    except Exception:  # malformed QoS text never stops reading the messages
        return []


class BagReader:
    """
    An open bag: scanned here (one pass per file); iterate :meth:`messages`.

    Args:
        path: a bag directory or a bare ``.mcap`` file.

    Raises:
        BagError: no such bag, not a bag, or a storage or compression not supported.

    """

    def __init__(self, path):
        self.path = Path(path)
        self.damage: list = []
        self.metadata: dict | None = None
        self.storage = 'mcap'          # or 'sqlite3', from metadata.yaml or the files
        self.files = self._resolve_files()
        scan = sqlite_scan.scan_file if self.storage == 'sqlite3' else scan_file
        self._scans = [scan(f) for f in self.files]
        for scan in self._scans:
            self.damage.extend(scan.damage)
        self._channels = {}            # (file index, channel id) -> (topic, type, problem)
        self.topics = self._collect_topics()

    # -- locating the files ---------------------------------------------------------------
    def _resolve_files(self) -> list:
        if not self.path.exists():
            raise BagError(f'{self.path}: no such bag (directory, .mcap or .db3 file)')
        if self.path.is_file():
            if self.path.suffix == '.db3' or sqlite_scan.is_sqlite(self.path):
                self.storage = 'sqlite3'
            return [self.path]
        meta_path = self.path / 'metadata.yaml'
        if meta_path.is_file():
            try:
                info = yaml.safe_load(meta_path.read_text(encoding='utf-8'))
                self.metadata = info['rosbag2_bagfile_information']
                if not isinstance(self.metadata, dict):
                    raise ValueError('rosbag2_bagfile_information is not a mapping')
                storage = self.metadata.get('storage_identifier') or self._storage_of_files()
                names = [str(n) for n in self.metadata.get('relative_file_paths') or []]
            except Exception as exc:  # a broken metadata.yaml: fall back to the files
                self.damage.append(Damage(str(meta_path), 0, f'unreadable: {exc}'))
                self.metadata, storage, names = None, self._storage_of_files(), []
            if not isinstance(storage, str) or storage not in STORAGES:
                raise BagError(f'{self.path}: storage {storage!r} is not supported, only '
                               + ' and '.join(STORAGES))
            self.storage = storage
            mode = (self.metadata or {}).get('compression_mode')
            if mode in ('file', 'message'):
                raise BagError(f'{self.path}: {mode}-compressed bags are not supported '
                               '(ros2 bag decompress it first)')
            files = []
            for name in names:
                candidate = self.path / name
                if candidate.is_file():
                    files.append(candidate)
                else:
                    self.damage.append(Damage(str(candidate), 0, 'listed in metadata.yaml '
                                              'but missing'))
            if files:
                return files
        if self.metadata is None:
            self.storage = self._storage_of_files()
        files = sorted(self.path.glob('*' + STORAGES[self.storage]), key=_natural_key)
        if not files:
            raise BagError(f'{self.path}: not a bag (no metadata.yaml and no '
                           f'{STORAGES[self.storage]} file)')
        return files

    def _storage_of_files(self) -> str:
        """A bag directory's storage as its files say: mcap unless it has only .db3 files."""
        if not any(self.path.glob('*.mcap')) and any(self.path.glob('*.db3')):
            return 'sqlite3'
        return 'mcap'

    # -- topics ---------------------------------------------------------------------------
    def _collect_topics(self) -> dict:
        meta_topics = {}
        entries = (self.metadata or {}).get('topics_with_message_count')
        for entry in entries if isinstance(entries, list) else []:
            tm = entry.get('topic_metadata', {}) if isinstance(entry, dict) else {}
            if isinstance(tm, dict) and tm.get('name'):
                meta_topics[tm['name']] = tm
        topics: dict = {}
        channels_of = self._sqlite_channels if self.storage == 'sqlite3' else \
            self._mcap_channels
        for index, scan in enumerate(self._scans):
            channels = channels_of(scan, meta_topics)
            for channel_id, (name, type_name, problem, qos, definition, encoding,
                             type_hash) in channels.items():
                try:
                    type_name = typesupport.normalize_type_name(type_name)
                except typesupport.UnknownTypeError:
                    problem = problem or f'schema name {type_name!r} is not a ROS type'
                self._channels[(index, channel_id)] = (name, type_name, problem)
                info = topics.get(name)
                if info is None:
                    info = TopicInfo(name, type_name, 'cdr', _parse_qos(qos), 0, definition,
                                     encoding, type_hash, problem)
                    topics[name] = info
                info.message_count += scan.counts.get(channel_id, 0)
            orphans = sum(n for cid, n in scan.counts.items() if cid not in channels)
            if orphans and self.storage == 'sqlite3':
                self.damage.append(sqlite_scan.Damage(
                    scan.path, None, f'{orphans} messages of topic ids that are not in its '
                    'topics table'))
            elif orphans:
                self.damage.append(Damage(scan.path, 0, f'{orphans} messages on channels '
                                          'that are not defined (their record is damaged)'))
        for name, tm in meta_topics.items():  # declared topics that had no channel (0 msgs)
            if name not in topics:
                topics[name] = TopicInfo(name, str(tm.get('type', '')),
                                         str(tm.get('serialization_format', 'cdr')),
                                         _parse_qos(tm.get('offered_qos_profiles', '')), 0,
                                         '', '', str(tm.get('type_description_hash', '')))
        return dict(sorted(topics.items()))

    def _mcap_channels(self, scan, meta_topics: dict) -> dict:
        """channel id -> (topic, type name, problem, QoS, definition, its encoding, type
        hash) of one MCAP file's channels."""
        if scan.profile and scan.profile != 'ros2':
            self.damage.append(Damage(scan.path, 8, f'profile {scan.profile!r}, not ros2;'
                                      ' decoding may fail'))
        out = {}
        for channel_id, channel in scan.channels.items():
            schema = scan.schemas.get(channel.schema_id)
            meta = meta_topics.get(channel.topic, {})
            problem = ''
            if schema is None:
                problem = 'no schema for this channel'
            elif schema.encoding not in SCHEMA_ENCODINGS:
                problem = f'schema encoding {schema.encoding!r} is not supported'
            elif channel.message_encoding != 'cdr':
                problem = f'message encoding {channel.message_encoding!r} is not cdr'
            out[channel_id] = (
                channel.topic, schema.name if schema else str(meta.get('type', '')), problem,
                meta.get('offered_qos_profiles',
                         channel.metadata.get('offered_qos_profiles', '')),
                schema.data.decode('utf-8', 'replace') if schema else '',
                schema.encoding if schema else '',
                str(meta.get('type_description_hash')
                    or channel.metadata.get('topic_type_hash', '')))
        return out

    @staticmethod
    def _sqlite_channels(scan, meta_topics: dict) -> dict:
        """What :meth:`_mcap_channels` gives, of one sqlite3 file's ``topics`` rows."""
        out = {}
        for topic_id, topic in scan.topics.items():
            meta = meta_topics.get(topic.name, {})
            problem = ('' if topic.serialization_format == 'cdr' else
                       f'serialization format {topic.serialization_format!r} is not cdr')
            out[topic_id] = (topic.name, topic.type_name, problem,
                             meta.get('offered_qos_profiles', topic.offered_qos_profiles),
                             topic.definition, topic.definition_encoding,
                             str(meta.get('type_description_hash') or topic.type_hash))
        return out

    # -- summary properties ---------------------------------------------------------------
    @property
    def complete(self) -> bool:
        """True if every file was read to its footer without damage."""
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
        buffers = {}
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
        """The open file ``index`` (an mmap, or an sqlite3 connection), opened once per
        iteration; the caller closes ``handles``."""
        if index not in handles:
            handles[index] = (sqlite_scan.open_database(self.files[index])
                              if self.storage == 'sqlite3' else open_buffer(self.files[index]))
        return handles[index]

    def _load(self, handles: dict, index: int, ref) -> list:
        """(log, publish, channel id, sequence, bytes) of one chunk or block, by log time."""
        handle = self._handle(handles, index)
        if self.storage != 'sqlite3':
            return load_chunk(handle, ref)
        items, error = sqlite_scan.load_block(handle, ref)
        self._late_damage(index, error)
        return items

    def _select(self, handles: dict, index: int, ref, keep: dict) -> tuple:
        """([(log, publish, keep[channel id], bytes)], {channel id: messages}) of one chunk
        or block (see ``mcap_scan.chunk_messages``)."""
        handle = self._handle(handles, index)
        if self.storage != 'sqlite3':
            data, error = read_chunk(handle, ref)
            return chunk_messages(data, keep) if not error else ([], {})
        items, per_channel, error = sqlite_scan.block_messages(handle, ref, keep)
        self._late_damage(index, error)
        return items, per_channel

    def _late_damage(self, index: int, error) -> None:
        """A block the scan read that could not be read again (the file changed since)."""
        if error:
            damage = sqlite_scan.Damage(str(self.files[index]), None, error)
            if all(str(d) != str(damage) for d in self.damage):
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
