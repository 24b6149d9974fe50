# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The rows of a rosbag2 sqlite3 file's ``messages`` table, read from its pages directly.

When SQLite cannot be trusted with a damaged file (truncated, a bad page, a malformed row),
:mod:`sqlite_scan` takes every row from the file's pages here instead: SQLite's record
format (SQLite file format, sections 1.6 and 2.1), every table-leaf cell shaped like a
``messages`` row, overflow chains followed. A truncated file can lose its B-tree's upper
pages (they are allocated as the table grows), which hides from SQLite rows whose own pages
are intact; the pages still hold them.
"""
from __future__ import annotations

import mmap
import struct

MAGIC = b'SQLite format 3\x00'
_LEAF_TABLE_PAGE = 0x0D
_U16, _U32 = struct.Struct('>H'), struct.Struct('>I')
#: record serial type -> byte width of a signed big-endian integer (SQLite file format 2.1)
_INT_WIDTHS = {1: 1, 2: 2, 3: 3, 4: 4, 5: 6, 6: 8}


def _varint(buf, pos: int) -> tuple:
    value = 0
    for i in range(8):
        byte = buf[pos + i]
        value = (value << 7) | (byte & 0x7F)
        if byte < 0x80:
            return value, pos + i + 1
    return (value << 8) | buf[pos + 8], pos + 9


def _record_types(payload: bytes):
    """
    Return (serial types, header size) of a record whose header is shaped like a message row.

    A ``messages`` row's header: id stored as NULL, two integers, a blob; None otherwise.
    """
    header_size, pos = _varint(payload, 0)
    types: list = []
    while pos < header_size and len(types) < 5:
        serial, pos = _varint(payload, pos)
        types.append(serial)
    if len(types) != 4 or pos != header_size or types[0] != 0 or types[3] < 12 \
            or types[3] % 2:
        return None
    return types, header_size


def _message_row(payload: bytes):
    """Return (topic id, timestamp ns, data) of a whole ``messages``-shaped record, else None."""
    shape = _record_types(payload)
    if shape is None:
        return None
    types, body = shape
    values = []
    for serial in types[1:3]:
        if serial in (8, 9):
            values.append(serial - 8)
        elif serial in _INT_WIDTHS:
            width = _INT_WIDTHS[serial]
            values.append(int.from_bytes(payload[body:body + width], 'big', signed=True))
            body += width
        else:
            return None
    if len(payload) - body != (types[3] - 12) // 2:
        return None
    return values[0], values[1], payload[body:]


def salvage_messages(path, after_id=None) -> tuple:
    """
    Return every ``messages`` row found whole in the file's table-leaf pages, by row id.

    Never raises for damaged content.

    Args:
        path: the ``.db3`` file.
        after_id: only rows with a larger row id (all if None).

    Returns:
        ([(row id, topic id, timestamp ns, data)], how many rows shaped like messages lost
        bytes of their overflow pages).

    """
    try:
        with open(path, 'rb') as fh:
            data = mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ)
    except (OSError, ValueError):
        return [], 0
    with data:
        return _salvage(data, after_id)


def page_size_of(header) -> int | None:
    """Return the page size (bytes) a database header names, or None if it is not valid."""
    page_size = _U16.unpack_from(header, 16)[0]
    page_size = 65536 if page_size == 1 else page_size
    if page_size < 512 or page_size & (page_size - 1):
        return None
    return page_size


def _salvage(data, after_id) -> tuple:
    if len(data) < 100 or data[:16] != MAGIC:
        return [], 0
    page_size = page_size_of(data)
    if page_size is None:
        return [], 0
    usable = page_size - data[20]
    # the last page may be cut short: its cells that are whole still count
    n_pages = -(-len(data) // page_size)
    max_local = usable - 35
    min_local = (usable - 12) * 32 // 255 - 23
    found: dict = {}
    lost = 0
    for pgno in range(1, n_pages + 1):
        base = (pgno - 1) * page_size
        head = base + (100 if pgno == 1 else 0)
        if head + 8 > len(data) or data[head] != _LEAF_TABLE_PAGE:
            continue
        n_cells = _U16.unpack_from(data, head + 3)[0]
        for i in range(n_cells):
            try:
                row, missing = _leaf_cell(data, base, head, i, page_size, usable, n_pages,
                                          max_local, min_local)
            except (IndexError, ValueError, struct.error):
                continue  # a damaged or cut-short page: its other cells may be whole
            lost += missing
            if row is not None and (after_id is None or row[0] > after_id):
                found.setdefault(row[0], row)
    return [found[k] for k in sorted(found)], lost


def _leaf_cell(data, base, head, i, page_size, usable, n_pages, max_local, min_local):
    """
    Return the row of cell ``i`` of the table-leaf page at ``base``, and whether it was lost.

    Returns:
        (row or None, 1 if a messages-shaped row lost its overflow bytes else 0).

    """
    ptr = _U16.unpack_from(data, head + 8 + 2 * i)[0]
    if not head - base + 8 <= ptr < page_size:
        return None, 0
    size, pos = _varint(data, base + ptr)
    rowid, pos = _varint(data, pos)
    if size <= max_local:
        local = size
    else:
        local = min_local + (size - min_local) % (usable - 4)
        if local > max_local:
            local = min_local
    if pos + local > min(base + page_size, len(data)):
        return None, 0
    payload = bytes(data[pos:pos + local])
    if local < size:
        parts, remaining, page = [payload], size - local, _U32.unpack_from(data, pos + local)[0]
        while remaining > 0:
            if not 1 <= page <= n_pages:
                # only the start of the record is here: count it if it looks like a message
                return None, int(_message_head(payload))
            start = (page - 1) * page_size
            take = min(remaining, usable - 4)
            if start + 4 + take > len(data):   # in the cut-short last page
                return None, int(_message_head(payload))
            parts.append(bytes(data[start + 4:start + 4 + take]))
            remaining -= take
            page = _U32.unpack_from(data, start)[0]
        payload = b''.join(parts)
    row = _message_row(payload)
    return ((rowid, *row) if row is not None else None), 0


def _message_head(payload: bytes) -> bool:
    """Whether a record's start (its header) is shaped like a ``messages`` row's."""
    try:
        return _record_types(payload) is not None
    except IndexError:
        return False
