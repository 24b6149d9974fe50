# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Write rosbag2 bags (MCAP storage, ``metadata.yaml`` version 9) that ROS tools accept.

Why the ``mcap`` library (Foxglove's reference Python writer) plus rclpy serialisation rather
than ``rosbags``: the messages we write are rclpy objects built by ``msg_adapters`` and
serialised by ``rclpy.serialization``, i.e. the exact CDR bytes the node publishes, with no
second type system (``rosbags`` brings its own typestore and serialiser, and its writer takes
a single timestamp where MCAP has separate log and publish times). ``mcap`` does the file
format (chunks, zstd, message indexes, summary, CRCs) and nothing else; the rosbag2 layer on
top is small: a bag directory, ``ros2`` profile, ``ros2msg`` schemas with full definitions
(:mod:`typesupport`), channel metadata ``offered_qos_profiles`` (YAML text, v9 spelling) and
``topic_type_hash``, a ``rosbag2`` metadata record, and ``metadata.yaml`` written on close.
``rosbags`` is used by the tests as an independent reader of what this writes.

Layout: ``<bag>/<bag>_<i>.mcap`` (split on ``max_file_bytes``) and ``<bag>/metadata.yaml``.
Times are integer nanoseconds since the epoch of the clock that recorded them.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from footstep_planner.bags import typesupport
from footstep_planner.bags.fast_mcap import FastWriter
from footstep_planner.bags.qos import default_qos, qos_to_dict
from footstep_planner.exceptions import BagError
from mcap.writer import CompressionType
import yaml

METADATA_VERSION = 9
ROS_DISTRO = 'jazzy'
LIBRARY = 'footstep_planner (mcap-python)'

_COMPRESSIONS = {'zstd': CompressionType.ZSTD, 'lz4': CompressionType.LZ4,
                 'none': CompressionType.NONE}


class _Topic:
    __slots__ = ('name', 'type_name', 'qos', 'definition', 'encoding', 'type_hash', 'count',
                 'channel_id')

    def __init__(self, name, type_name, qos, definition, encoding, type_hash):
        self.name, self.type_name, self.qos = name, type_name, qos
        self.definition, self.encoding, self.type_hash = definition, encoding, type_hash
        self.count = 0
        self.channel_id = 0


class BagWriter:
    """
    A rosbag2 MCAP bag being written; use as a context manager or call :meth:`close`.

    Args:
        path: the bag directory (created; an existing non-empty one is refused unless
            ``overwrite``).
        max_file_bytes: split the bag into files of about this size (bytes), like
            ``ros2 bag record --max-bag-size``; None: one file.
        chunk_bytes: MCAP chunk size (bytes): bounds what a crash can lose.
        compression: 'zstd', 'lz4' (the MCAP spec's two, per chunk as rosbag2's MCAP plugin
            does) or 'none'.
        overwrite: remove a previous bag's ``.mcap`` files and ``metadata.yaml`` first (and
            nothing else).
        custom_data: ``custom_data`` of ``metadata.yaml`` (str -> str).

    Raises:
        BagError: bad compression, or a directory that is not empty and not to overwrite.

    """

    def __init__(self, path, *, max_file_bytes: int | None = None,
                 chunk_bytes: int = 768 * 1024, compression: str = 'zstd',
                 overwrite: bool = False, custom_data: dict | None = None):
        self.path = Path(path)
        if compression not in _COMPRESSIONS:
            raise BagError(f"compression must be one of {', '.join(_COMPRESSIONS)}, got "
                           f'{compression!r}')
        self._compression = _COMPRESSIONS[compression]
        self._chunk_bytes = int(chunk_bytes)
        self._max_file_bytes = int(max_file_bytes) if max_file_bytes else None
        self._custom_data = dict(custom_data or {})
        self._prepare_directory(overwrite)
        self._topics: dict = {}
        self._files: list = []      # finished per-file info dicts for metadata.yaml
        # set by _open_next_file (the MCAP writer, its file, that file's stats) and by writes
        self._writer: Any = None
        self._stream: Any = None
        self._file_stats: Any = None
        self._start_ns: Any = None
        self._end_ns: Any = None
        self._closed = False
        self._open_next_file()

    # -- file handling --------------------------------------------------------------------
    def _prepare_directory(self, overwrite: bool) -> None:
        if self.path.exists() and not self.path.is_dir():
            raise BagError(f'{self.path} exists and is not a directory')
        if self.path.is_dir() and any(self.path.iterdir()):
            entries = list(self.path.iterdir())
            ours = all(e.is_file() and (e.suffix == '.mcap' or e.name == 'metadata.yaml')
                       for e in entries)
            if not (overwrite and ours):
                raise BagError(f'{self.path} already exists and is not empty'
                               + ('' if ours else ' (and does not look like a bag)'))
            for entry in entries:
                entry.unlink()
        try:
            self.path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise BagError(f'cannot create bag directory {self.path}: {exc}') from None

    def _open_next_file(self) -> None:
        name = f'{self.path.name}_{len(self._files)}.mcap'
        try:
            self._stream = open(self.path / name, 'wb')
        except OSError as exc:
            raise BagError(f'cannot write {self.path / name}: {exc}') from None
        self._writer = FastWriter(self._stream, chunk_size=self._chunk_bytes,
                                  compression=self._compression)
        self._writer.start(profile='ros2', library=LIBRARY)
        self._file_stats = {'path': name, 'start': None, 'end': None, 'count': 0}
        self._file_bytes = 0
        self._schema_ids: dict = {}
        for topic in self._topics.values():
            self._register(topic)

    def _finish_file(self) -> None:
        self._writer.add_metadata('rosbag2', {
            'serialized_metadata': yaml.safe_dump(self._metadata(partial=True),
                                                  sort_keys=False),
            'ROS_DISTRO': ROS_DISTRO})
        self._writer.finish()
        self._stream.flush()
        os.fsync(self._stream.fileno())
        self._stream.close()
        self._files.append(self._file_stats)

    def _register(self, topic: _Topic) -> None:
        schema_id = self._schema_ids.get(topic.type_name)
        if schema_id is None:
            schema_id = self._writer.register_schema(
                topic.type_name, topic.encoding, topic.definition.encode('utf-8'))
            self._schema_ids[topic.type_name] = schema_id
        metadata = {'offered_qos_profiles': yaml.safe_dump(topic.qos, sort_keys=False).strip()
                    if topic.qos else '',
                    'topic_type_hash': topic.type_hash}
        topic.channel_id = self._writer.register_channel(topic.name, 'cdr', schema_id, metadata)

    # -- public API -----------------------------------------------------------------------
    @property
    def topics(self) -> dict:
        """Topic name -> (type name, message count so far)."""
        return {t.name: (t.type_name, t.count) for t in self._topics.values()}

    @property
    def message_count(self) -> int:
        """Messages written so far."""
        return sum(t.count for t in self._topics.values())

    def add_topic(self, name: str, type_name: str, *, offered_qos_profiles=None,
                  definition: str | None = None, encoding: str = 'ros2msg',
                  type_hash: str | None = None) -> None:
        """
        Declare a topic; declaring it again with the same type does nothing.

        Args:
            name: topic name.
            type_name: ``pkg/msg/Type`` (``pkg/Type`` accepted).
            offered_qos_profiles: the publishers' QoS (``QoSProfile`` or dicts); default: what
                an rclpy publisher of depth 10 offers.
            definition: the message definition; default the installed one, with its
                dependencies (pass the bag's own for a type not installed here).
            encoding: the definition's encoding ('ros2msg' or 'ros2idl').
            type_hash: RIHS01 type hash; default the installed type's.

        Raises:
            BagError: the writer is closed, or the topic exists with another type.

        """
        self._check_open()
        type_name = typesupport.normalize_type_name(type_name)
        existing = self._topics.get(name)
        if existing is not None:
            if existing.type_name != type_name:
                raise BagError(f'topic {name} already has type {existing.type_name}, '
                               f'not {type_name}')
            return
        if definition is None:
            definition = typesupport.message_definition(type_name)
            encoding = 'ros2msg'
        if type_hash is None:
            type_hash = typesupport.type_hash(type_name)
        profiles = offered_qos_profiles if offered_qos_profiles is not None \
            else [default_qos()]
        qos = [qos_to_dict(p) for p in profiles]
        topic = _Topic(name, type_name, qos, definition, encoding, type_hash)
        self._register(topic)
        self._topics[name] = topic

    def write(self, topic: str, data: bytes, log_time_ns: int,
              publish_time_ns: int | None = None) -> None:
        """
        Append one serialised (CDR) message on a declared topic.

        Args:
            topic: a topic declared with :meth:`add_topic`.
            data: the CDR bytes.
            log_time_ns: log (receive) time (ns since the epoch).
            publish_time_ns: publish time (ns); default the log time.

        Raises:
            BagError: the writer is closed, the topic undeclared or a time negative.

        """
        self._check_open()
        entry, log_time_ns, publish_time_ns = self._checked(topic, log_time_ns,
                                                            publish_time_ns)
        # split before a message, never after, so no file is left empty
        if self._max_file_bytes and self._file_bytes >= self._max_file_bytes:
            self._finish_file()
            self._open_next_file()
        entry.count += 1
        # sequence: per-channel counter, as rosbag2 writes it
        self._writer.add_message(entry.channel_id, log_time_ns, data, publish_time_ns,
                                 entry.count)
        self._account(1, log_time_ns, log_time_ns, len(data))

    def _account(self, count: int, lo_ns: int, hi_ns: int, data_bytes: int) -> None:
        """Message count, time range (file and bag) and handed-over size of a write."""
        stats = self._file_stats
        stats['count'] += count
        if stats['start'] is None or lo_ns < stats['start']:
            stats['start'] = lo_ns
        if stats['end'] is None or hi_ns > stats['end']:
            stats['end'] = hi_ns
        if self._start_ns is None or lo_ns < self._start_ns:
            self._start_ns = lo_ns
        if self._end_ns is None or hi_ns > self._end_ns:
            self._end_ns = hi_ns
        # the library holds a chunk in memory before writing it, so the file's size lags:
        # count what has been handed over (record overhead 31 bytes) instead
        self._file_bytes += data_bytes + 31 * count

    def _checked(self, topic: str, log_ns, pub_ns) -> tuple:
        """(topic entry, log ns, publish ns) of a message, or BagError saying what is wrong."""
        entry = self._topics.get(topic)
        if entry is None:
            raise BagError(f'topic {topic} was not declared with add_topic')
        log_ns = int(log_ns)
        pub_ns = log_ns if pub_ns is None else int(pub_ns)
        if log_ns < 0 or pub_ns < 0:
            raise BagError(f'negative timestamp on {topic}: {log_ns} ns')
        return entry, log_ns, pub_ns

    def write_many(self, items) -> None:
        """
        Append many serialised messages, as :meth:`write` would one after the other.

        A replay hands over its inputs this way, for a fraction of a :meth:`write` call per
        message. Every item is checked before any is written.

        Args:
            items: (topic, CDR bytes, log time ns, publish time ns or None) tuples, in order.

        Raises:
            BagError: as :meth:`write`, for the first bad item (nothing written then).

        """
        self._check_open()
        if self._max_file_bytes:   # a split may fall inside the batch: one at a time
            for topic, _, log_ns, pub_ns in items:
                self._checked(topic, log_ns, pub_ns)
            for topic, data, log_ns, pub_ns in items:
                self.write(topic, data, log_ns, pub_ns)
            return
        topics, records, size = self._topics, [], 0
        seqs: dict = {}
        lo: Any = None
        hi: Any = None
        for topic, data, log_ns, pub_ns in items:
            entry, log_ns, pub_ns = self._checked(topic, log_ns, pub_ns)
            if lo is None or log_ns < lo:
                lo = log_ns
            if hi is None or log_ns > hi:
                hi = log_ns
            seq = seqs[topic] = seqs.get(topic, entry.count) + 1
            records.append((entry.channel_id, log_ns, data, pub_ns, seq))
            size += len(data)
        if not records:
            return
        for topic, seq in seqs.items():
            topics[topic].count = seq
        self._writer.add_messages(records)
        self._account(len(records), lo, hi, size)

    def write_message(self, topic: str, msg, log_time_ns: int,
                      publish_time_ns: int | None = None,
                      offered_qos_profiles=None) -> None:
        """
        Serialise an rclpy message (``rclpy.serialization``) and append it.

        Args:
            topic: topic name, declared on first use with the message's type.
            msg: the rclpy message.
            log_time_ns: log time (ns since the epoch).
            publish_time_ns: publish time (ns); default the log time.
            offered_qos_profiles: QoS to declare the topic with on first use.

        Raises:
            BagError: as :meth:`write`.

        """
        from rclpy.serialization import serialize_message
        if topic not in self._topics:
            self.add_topic(topic, typesupport.type_name_of(msg),
                           offered_qos_profiles=offered_qos_profiles)
        self.write(topic, serialize_message(msg), log_time_ns, publish_time_ns)

    def flush(self) -> None:
        """Push the chunk in progress to disk (what a crash would otherwise lose)."""
        self._check_open()
        self._writer.flush()

    def close(self) -> None:
        """
        Finish the MCAP file (summary, indexes) and write ``metadata.yaml``.

        Idempotent: closing a closed writer does nothing.
        """
        if self._closed:
            return
        self._closed = True
        self._finish_file()
        text = yaml.safe_dump({'rosbag2_bagfile_information': self._metadata(partial=False)},
                              sort_keys=False)
        tmp = self.path / 'metadata.yaml.tmp'
        tmp.write_text(text, encoding='utf-8')
        tmp.replace(self.path / 'metadata.yaml')  # atomic: never a half-written metadata

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- metadata -------------------------------------------------------------------------
    def _check_open(self) -> None:
        if self._closed:
            raise BagError(f'bag {self.path} is already closed')

    def _metadata(self, partial: bool) -> dict:
        files = list(self._files)
        if partial:
            files.append(self._file_stats)
        start = self._start_ns or 0
        duration = (self._end_ns - self._start_ns) if self._start_ns is not None else 0
        return {
            'version': METADATA_VERSION,
            'storage_identifier': 'mcap',
            'duration': {'nanoseconds': int(duration)},
            'starting_time': {'nanoseconds_since_epoch': int(start)},
            'message_count': self.message_count,
            'topics_with_message_count': [
                {'topic_metadata': {'name': t.name, 'type': t.type_name,
                                    'serialization_format': 'cdr',
                                    'offered_qos_profiles': t.qos,
                                    'type_description_hash': t.type_hash},
                 'message_count': t.count}
                for t in self._topics.values()],
            'compression_format': '',
            'compression_mode': '',
            'relative_file_paths': [f['path'] for f in files],
            'files': [{'path': f['path'],
                       'starting_time': {'nanoseconds_since_epoch': int(f['start'] or 0)},
                       'duration': {'nanoseconds': int((f['end'] or 0) - (f['start'] or 0))},
                       'message_count': f['count']} for f in files],
            'custom_data': self._custom_data or None,
            'ros_distro': ROS_DISTRO,
        }
