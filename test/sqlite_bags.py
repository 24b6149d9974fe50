# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Test helper: sqlite3 (``.db3``) copies of bags, written with ``rosbags``.

For the tests and for ``test/data/rosbag2/sqlite3`` (``python test/sqlite_bags.py`` writes
those again).

:func:`write_db3` copies a bag message by message -- topics, types, QoS, definitions, receive
times and CDR bytes -- into a rosbag2 sqlite3 bag (``rosbags`` writes schema version 4 with
metadata.yaml version 8); :func:`older_layout` turns such a file into the table layout of an
older rosbag2 (Humble's schema 3, Foxy's schema-less one), as they wrote it.
"""
from pathlib import Path
import sqlite3
import sys

ROSBAG2_BAGS = Path(__file__).resolve().parent / 'data' / 'rosbag2'
#: MCAP test bag -> where its sqlite3 copy lives (the layout of ros2/rosbag2's resources)
DATA_BAGS = {'talker': 'sqlite3/talker', 'cdr_test': 'sqlite3/cdr_test'}


def write_db3(source, out, topics=None):
    """
    Write the messages of the bag ``source`` to a new sqlite3 bag directory ``out``.

    ``topics`` limits them. Returns ``out`` (its file: ``out/<name>.db3``).

    The topics (QoS as ``rosbags`` parses them) come from ``rosbags``' reader, the messages
    from ours: ``rosbags`` 0.11.9 yields no message of ``talker.mcap``, whose 20 ours reads
    as the mcap library does (test_bag_reader checks that).
    """
    from footstep_planner.bags.reader import BagReader
    from rosbags.rosbag2 import Reader, StoragePlugin, Writer
    from rosbags.typesys import get_types_from_msg, get_typestore, Stores
    store = get_typestore(Stores.ROS2_JAZZY)
    out = Path(out)
    with Reader(source) as reader, Writer(out, version=8,
                                          storage_plugin=StoragePlugin.SQLITE3) as writer:
        conns = {}
        for c in reader.connections:
            if topics is not None and c.topic not in topics:
                continue
            if c.msgtype not in store.fielddefs and c.msgdef.data:
                store.register(get_types_from_msg(c.msgdef.data, c.msgtype))
            msgdef = c.msgdef.data or store.generate_msgdef(c.msgtype, ros_version=2)[0]
            conns[c.topic] = writer.add_connection(
                c.topic, c.msgtype, msgdef=msgdef,
                rihs01=c.digest or store.hash_rihs01(c.msgtype),
                serialization_format=c.ext.serialization_format,
                offered_qos_profiles=c.ext.offered_qos_profiles)
        for m in BagReader(source).messages(topics=list(conns)):
            writer.write(conns[m.topic], m.log_time_ns, m.data)
    return out


def older_layout(db3, schema_version: int) -> None:
    """
    Make the rosbags-written ``db3`` (schema 4) one as an older rosbag2 wrote it.

    3 (Humble) has no ``message_definitions`` and no type hashes; 2 (Foxy) not the
    ``schema`` and ``metadata`` tables either.
    """
    conn = sqlite3.connect(db3)
    try:
        conn.execute('DROP TABLE message_definitions')
        conn.execute('ALTER TABLE topics DROP COLUMN type_description_hash')
        if schema_version >= 3:
            conn.execute('UPDATE schema SET schema_version = ?', (schema_version,))
        else:
            conn.execute('DROP TABLE schema')
            conn.execute('DROP TABLE metadata')
        conn.commit()
    finally:
        conn.close()


def main() -> int:
    for name, target in DATA_BAGS.items():
        out = ROSBAG2_BAGS / target
        if out.exists():
            print(f'{out} exists: remove it first', file=sys.stderr)
            return 1
        out.parent.mkdir(parents=True, exist_ok=True)
        write_db3(ROSBAG2_BAGS / name, out)
        print(f'wrote {out}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
