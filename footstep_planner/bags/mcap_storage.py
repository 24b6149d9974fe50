# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The MCAP side of :class:`footstep_planner.bags.reader.BagReader`.

What the reader needs of one MCAP file beyond its scan (:mod:`mcap_scan`): the topics of its
channels, and a chunk's messages read again during an iteration. The same functions, of an
sqlite3 file, are in :mod:`sqlite_storage`; the reader calls whichever its bag's storage is.
Supported: profile ``ros2``, schemas ``ros2msg``/``ros2idl`` (decoding uses the installed type
of that name either way), message encoding ``cdr``.
"""
from __future__ import annotations

from footstep_planner.bags.mcap_scan import (chunk_messages, Damage, load_chunk, open_buffer,
                                             read_chunk, scan_file)

SCHEMA_ENCODINGS = ('ros2msg', 'ros2idl')

__all__ = ['channels', 'load', 'open_file', 'orphans_damage', 'scan_file', 'select']


def channels(scan, declared: dict, damage: list) -> dict:
    """
    Return what the reader needs of one MCAP file's channels.

    Args:
        scan: the file's :class:`footstep_planner.bags.mcap_scan.FileScan`.
        declared: ``metadata.yaml``'s topic metadata by topic name (it wins over the file's).
        damage: list to which a profile other than ``ros2`` is appended.

    Returns:
        Channel id -> (topic, type name, problem, QoS, definition, its encoding, type hash).

    """
    if scan.profile and scan.profile != 'ros2':
        damage.append(Damage(scan.path, 8, f'profile {scan.profile!r}, not ros2; decoding '
                             'may fail'))
    out = {}
    for channel_id, channel in scan.channels.items():
        schema = scan.schemas.get(channel.schema_id)
        meta = declared.get(channel.topic, {})
        out[channel_id] = (
            channel.topic, schema.name if schema else str(meta.get('type', '')),
            _problem(schema, channel),
            meta.get('offered_qos_profiles', channel.metadata.get('offered_qos_profiles', '')),
            schema.data.decode('utf-8', 'replace') if schema else '',
            schema.encoding if schema else '',
            str(meta.get('type_description_hash') or channel.metadata.get('topic_type_hash', '')))
    return out


def _problem(schema, channel) -> str:
    """Return why a channel's messages cannot be decoded, or '' if they can."""
    if schema is None:
        return 'no schema for this channel'
    if schema.encoding not in SCHEMA_ENCODINGS:
        return f'schema encoding {schema.encoding!r} is not supported'
    if channel.message_encoding != 'cdr':
        return f'message encoding {channel.message_encoding!r} is not cdr'
    return ''


def orphans_damage(path: str, orphans: int) -> Damage:
    """Return the damage of ``orphans`` messages on channels the file does not define."""
    return Damage(path, 0, f'{orphans} messages on channels that are not defined (their '
                  'record is damaged)')


def open_file(path):
    """Open one file for an iteration: a read-only mmap (the caller closes it)."""
    return open_buffer(path)


def load(handle, path: str, ref) -> tuple:
    """
    Return one chunk's messages, sorted by log time, and None (no late damage in MCAP).

    Messages are (log ns, publish ns, channel id, sequence, bytes); a chunk that no longer
    reads gives none (its CRC was checked by the scan).
    """
    return load_chunk(handle, ref), None


def select(handle, path: str, ref, keep: dict) -> tuple:
    """
    Return the messages of one chunk on the channels in ``keep``, for a replay's loop.

    Returns:
        ([(log ns, publish ns, ``keep[channel id]``, bytes)], {channel id: messages},
        None), as :func:`footstep_planner.bags.mcap_scan.chunk_messages`.

    """
    data, error = read_chunk(handle, ref)
    items, per_channel = chunk_messages(data, keep) if not error else ([], {})
    return items, per_channel, None
