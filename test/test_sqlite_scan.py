# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Damaged rosbag2 sqlite3 files, made from a good one written by ``rosbags``, scanned.

Truncated at any length, bytes flipped, tables dropped. The scan never raises, keeps every
row SQLite itself reads from the good file before the damage (rows compared with what
``sqlite3`` gives for the good file, not with the code under test), and says where the
damage starts.
"""
import sqlite3

from footstep_planner.bags import sqlite_salvage, sqlite_scan
from footstep_planner.bags.writer import BagWriter
from hypothesis import given, HealthCheck, settings
from hypothesis import strategies as st
from nav_msgs.msg import Odometry
import pytest
from rclpy.serialization import serialize_message
from sqlite_bags import older_layout, write_db3

T0_NS = 1_600_000_000_000_000_000
N_ROWS = 600


def _odometry(i: int) -> bytes:
    msg = Odometry()
    msg.child_frame_id = 'com'
    # every 50th message is large (a covariance-sized blob of text), so rows with overflow
    # pages are among the damaged ones too
    msg.header.frame_id = 'odom' if i % 50 else 'x' * 9000
    msg.pose.pose.position.x = 0.001 * i
    return serialize_message(msg)


@pytest.fixture(scope='module')
def good(tmp_path_factory):
    """(bytes of a good .db3, {row id: (topic id, timestamp, data)} as SQLite reads them)."""
    tmp = tmp_path_factory.mktemp('sqlite')
    with BagWriter(tmp / 'mcap') as writer:
        for topic in ('/com_state', '/other'):
            writer.add_topic(topic, 'nav_msgs/msg/Odometry')
        for i in range(N_ROWS):
            writer.write('/com_state' if i % 3 else '/other', _odometry(i),
                         T0_NS + 1_000_000 * i, T0_NS + 1_000_000 * i)
    db3 = write_db3(tmp / 'mcap', tmp / 'db') / 'db.db3'
    conn = sqlite3.connect(db3)
    rows = {r[0]: (r[1], r[2], r[3]) for r in
            conn.execute('SELECT id, topic_id, timestamp, data FROM messages')}
    conn.close()
    return _Good(db3.read_bytes(), rows)


class _Good(tuple):
    """(file bytes, rows); a short repr, as hypothesis prints the arguments of a failure."""

    def __new__(cls, data, rows):
        return super().__new__(cls, (data, rows))

    def __repr__(self):
        return f'<good .db3 of {len(self[0])} bytes, {len(self[1])} rows>'


def _scan(tmp_path, data, name='cut.db3'):
    path = tmp_path / name
    path.write_bytes(data)
    scan = sqlite_scan.scan_file(path)
    conn = sqlite_scan.open_database(path) if scan.chunks else None
    found = {}
    try:
        for ref in scan.chunks:
            items, error = sqlite_scan.load_block(conn, ref)
            assert error is None
            found.update({(log, tid): data for log, _, tid, _, data in items})
    finally:
        if conn is not None:
            conn.close()
    found.update({(log, tid): data for log, _, tid, _, data in scan.loose})
    return scan, found


def _by_time(rows):
    return {(t, tid): data for tid, t, data in rows.values()}


def test_good_file_is_complete_in_blocks(tmp_path, good, monkeypatch):
    data, rows = good
    monkeypatch.setattr(sqlite_scan, 'BLOCK_ROWS', 64)
    scan, found = _scan(tmp_path, data)
    assert scan.complete and scan.damage == [] and scan.loose == []
    assert found == _by_time(rows)
    assert len(scan.chunks) == -(-N_ROWS // 64)
    assert sum(scan.counts.values()) == N_ROWS
    assert scan.schema_version == 4
    assert {t.name for t in scan.topics.values()} == {'/com_state', '/other'}
    topic = next(t for t in scan.topics.values() if t.name == '/com_state')
    assert topic.type_name == 'nav_msgs/msg/Odometry' and topic.definition_encoding == 'ros2msg'
    assert 'reliability' in topic.offered_qos_profiles and topic.type_hash.startswith('RIHS01_')


PAGE = 4096   # rosbags' (SQLite's default) page size


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(fraction=st.floats(0.02, 0.999), whole_pages=st.booleans())
def test_truncated_anywhere_keeps_the_rows_before_the_cut(tmp_path, good, fraction,
                                                          whole_pages):
    data, rows = good
    size = int(len(data) * fraction)
    if whole_pages:   # as a file system that lost its last unwritten pages leaves it
        size = max(size // PAGE, 1) * PAGE
    scan, found = _scan(tmp_path, data[:size])
    assert scan.damage and not scan.complete
    expected = _by_time(rows)
    assert all(expected[key] == value for key, value in found.items())
    # every row SQLite itself gives from the cut file, before its first error, is kept --
    # but for a cut inside a page: SQLite reads the missing end of the last page as zeros,
    # which the salvage does not take for a row's bytes (a few rows a page)
    sqlite_rows = {(t, tid) for tid, t in _sqlite_rows(tmp_path / 'cut.db3')}
    if whole_pages:
        assert sqlite_rows <= set(found)
    else:
        assert len(sqlite_rows - set(found)) <= PAGE // 700
    if fraction > 0.2:
        assert len(found) > N_ROWS * (fraction - 0.2)


def _sqlite_rows(path):
    """Return (topic id, timestamp) of the rows stdlib sqlite3 reads, up to an error or bad row."""
    conn = sqlite3.connect(f'file:{path}?mode=ro', uri=True)
    conn.execute('PRAGMA writable_schema = ON')
    out = []
    try:
        for rid, tid, t, payload in conn.execute(
                'SELECT id, topic_id, timestamp, data FROM messages ORDER BY id'):
            if rid != len(out) + 1 or not isinstance(payload, bytes):
                break
            out.append((tid, t))
    except sqlite3.DatabaseError:
        pass
    finally:
        conn.close()
    return out


def test_truncated_half_way_gives_the_first_half_and_says_where(tmp_path, good):
    data, rows = good
    scan, found = _scan(tmp_path, data[:len(data) // 2])
    assert 0.3 * N_ROWS < len(found) < 0.7 * N_ROWS
    text = str(scan.damage[0])
    assert 'cut.db3' in text and 'truncated' in text
    assert any('read from the file' in str(d) for d in scan.damage)


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(pos_fraction=st.floats(0, 1, exclude_max=True), flip=st.integers(1, 255))
def test_flipped_byte_anywhere_never_raises(tmp_path, good, pos_fraction, flip):
    data, rows = good
    damaged = bytearray(data)
    damaged[int(pos_fraction * len(data))] ^= flip
    path = tmp_path / 'flip.db3'
    path.write_bytes(bytes(damaged))
    scan = sqlite_scan.scan_file(path)
    assert sum(scan.counts.values()) <= N_ROWS + len(scan.loose)
    if scan.chunks:
        conn = sqlite_scan.open_database(path)
        try:
            for ref in scan.chunks:
                sqlite_scan.load_block(conn, ref)
                sqlite_scan.block_messages(conn, ref, {1: 'a'})
        finally:
            conn.close()


def test_missing_tables_and_files_that_are_not_bags(tmp_path, good):
    data, _ = good
    for table in ('messages', 'topics'):
        path = tmp_path / f'no_{table}.db3'
        path.write_bytes(data)
        conn = sqlite3.connect(path)
        conn.execute(f'DROP TABLE {table}')
        conn.commit()
        conn.close()
        scan = sqlite_scan.scan_file(path)
        assert not scan.complete
        assert [d.reason for d in scan.damage] == [f'no {table} table (not a rosbag2 bag, '
                                                   'or its start was lost)']
        assert bool(scan.topics) == (table == 'messages')
        assert bool(scan.counts) == (table == 'topics')
    for name, content, reason in [('empty.db3', b'', 'empty file'),
                                  ('text.db3', b'hello' * 100, 'not an SQLite database'),
                                  ('header.db3', data[:50], 'ends inside its header'),
                                  ('one_page.db3', data[:1000], 'no topics table')]:
        path = tmp_path / name
        path.write_bytes(content)
        scan = sqlite_scan.scan_file(path)
        assert not scan.complete and not scan.counts
        assert any(reason in str(d) for d in scan.damage), (name, scan.damage)
    assert 'cannot open' in str(sqlite_scan.scan_file(tmp_path / 'missing.db3').damage[0])


def test_scan_never_writes_the_file(tmp_path, good):
    data, _ = good
    path = tmp_path / 'ro.db3'
    path.write_bytes(data[:len(data) // 3])
    path.chmod(0o444)
    before = sorted(p.name for p in tmp_path.iterdir())
    scan = sqlite_scan.scan_file(path)
    assert scan.counts and path.read_bytes() == data[:len(data) // 3]
    assert sorted(p.name for p in tmp_path.iterdir()) == before


@pytest.mark.parametrize('schema_version', [3, 2])
def test_older_layouts(tmp_path, good, schema_version):
    data, rows = good
    path = tmp_path / 'old.db3'
    path.write_bytes(data)
    older_layout(path, schema_version)
    scan, found = _scan(tmp_path, path.read_bytes(), 'old_copy.db3')
    assert scan.complete and found == _by_time(rows)
    assert scan.schema_version == schema_version
    topic = next(iter(scan.topics.values()))
    assert topic.definition == '' and topic.type_hash == ''
    assert 'reliability' in topic.offered_qos_profiles


def test_block_messages_is_load_block_of_the_wanted_topics(tmp_path, good, monkeypatch):
    data, _ = good
    monkeypatch.setattr(sqlite_scan, 'BLOCK_ROWS', 100)
    path = tmp_path / 'ok.db3'
    path.write_bytes(data)
    scan = sqlite_scan.scan_file(path)
    com = next(t.id for t in scan.topics.values() if t.name == '/com_state')
    conn = sqlite_scan.open_database(path)
    try:
        for ref in scan.chunks:
            items, _ = sqlite_scan.load_block(conn, ref)
            for wanted in ({com: '/com_state'}, {}):
                got, counts, error = sqlite_scan.block_messages(conn, ref, wanted)
                assert error is None
                assert got == [(log, pub, wanted[tid], payload)
                               for log, pub, tid, _, payload in items if tid in wanted]
                assert sum(counts.values()) == len(items)
    finally:
        conn.close()


def test_rows_out_of_time_order_come_out_sorted_within_a_block(tmp_path, good):
    data, _ = good
    path = tmp_path / 'late.db3'
    path.write_bytes(data)
    conn = sqlite3.connect(path)
    conn.execute('UPDATE messages SET timestamp = timestamp - 5000000 WHERE id % 7 = 0')
    conn.commit()
    conn.close()
    scan = sqlite_scan.scan_file(path)
    conn = sqlite_scan.open_database(path)
    try:
        items, _ = sqlite_scan.load_block(conn, scan.chunks[0])
    finally:
        conn.close()
    times = [m[0] for m in items]
    assert times == sorted(times) and len(times) == N_ROWS
    assert scan.chunks[0].start_ns == min(times) and scan.chunks[0].end_ns == max(times)


def test_salvage_reads_the_rows_of_a_file_sqlite_cannot_walk(tmp_path, good):
    """
    Salvage the rows of a file SQLite cannot walk, from its pages.

    The messages table's root page zeroed (as a truncation that lost the B-tree's upper
    pages leaves it): SQLite gives no row; the page salvage gives every row, exactly as the
    good file holds them, and the scan uses it.
    """
    data, rows = good
    path = tmp_path / 'no_root.db3'
    path.write_bytes(data)
    conn = sqlite3.connect(path)
    root = conn.execute("SELECT rootpage FROM sqlite_master WHERE name = 'messages'").fetchone()[0]
    page_size = conn.execute('PRAGMA page_size').fetchone()[0]
    conn.close()
    damaged = bytearray(data)
    damaged[(root - 1) * page_size:root * page_size] = bytes(page_size)
    path.write_bytes(bytes(damaged))
    conn = sqlite_scan.open_database(path)
    try:
        with pytest.raises(sqlite3.DatabaseError):
            conn.execute('SELECT id, data FROM messages ORDER BY id').fetchall()
    finally:
        conn.close()
    salvaged, lost = sqlite_salvage.salvage_messages(path)
    assert lost == 0 and {rid: (tid, t, payload) for rid, tid, t, payload in salvaged} == rows
    assert sqlite_salvage.salvage_messages(path, after_id=N_ROWS - 10)[0] == salvaged[-10:]
    scan, found = _scan(tmp_path, bytes(damaged), 'no_root_copy.db3')
    assert found == _by_time(rows) and scan.chunks == [] and len(scan.damage) == 1
    assert f'{N_ROWS} rows read from the file' in str(scan.damage[0])
