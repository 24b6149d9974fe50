# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The sqlite3 side of :class:`footstep_planner.bags.reader.BagReader`.

The functions of :mod:`mcap_storage`, of an sqlite3 file: its ``topics`` rows as the
reader's channels, and a block of rows read again during an iteration. Supported: rosbag2
schema versions 1 to 4 (their ``topics`` name each type, which is decoded with the installed
type; a definition is kept when the file has one), serialization format ``cdr``. An sqlite3
bag has one time per message, its receive time: it is the log and the publish time both.
"""
from __future__ import annotations

from footstep_planner.bags import sqlite_scan
from footstep_planner.bags.sqlite_scan import Damage, scan_file

__all__ = ['channels', 'load', 'open_file', 'orphans_damage', 'scan_file', 'select']


def channels(scan, declared: dict, damage: list) -> dict:
    """
    Return what :func:`footstep_planner.bags.mcap_storage.channels` gives, of ``topics`` rows.

    Args:
        scan: the file's :class:`footstep_planner.bags.sqlite_scan.FileScan`.
        declared: ``metadata.yaml``'s topic metadata by topic name (it wins over the file's).
        damage: unused (an sqlite3 file has no profile to check).

    Returns:
        Topic id -> (topic, type name, problem, QoS, definition, its encoding, type hash).

    """
    out = {}
    for topic_id, topic in scan.topics.items():
        meta = declared.get(topic.name, {})
        problem = ('' if topic.serialization_format == 'cdr' else
                   f'serialization format {topic.serialization_format!r} is not cdr')
        out[topic_id] = (topic.name, topic.type_name, problem,
                         meta.get('offered_qos_profiles', topic.offered_qos_profiles),
                         topic.definition, topic.definition_encoding,
                         str(meta.get('type_description_hash') or topic.type_hash))
    return out


def orphans_damage(path: str, orphans: int) -> Damage:
    """Return the damage of ``orphans`` messages of topic ids the file does not define."""
    return Damage(path, None, f'{orphans} messages of topic ids that are not in its topics '
                  'table')


def open_file(path):
    """Open one file for an iteration: a read-only sqlite3 connection (the caller closes it)."""
    return sqlite_scan.open_database(path)


def load(handle, path: str, ref) -> tuple:
    """
    Return one block's messages, sorted by log time, and its late damage or None.

    Messages are (log ns, publish ns, topic id, 0, bytes); the damage is that of a block the
    scan read that could not be read again (the file changed since).
    """
    items, error = sqlite_scan.load_block(handle, ref)
    return items, _late_damage(path, error)


def select(handle, path: str, ref, keep: dict) -> tuple:
    """
    Return the messages of one block on the topics in ``keep``, for a replay's loop.

    Returns:
        ([(log ns, publish ns, ``keep[topic id]``, bytes)], {topic id: messages}, late
        damage or None), as :func:`footstep_planner.bags.sqlite_scan.block_messages`.

    """
    items, per_channel, error = sqlite_scan.block_messages(handle, ref, keep)
    return items, per_channel, _late_damage(path, error)


def _late_damage(path: str, error) -> Damage | None:
    """Return the damage of a block that no longer reads (``error``), or None."""
    return Damage(path, None, error) if error else None
