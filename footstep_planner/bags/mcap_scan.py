# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Tolerant scanning of one MCAP file: every record that can be read, and where damage starts.

The ``mcap`` library's readers stop at the first bad byte with an exception and no position,
and its indexed reader trusts a summary that a crashed recorder never wrote. A bag from a
robot that fell over (power cut, disk full, copied half-way) must still give up everything
before the damage, so this walks the records itself, checking each length against the file
and each chunk against its CRC. Record layouts are the MCAP spec's; schemas, channels and
chunk headers are parsed with the library's own record classes.

A file is memory-mapped. The scan decompresses and CRC-checks each chunk (one at a time) but
keeps only its place, time range and per-channel counts -- no payload is copied out of it;
messages outside chunks (rare) are kept whole. A chunk is decompressed again when it is
loaded for iteration, so a scan costs one pass over the file and little memory.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from io import BytesIO
import mmap
import struct
import zlib

import lz4.frame
from mcap.data_stream import ReadDataStream
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, Footer, Schema
import zstandard

MAGIC = b'\x89MCAP0\r\n'
_RECORD_HEAD = struct.Struct('<BQ')          # opcode, length
_MESSAGE_HEAD = struct.Struct('<HIQQ')       # channel id, sequence, log time, publish time
_MESSAGE_TIME = struct.Struct('<H4xQ')       # channel id, (sequence), log time
_FOOTER_SIZE = 9 + 20                        # record head + summary start/offset + crc
# A chunk claiming more than this is taken as damage, not as a reason to allocate it.
MAX_CHUNK_BYTES = 1 << 30


@dataclass
class Damage:
    """Unreadable bytes in ``file`` from ``offset`` on (or a record there), and why."""

    file: str
    offset: int
    reason: str

    def __str__(self) -> str:
        return f'{self.file} at byte {self.offset}: {self.reason}'


@dataclass
class ChunkRef:
    """Where to find one readable chunk again, and its time range (ns)."""

    offset: int            # of the chunk record's body in the file
    length: int
    start_ns: int
    end_ns: int


@dataclass
class FileScan:
    """What one scan of one file found."""

    path: str
    profile: str = ''
    schemas: dict = field(default_factory=dict)    # id -> Schema
    channels: dict = field(default_factory=dict)   # id -> Channel
    chunks: list = field(default_factory=list)     # ChunkRef, readable only
    loose: list = field(default_factory=list)      # (log, publish, channel id, seq, bytes)
    counts: dict = field(default_factory=dict)     # channel id -> readable messages
    damage: list = field(default_factory=list)
    complete: bool = False                         # footer and closing magic seen


def _stream(body) -> ReadDataStream:
    return ReadDataStream(BytesIO(bytes(body)))


def decompress(compression: str, data, uncompressed_size: int) -> bytes:
    """Return a chunk's records; raises ValueError on anything unexpected."""
    if uncompressed_size > MAX_CHUNK_BYTES:
        raise ValueError(f'chunk claims {uncompressed_size} bytes uncompressed')
    if compression == '':
        out = bytes(data)
    elif compression == 'zstd':
        try:
            # a damaged frame header can claim any size: check it before zstd allocates it
            claimed = zstandard.frame_content_size(bytes(data[:18]))
            if claimed > uncompressed_size:
                raise ValueError(f'zstd frame claims {claimed} bytes, the chunk '
                                 f'{uncompressed_size}')
            out = zstandard.ZstdDecompressor().decompress(
                bytes(data), max_output_size=max(uncompressed_size, 1))
        except zstandard.ZstdError as exc:
            raise ValueError(f'zstd: {exc}') from None
    elif compression == 'lz4':
        try:
            out = lz4.frame.decompress(bytes(data))
        except RuntimeError as exc:
            raise ValueError(f'lz4: {exc}') from None
    else:
        raise ValueError(f'unsupported chunk compression {compression!r}')
    if len(out) != uncompressed_size:
        raise ValueError(f'chunk decompressed to {len(out)} bytes, header says '
                         f'{uncompressed_size}')
    return out


def read_chunk(buf, ref: ChunkRef) -> tuple:
    """Return (records bytes, error or None) of a chunk record body, CRC checked."""
    try:
        chunk = Chunk.read(_stream(buf[ref.offset:ref.offset + ref.length]))
        data = decompress(chunk.compression, chunk.data, chunk.uncompressed_size)
    except Exception as exc:  # untrusted bytes: every parse failure is damage, not a crash
        return b'', f'unreadable chunk ({type(exc).__name__}: {exc})'
    if chunk.uncompressed_crc and zlib.crc32(data) != chunk.uncompressed_crc:
        return b'', 'chunk CRC mismatch (bytes changed inside the chunk)'
    return data, None


def iter_chunk_messages(data: bytes):
    """
    Yield the messages and the schema and channel records of chunk records, in order.

    Stops at the end or at the first malformed record.

    Yields:
        ('message', (log ns, publish ns, channel id, sequence, payload)) /
        ('schema', Schema) / ('channel', Channel) / ('error', (offset in chunk, reason)).

    """
    pos, end = 0, len(data)
    unpack_head, unpack_msg = _RECORD_HEAD.unpack_from, _MESSAGE_HEAD.unpack_from
    while pos < end:
        if end - pos < 9:
            yield 'error', (pos, 'chunk ends inside a record header')
            return
        opcode, length = unpack_head(data, pos)
        body = pos + 9
        if body + length > end:
            yield 'error', (pos, f'record of {length} bytes runs past the chunk end')
            return
        if opcode == Opcode.MESSAGE:
            if length < 22:
                yield 'error', (pos, 'message record too short')
                return
            channel_id, seq, log_ns, pub_ns = unpack_msg(data, body)
            yield 'message', (log_ns, pub_ns, channel_id, seq, data[body + 22:body + length])
        elif opcode in (Opcode.SCHEMA, Opcode.CHANNEL):
            try:
                cls = Schema if opcode == Opcode.SCHEMA else Channel
                yield ('schema' if opcode == Opcode.SCHEMA else 'channel',
                       cls.read(_stream(data[body:body + length])))
            except Exception as exc:  # malformed record inside a chunk whose CRC was not set
                yield 'error', (pos, f'malformed {Opcode(opcode).name.lower()} record ({exc})')
                return
        pos = body + length


def chunk_summary(data: bytes) -> tuple:
    """
    Return what the scan keeps of one chunk's records, with no payload copied out.

    Stops where :func:`iter_chunk_messages` does, for the same reason (a test checks both on
    damaged chunks).

    Args:
        data: the chunk's records (from :func:`read_chunk`).

    Returns:
        ({channel id: messages}, (first, last) log time in ns or None if no message, [the
        Schema and Channel records, in order], (offset in chunk, reason) of the first
        malformed record or None).

    """
    counts: dict = {}
    records, error = [], None
    lo, hi = 1 << 64, -1
    pos, end = 0, len(data)
    unpack_head, unpack_msg = _RECORD_HEAD.unpack_from, _MESSAGE_TIME.unpack_from
    message, schema, channel = Opcode.MESSAGE, Opcode.SCHEMA, Opcode.CHANNEL
    while pos < end:
        if end - pos < 9:
            error = (pos, 'chunk ends inside a record header')
            break
        opcode, length = unpack_head(data, pos)
        body = pos + 9
        if body + length > end:
            error = (pos, f'record of {length} bytes runs past the chunk end')
            break
        if opcode == message:
            if length < 22:
                error = (pos, 'message record too short')
                break
            channel_id, log_ns = unpack_msg(data, body)
            counts[channel_id] = counts.get(channel_id, 0) + 1
            if log_ns < lo:
                lo = log_ns
            if log_ns > hi:
                hi = log_ns
        elif opcode == schema or opcode == channel:
            try:
                records.append((Schema if opcode == schema else Channel).read(
                    _stream(data[body:body + length])))
            except Exception as exc:  # malformed record inside a chunk whose CRC was not set
                error = (pos, f'malformed {Opcode(opcode).name.lower()} record ({exc})')
                break
        pos = body + length
    return counts, ((lo, hi) if hi >= 0 else None), records, error


def _read_summary(buf, scan: FileScan) -> None:
    """
    Schemas and channels repeated in the summary, if the file has an intact footer.

    They name channels whose defining chunk may be the damaged one.
    """
    size = len(buf)
    if size < 8 + _FOOTER_SIZE + 8 or buf[size - 8:] != MAGIC:
        return
    start = size - 8 - _FOOTER_SIZE
    try:
        opcode, length = _RECORD_HEAD.unpack_from(buf, start)
        if opcode != Opcode.FOOTER or length != 20:
            return
        footer = Footer.read(_stream(buf[start + 9:start + 29]))
        pos = footer.summary_start
        while 8 <= pos < start and footer.summary_start:
            opcode, length = _RECORD_HEAD.unpack_from(buf, pos)
            if pos + 9 + length > start:
                return
            if opcode == Opcode.SCHEMA:
                record = Schema.read(_stream(buf[pos + 9:pos + 9 + length]))
                scan.schemas.setdefault(record.id, record)
            elif opcode == Opcode.CHANNEL:
                record = Channel.read(_stream(buf[pos + 9:pos + 9 + length]))
                scan.channels.setdefault(record.id, record)
            pos += 9 + length
    except Exception:  # a damaged summary is only a missing hint; the data scan decides
        return


def _scan_chunk(buf, pos: int, length: int, scan: FileScan) -> None:
    ref = ChunkRef(pos + 9, length, 0, 0)
    data, error = read_chunk(buf, ref)
    if error:
        scan.damage.append(Damage(scan.path, pos, error))
        return
    counts, times, records, failure = chunk_summary(data)
    for record in records:
        (scan.schemas if isinstance(record, Schema) else scan.channels)[record.id] = record
    for channel_id, n in counts.items():
        scan.counts[channel_id] = scan.counts.get(channel_id, 0) + n
    if failure is not None:
        scan.damage.append(Damage(scan.path, pos, f'inside chunk at +{failure[0]}: '
                                  f'{failure[1]}'))
    if times is not None:
        ref.start_ns, ref.end_ns = times
        scan.chunks.append(ref)


def scan_file(path) -> FileScan:
    """Scan one MCAP file; never raises for damaged content (only reports it)."""
    scan = FileScan(str(path))
    try:
        with open(path, 'rb') as fh:
            if fh.seek(0, 2) == 0:
                scan.damage.append(Damage(scan.path, 0, 'empty file'))
                return scan
            buf = mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ)
    except OSError as exc:
        scan.damage.append(Damage(scan.path, 0, f'cannot open: {exc}'))
        return scan
    with buf:
        _scan_buffer(buf, scan)
    return scan


def _scan_buffer(buf, scan: FileScan) -> None:
    size = len(buf)
    if buf[:8] != MAGIC:
        scan.damage.append(Damage(scan.path, 0, 'not an MCAP file (bad magic)'))
        return
    _read_summary(buf, scan)
    pos, unpack_head = 8, _RECORD_HEAD.unpack_from
    while True:
        if pos >= size:
            scan.damage.append(Damage(scan.path, pos, 'file ends without a footer '
                                      '(truncated, or the recorder did not close it)'))
            return
        if size - pos < 9:
            scan.damage.append(Damage(scan.path, pos, 'file ends inside a record header'))
            return
        opcode, length = unpack_head(buf, pos)
        if pos + 9 + length > size:
            scan.damage.append(Damage(scan.path, pos, f'record (opcode {opcode:#x}) of '
                                      f'{length} bytes runs past the end of the file'))
            return
        body = buf[pos + 9:pos + 9 + length] if opcode != Opcode.CHUNK else b''
        try:
            if opcode == Opcode.HEADER:
                scan.profile = _stream(body).read_prefixed_string()
            elif opcode == Opcode.SCHEMA:
                record = Schema.read(_stream(body))
                scan.schemas[record.id] = record
            elif opcode == Opcode.CHANNEL:
                record = Channel.read(_stream(body))
                scan.channels[record.id] = record
            elif opcode == Opcode.CHUNK:
                _scan_chunk(buf, pos, length, scan)
            elif opcode == Opcode.MESSAGE:
                channel_id, seq, log_ns, pub_ns = _MESSAGE_HEAD.unpack_from(body, 0)
                scan.loose.append((log_ns, pub_ns, channel_id, seq, bytes(body[22:])))
                scan.counts[channel_id] = scan.counts.get(channel_id, 0) + 1
            elif opcode == Opcode.FOOTER:
                if buf[pos + 9 + length:pos + 17 + length] != MAGIC:
                    scan.damage.append(Damage(scan.path, pos + 9 + length,
                                              'closing magic missing after the footer'))
                else:
                    scan.complete = True
                return
        except Exception as exc:  # untrusted bytes: a failed parse is damage at this record
            scan.damage.append(Damage(scan.path, pos, f'malformed record (opcode '
                                      f'{opcode:#x}): {type(exc).__name__}: {exc}'))
            return
        # unknown opcodes are skipped by length, as the spec asks readers to
        pos += 9 + length


def load_chunk(buf, ref: ChunkRef) -> list:
    """
    Return the messages of one chunk found readable by the scan, sorted by log time (stable).

    ``buf`` is the file's bytes (an mmap).
    """
    data, error = read_chunk(buf, ref)
    if error:
        return []
    out = [item for kind, item in iter_chunk_messages(data) if kind == 'message']
    out.sort(key=lambda m: m[0])
    return out


def open_buffer(path):
    """Read-only mmap of a non-empty file (the caller closes it)."""
    with open(path, 'rb') as fh:
        return mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ)


def chunk_messages(data: bytes, wanted) -> tuple:
    """
    Return what :func:`load_chunk` gives, of the channels wanted, for a replay's hot loop.

    The payloads of other channels are never copied out. Stops where
    :func:`iter_chunk_messages` does.

    Args:
        data: one chunk's records (from :func:`read_chunk`).
        wanted: channel id -> what to put in each tuple (e.g. its topic).

    Returns:
        ([(log ns, publish ns, ``wanted[channel id]``, payload)] of the channels in
        ``wanted``, sorted by log time (stable); {channel id: messages} of every channel).

    """
    out, counts = [], {}  # type: list, dict
    pos, end, ordered, last = 0, len(data), True, -1
    unpack_head, unpack_msg = _RECORD_HEAD.unpack_from, _MESSAGE_HEAD.unpack_from
    message, schema, channel = Opcode.MESSAGE, Opcode.SCHEMA, Opcode.CHANNEL
    while pos < end:
        if end - pos < 9:
            break
        opcode, length = unpack_head(data, pos)
        body = pos + 9
        pos = body + length
        if pos > end:
            break
        if opcode == message:
            if length < 22:
                break
            channel_id, _, log_ns, pub_ns = unpack_msg(data, body)
            counts[channel_id] = counts.get(channel_id, 0) + 1
            label = wanted.get(channel_id)
            if label is not None:
                out.append((log_ns, pub_ns, label, data[body + 22:pos]))
                if log_ns < last:
                    ordered = False
                last = log_ns
        elif opcode == schema or opcode == channel:
            try:
                (Schema if opcode == schema else Channel).read(_stream(data[body:pos]))
            except Exception:  # the scan reported it: the chunk's messages end here
                break
    if not ordered:
        out.sort(key=lambda m: m[0])
    return out, counts
