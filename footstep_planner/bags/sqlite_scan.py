# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Tolerant scanning of one rosbag2 sqlite3 file (``.db3``): every readable message, and damage.

SQLite was rosbag2's default storage up to Humble: a ``topics`` table (id, name, type,
serialization_format, then offered_qos_profiles, and type_description_hash from schema
version 4), a ``messages`` table (id, topic_id, timestamp = receive time in ns, data = CDR
bytes), from schema version 3 a ``schema`` and a ``metadata`` table, from 4
``message_definitions``. The file is opened read-only with Python's own ``sqlite3``;
nothing is ever written to it.

SQLite has no checksums and stops at the first bad page ("database disk image is
malformed"). A bag from a robot that fell over (power cut, disk full, copied half-way) must
still give up everything before the damage, so:

* a file shorter than its header's page count, or not a whole number of pages, is reported
  as truncated;
* the file is opened with ``writable_schema`` on, which lets SQLite read such a file (its
  tables) instead of refusing all of it;
* the scan walks ``messages`` in row order and checks that each row's bytes can be read
  (overflow pages included), keeping only its place, time and topic -- no payload is copied;
  rows are grouped in blocks of ``BLOCK_ROWS`` that a later read gets again by row range;
* when the file is truncated (SQLite reads the missing end of it as zeros, with no error),
  or the walk stops on a bad page or gives a malformed row, SQLite is not asked for the
  messages again: every row is taken from the file's pages directly
  (:mod:`sqlite_salvage`). Salvaged rows are kept whole in memory, like MCAP's messages
  outside chunks: a damaged file costs memory of its size.

Damage is reported with the row it follows (``Damage.row``), there being no meaningful byte
offset in a B-tree file.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
import sqlite3
import struct

from footstep_planner.bags.sqlite_salvage import MAGIC, page_size_of, salvage_messages

#: rows per block: what one read of the scan's row ranges gets at a time
BLOCK_ROWS = 4096
_U32 = struct.Struct('>I')


@dataclass
class Damage:
    """Unreadable content of ``file`` after message row ``row`` (None: the whole), and why."""

    file: str
    row: int | None
    reason: str

    def __str__(self) -> str:
        where = f' after message row {self.row}' if self.row is not None else ''
        return f'{self.file}{where}: {self.reason}'


@dataclass
class BlockRef:
    """Rows ``first_id`` .. ``last_id`` of ``messages`` found readable, and their times (ns)."""

    first_id: int
    last_id: int
    start_ns: int
    end_ns: int


@dataclass
class Topic:
    """One row of ``topics``, with its type's definition if the file has one."""

    id: int  # noqa: A003 (the topics table's column, as rosbag2 names it)
    name: str
    type_name: str
    serialization_format: str
    offered_qos_profiles: str = ''     # YAML text, as rosbag2 stores it
    type_hash: str = ''
    definition: str = ''
    definition_encoding: str = ''      # 'ros2msg' / 'ros2idl', '' if the file has none


@dataclass
class FileScan:
    """
    What one scan of one file found.

    The bag reader uses the fields it shares with an MCAP scan: ``chunks``, ``loose``,
    ``counts``, ``damage``, ``complete``.
    """

    path: str
    schema_version: int = 0
    topics: dict = field(default_factory=dict)     # topic id -> Topic
    chunks: list = field(default_factory=list)     # BlockRef, readable rows only
    loose: list = field(default_factory=list)      # salvaged (log, publish, topic id, 0, bytes)
    counts: dict = field(default_factory=dict)     # topic id -> readable messages
    damage: list = field(default_factory=list)
    complete: bool = False                         # every table read without damage


def is_sqlite(path) -> bool:
    """Whether the file starts as an SQLite database does."""
    try:
        with open(path, 'rb') as fh:
            return fh.read(len(MAGIC)) == MAGIC
    except OSError:
        return False


def open_database(path) -> sqlite3.Connection:
    """Open ``path`` read-only, reading a truncated file as far as it goes (the caller closes)."""
    uri = Path(path).resolve().as_uri() + '?mode=ro'
    conn = sqlite3.connect(uri, uri=True, check_same_thread=False)
    try:
        conn.execute('PRAGMA query_only = ON')
        # without it SQLite refuses a file shorter than its header's page count outright
        conn.execute('PRAGMA writable_schema = ON')
    except sqlite3.Error:
        conn.close()
        raise
    return conn


def _columns(conn, table: str) -> list:
    return [row[1] for row in conn.execute(f'PRAGMA table_info({table})')]


def _read_topics(conn, tables: set, scan: FileScan) -> None:
    columns = set(_columns(conn, 'topics'))
    wanted = ['id', 'name', 'type', 'serialization_format', 'offered_qos_profiles',
              'type_description_hash']
    select = ', '.join(c if c in columns else "''" for c in wanted)
    definitions: dict = {}
    if 'message_definitions' in tables:
        try:
            for type_name, encoding, text, _ in conn.execute(
                    'SELECT topic_type, encoding, encoded_message_definition, '
                    'type_description_hash FROM message_definitions ORDER BY id'):
                definitions.setdefault(type_name, (str(text or ''), str(encoding or '')))
        except sqlite3.DatabaseError as exc:  # definitions are a hint: decoding needs none
            scan.damage.append(Damage(scan.path, None, f'message_definitions unreadable '
                                      f'({exc})'))
    for tid, name, type_name, fmt, qos, type_hash in conn.execute(
            f'SELECT {select} FROM topics ORDER BY id'):
        text, encoding = definitions.get(type_name, ('', ''))
        scan.topics[int(tid)] = Topic(int(tid), str(name), str(type_name), str(fmt or 'cdr'),
                                      str(qos or ''), str(type_hash or ''), text, encoding)


def _schema_version(conn, tables: set) -> int:
    if 'schema' in tables:
        row = conn.execute('SELECT schema_version FROM schema').fetchone()
        return int(row[0]) if row else 0
    return 2 if 'offered_qos_profiles' in _columns(conn, 'topics') else 1


def _walk_messages(conn, scan: FileScan):
    """
    Add the blocks of the rows the B-tree gives, in row order, to ``scan``.

    Returns:
        (last good row id or None, the error that stopped the walk or None).

    """
    counts, last_id = scan.counts, None
    block: list | None = None   # [the BlockRef being filled, its rows]
    try:
        # substr(data, -1): SQLite reads the whole value (overflow pages too) to give its
        # last byte, so a row whose bytes are gone fails here, not in the replay
        for rid, tid, t_ns, _ in conn.execute(
                'SELECT id, topic_id, timestamp, substr(data, -1) FROM messages ORDER BY id'):
            if type(tid) is not int or type(t_ns) is not int or \
                    (last_id is not None and rid <= last_id):
                # what SQLite makes of a page past the end of a truncated file (zeros)
                raise sqlite3.DatabaseError(f'malformed row (id {rid})')
            if block is None or block[1] >= BLOCK_ROWS:
                if block is not None:
                    scan.chunks.append(block[0])
                block = [BlockRef(rid, rid, t_ns, t_ns), 0]
            ref = block[0]
            ref.last_id = rid
            if t_ns < ref.start_ns:
                ref.start_ns = t_ns
            if t_ns > ref.end_ns:
                ref.end_ns = t_ns
            block[1] += 1
            counts[tid] = counts.get(tid, 0) + 1
            last_id = rid
        error = None
    except sqlite3.DatabaseError as exc:
        error = exc
    if block is not None:
        scan.chunks.append(block[0])
    return last_id, error


def scan_file(path) -> FileScan:
    """Scan one ``.db3`` file; never raises for damaged content (only reports it)."""
    scan = FileScan(str(path))
    try:
        size = Path(path).stat().st_size
    except OSError as exc:
        scan.damage.append(Damage(scan.path, None, f'cannot open: {exc}'))
        return scan
    if size == 0:
        scan.damage.append(Damage(scan.path, None, 'empty file'))
        return scan
    if not is_sqlite(path):
        scan.damage.append(Damage(scan.path, None, 'not an SQLite database (bad header)'))
        return scan
    short = _header_damage(path, size)
    if short is not None:
        scan.damage.append(short)
        if size < 100:
            return scan
    try:
        conn = open_database(path)
    except sqlite3.Error as exc:
        scan.damage.append(Damage(scan.path, None, f'cannot open: {exc}'))
        return scan
    try:
        _scan_tables(conn, scan, truncated=short is not None)
    finally:
        conn.close()
    scan.complete = not scan.damage
    return scan


def _header_damage(path, size: int):
    """Damage if the file is shorter than its header says (a truncated copy), else None."""
    with open(path, 'rb') as fh:
        header = fh.read(100)
    if len(header) < 100:
        return Damage(str(path), None, f'file of {size} bytes ends inside its header')
    page_size = page_size_of(header)
    if page_size is None:
        raw = int.from_bytes(header[16:18], 'big')
        return Damage(str(path), None, f'header names a page size of {raw} bytes')
    pages = _U32.unpack_from(header, 28)[0]
    # the page count is valid when written by a version that kept it (SQLite 2.1)
    if size % page_size or (header[24:28] == header[92:96] and pages * page_size > size):
        return Damage(str(path), None, f'file of {size} bytes, its header says {pages} pages '
                      f'of {page_size} bytes (truncated)')
    return None


def _scan_tables(conn, scan: FileScan, truncated: bool) -> None:
    try:
        tables = {name for (name,) in conn.execute(
            "SELECT name FROM sqlite_master WHERE type = 'table'")}
    except sqlite3.DatabaseError as exc:
        scan.damage.append(Damage(scan.path, None, f'table list unreadable ({exc})'))
        return
    for table in ('topics', 'messages'):
        if table not in tables:
            scan.damage.append(Damage(scan.path, None, f'no {table} table (not a rosbag2 '
                                      'bag, or its start was lost)'))
    try:
        scan.schema_version = _schema_version(conn, tables) if 'topics' in tables else 0
        if 'topics' in tables:
            _read_topics(conn, tables, scan)
    except sqlite3.DatabaseError as exc:
        scan.damage.append(Damage(scan.path, None, f'topics unreadable ({exc})'))
    if 'messages' not in tables:
        return
    if truncated:
        # SQLite reads the missing end of the last page as zeros, with no error: a row
        # there would come out with bytes that were never written
        last_id, error = None, 'file truncated'
    else:
        last_id, error = _walk_messages(conn, scan)
    if error is None:
        return
    # SQLite's view of a damaged file is not to be trusted again (a page past the end of a
    # truncated file reads as zeros): every row is taken from the pages, once, and kept
    scan.chunks, scan.counts = [], {}
    salvaged, lost = salvage_messages(scan.path)
    for rid, tid, t_ns, data in salvaged:
        scan.loose.append((t_ns, t_ns, tid, 0, data))
        scan.counts[tid] = scan.counts.get(tid, 0) + 1
    reason = (f'messages not read through SQLite ({error}); {len(salvaged)} rows read '
              "from the file's pages directly")
    if lost:
        reason += f', {lost} with bytes missing (lost)'
    scan.damage.append(Damage(scan.path, last_id, reason))


def _rows(conn, ref: BlockRef, columns: str):
    return conn.execute(f'SELECT {columns} FROM messages WHERE id BETWEEN ? AND ? '
                        'ORDER BY id', (ref.first_id, ref.last_id))


def load_block(conn, ref: BlockRef) -> tuple:
    """
    Return the messages of one block, sorted by log time (stable: ties in row order).

    Args:
        conn: from :func:`open_database`.
        ref: a block of the scan (row ids, times in ns).

    Returns:
        ([(log ns, publish ns, topic id, 0, bytes)], error text or None).

    """
    out, error = [], None
    try:
        for tid, t_ns, data in _rows(conn, ref, 'topic_id, timestamp, data'):
            if type(t_ns) is not int or type(data) is not bytes:
                raise sqlite3.DatabaseError('malformed row')
            out.append((t_ns, t_ns, tid, 0, data))
    except sqlite3.DatabaseError as exc:  # the file changed since the scan
        error = f'rows {ref.first_id}..{ref.last_id} unreadable ({exc})'
    out.sort(key=lambda m: m[0])
    return out, error


def block_messages(conn, ref: BlockRef, wanted: dict) -> tuple:
    """
    Return what :func:`load_block` gives, of the topics wanted, for a replay's loop.

    As ``mcap_scan.chunk_messages``; the payloads of other topics are not read.

    Args:
        conn: from :func:`open_database`.
        ref: a block of the scan (row ids, times in ns).
        wanted: topic id -> what to put in each tuple (e.g. the topic name).

    Returns:
        ([(log ns, publish ns, ``wanted[topic id]``, bytes)] of the topics in ``wanted``,
        sorted by log time (stable); {topic id: messages} of every topic; error text or
        None).

    """
    out: list = []
    counts: dict = {}
    error, ordered, last = None, True, -1
    ids = ','.join(str(int(t)) for t in wanted)
    # the bytes of the wanted topics only; NULL for the others, which are only counted
    data_column = f'CASE WHEN topic_id IN ({ids}) THEN data END' if ids else 'NULL'
    try:
        for tid, t_ns, data in _rows(conn, ref, f'topic_id, timestamp, {data_column}'):
            if type(t_ns) is not int:
                raise sqlite3.DatabaseError('malformed row')
            counts[tid] = counts.get(tid, 0) + 1
            label = wanted.get(tid)
            if label is not None:
                out.append((t_ns, t_ns, label, data))
                if t_ns < last:
                    ordered = False
                last = t_ns
    except sqlite3.DatabaseError as exc:  # the file changed since the scan
        error = f'rows {ref.first_id}..{ref.last_id} unreadable ({exc})'
    if not ordered:
        out.sort(key=lambda m: m[0])
    return out, counts, error
