# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The ``mcap`` library's Writer with a faster ``add_message`` for chunked files.

A replay writes every input of the bag again, and the library's ``add_message`` builds a
``Message`` dataclass, packs it in five ``struct.pack`` calls and seeks back to patch the
record length for each. :class:`FastWriter` appends the same record with one ``pack`` and
keeps the library's own statistics, chunk builder and message index exactly as
``Writer.add_message`` does, so the file is byte for byte the library's (a test checks it),
and chunk finishing, summary, indexes and CRCs stay the library's code. The costs are in the
design note doc/design/bags_demo.md.

It reaches into the Writer's private state (name-mangled attributes, pinned ``mcap==1.6.0``);
when that state is not there (another version, or chunking off) it uses the library's
``add_message`` unchanged. The library gives that state no types: it is typed ``Any`` here.
"""
from __future__ import annotations

import itertools
import struct
from typing import Any

from mcap.opcode import Opcode
from mcap.records import MessageIndex
from mcap.writer import Writer

#: opcode, record length, channel id, sequence, log time, publish time (MCAP Message record)
_MESSAGE_HEAD = struct.Struct('<BQHIQQ')
_MESSAGE_FIXED = 2 + 4 + 8 + 8


class _MessageIndex(MessageIndex):
    """The library's message index record, written with one ``pack`` instead of two an entry."""

    def write(self, stream) -> None:
        stream.start_record(Opcode.MESSAGE_INDEX)
        stream.write2(self.channel_id)
        stream.write4(len(self.records) * 16)
        stream.write(struct.pack(f'<{2 * len(self.records)}Q',
                                 *itertools.chain.from_iterable(self.records)))
        stream.finish_record()


class FastWriter(Writer):
    """``mcap.writer.Writer`` with a faster ``add_message`` when chunking is on."""

    # the Writer's private (name-mangled) state; mcap publishes no types for it
    _Writer__statistics: Any
    _Writer__chunk_builder: Any
    _Writer__chunk_size: int
    _Writer__maybe_finalize_chunk: Any

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        chunks = getattr(self, '_Writer__chunk_builder', None)
        stats = getattr(self, '_Writer__statistics', None)
        buffer = getattr(getattr(chunks, 'record_writer', None), '_buffer', None)
        finalize = getattr(self, '_Writer__maybe_finalize_chunk', None)
        self._fast = (chunks is not None and stats is not None and buffer is not None
                      and finalize is not None and hasattr(chunks, 'message_indices'))

    def add_message(self, channel_id: int, log_time: int, data: bytes, publish_time: int,
                    sequence: int = 0):
        if not self._fast:
            return super().add_message(channel_id, log_time, data, publish_time, sequence)
        stats = self._Writer__statistics
        if stats.message_count == 0:
            stats.message_start_time = log_time
        elif log_time < stats.message_start_time:
            stats.message_start_time = log_time
        if log_time > stats.message_end_time:
            stats.message_end_time = log_time
        stats.channel_message_counts[channel_id] += 1
        stats.message_count += 1
        chunk = self._Writer__chunk_builder
        if chunk.num_messages == 0:
            chunk.message_start_time = log_time
        elif log_time < chunk.message_start_time:
            chunk.message_start_time = log_time
        if log_time > chunk.message_end_time:
            chunk.message_end_time = log_time
        index = chunk.message_indices.get(channel_id)
        if not index:
            index = chunk.message_indices[channel_id] = _MessageIndex(
                channel_id=channel_id, records=[])
        buffer = chunk.record_writer._buffer  # the builder swaps it when a chunk ends
        index.records.append((log_time, buffer.tell()))
        chunk.num_messages += 1
        buffer.write(_MESSAGE_HEAD.pack(Opcode.MESSAGE, _MESSAGE_FIXED + len(data), channel_id,
                                        sequence, log_time, publish_time))
        buffer.write(data)
        self._Writer__maybe_finalize_chunk()

    def add_messages(self, records) -> None:
        """
        Add many messages, giving the bytes of ``add_message`` called for each in order.

        Per message only its index entry and its record are made; the statistics are updated
        once per run of messages that ends a chunk or the call, and the records joined into
        one write.

        Args:
            records: (channel id, log time ns, data bytes, publish time ns, sequence) tuples.

        """
        if not self._fast:
            for channel_id, log_time, data, publish_time, sequence in records:
                super().add_message(channel_id, log_time, data, publish_time, sequence)
            return
        chunk_size, pack = self._Writer__chunk_size, _MESSAGE_HEAD.pack
        opcode, n = Opcode.MESSAGE, len(records)
        i = 0
        while i < n:   # one segment: up to the message that ends the current chunk
            chunk = self._Writer__chunk_builder
            indices, buffer = chunk.message_indices, chunk.record_writer._buffer
            offset = buffer.tell()
            parts: list = []
            lo: Any = None
            hi: Any = None
            first = i
            while i < n:
                channel_id, log_time, data, publish_time, sequence = records[i]
                i += 1
                index = indices.get(channel_id)
                if not index:
                    index = indices[channel_id] = _MessageIndex(
                        channel_id=channel_id, records=[])
                index.records.append((log_time, offset))
                if lo is None or log_time < lo:
                    lo = log_time
                if hi is None or log_time > hi:
                    hi = log_time
                parts.append(pack(opcode, _MESSAGE_FIXED + len(data), channel_id, sequence,
                                  log_time, publish_time))
                parts.append(data)
                offset += 9 + _MESSAGE_FIXED + len(data)
                if offset > chunk_size:
                    break
            buffer.write(b''.join(parts))
            self._account(chunk, records, first, i, lo, hi)
            self._Writer__maybe_finalize_chunk()

    def _account(self, chunk, records, first: int, end: int, lo: int, hi: int) -> None:
        """
        Count the statistics ``add_message`` keeps, for ``records[first:end]`` added to ``chunk``.

        ``lo`` .. ``hi`` are those records' log times (ns).
        """
        stats = self._Writer__statistics
        if stats.message_count == 0 or lo < stats.message_start_time:
            stats.message_start_time = lo
        if hi > stats.message_end_time:
            stats.message_end_time = hi
        counts = stats.channel_message_counts
        for k in range(first, end):
            counts[records[k][0]] += 1
        stats.message_count += end - first
        if chunk.num_messages == 0 or lo < chunk.message_start_time:
            chunk.message_start_time = lo
        if hi > chunk.message_end_time:
            chunk.message_end_time = hi
        chunk.num_messages += end - first
