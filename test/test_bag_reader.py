# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
BagReader on bags written by rosbag2 itself (test/data/rosbag2) and on generated ones.

Topics, counts and order agree with independent readers (the mcap library, rosbags);
unknown schemas, undecodable messages and broken bag directories are reported, not raised.
"""
import shutil

from footstep_planner.bags.reader import BagReader, DecodeError
from footstep_planner.bags.writer import BagWriter
from footstep_planner.exceptions import BagError
from hypothesis import given, settings
from hypothesis import strategies as st
from mcap.reader import make_reader
from mcap.writer import Writer
from nav_msgs.msg import Odometry
import pytest
from rclpy.serialization import serialize_message
from rosbag2_bags import rosbag2_bag
from rosbags.rosbag2 import Reader as RosbagsReader
from sqlite_bags import DATA_BAGS, older_layout, write_db3
from std_msgs.msg import String
import yaml

T0_NS = 1_650_000_000_000_000_000


def _library_messages(paths):
    out = []
    for path in paths:
        with open(path, 'rb') as fh:
            out += [(c.topic, m.log_time, bytes(m.data))
                    for _, c, m in make_reader(fh).iter_messages(log_time_order=True)]
    return out


@pytest.mark.parametrize('name', ['talker', 'cdr_test'])
def test_rosbag2_bags_match_metadata_and_the_mcap_library(name):
    bag = rosbag2_bag(name)
    reader = BagReader(bag)
    info = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert reader.complete and reader.damage == []
    expected = {t['topic_metadata']['name']: (t['topic_metadata']['type'], t['message_count'])
                for t in info['topics_with_message_count']}
    assert {n: (t.type_name, t.message_count) for n, t in reader.topics.items()} == expected
    got = [(m.topic, m.log_time_ns, bytes(m.data)) for m in reader.messages()]
    assert got == _library_messages(reader.files)
    assert len(got) == info['message_count']
    first, last = reader.time_range_ns()
    assert first == info['starting_time']['nanoseconds_since_epoch']
    assert last - first == info['duration']['nanoseconds']


def test_talker_decodes_with_rclpy_and_bare_file_reads_the_same():
    reader = BagReader(rosbag2_bag('talker'))
    texts = [reader.decode(m).data for m in reader.messages(topics=['/topic'])]
    assert texts == [f'Hello, world! {i}' for i in range(10)]
    bare = BagReader(rosbag2_bag('talker') / 'talker.mcap')
    assert [m[:4] for m in bare.messages()] == [m[:4] for m in reader.messages()]
    assert bare.topics['/rosout'].offered_qos_profiles[0]['reliability'] == 'reliable'
    assert 'rcl_interfaces/msg/Log' in reader.describe_topics()


def test_types_not_installed_are_listed_but_do_not_decode():
    reader = BagReader(rosbag2_bag('cdr_test'))
    assert reader.topics['/test_topic'].definition.startswith('bool bool_value')
    message = next(reader.messages(topics=['/test_topic']))
    with pytest.raises(DecodeError, match='not installed'):
        reader.decode(message)


def _write_bag(path, times_by_topic, **kwargs):
    with BagWriter(path, **kwargs) as writer:
        events = sorted((t, topic) for topic, times in times_by_topic.items() for t in times)
        for t, topic in events:
            writer.write_message(topic, String(data=f'{topic}@{t}'), T0_NS + t)


@settings(max_examples=15, deadline=None)
@given(times=st.lists(st.integers(0, 10**9), min_size=1, max_size=80),
       max_file_bytes=st.sampled_from([None, 600, 3000]))
def test_split_bags_come_out_in_log_time_order(tmp_path_factory, times, max_file_bytes):
    bag = tmp_path_factory.mktemp('r') / 'bag'
    _write_bag(bag, {'/a': times[::2], '/b': times[1::2]}, max_file_bytes=max_file_bytes,
               chunk_bytes=256)
    reader = BagReader(bag)
    got = [(m.log_time_ns, reader.decode(m).data) for m in reader.messages()]
    assert [t for t, _ in got] == sorted(T0_NS + t for t in times)
    _assert_batches_are_the_messages(reader)
    with RosbagsReader(bag) as other:
        assert sorted(ts for _, ts, _ in other.messages()) == [t for t, _ in got]
    assert reader.complete


def test_overlapping_chunks_are_merged_in_time_order(tmp_path):
    """
    Merge chunks that overlap in time into log-time order.

    Two channels written with interleaved, out-of-order times into small chunks: the chunks
    overlap in time, as with a recorder's late-arriving messages.
    """
    path = tmp_path / 'mixed.mcap'
    times = [(5, 'a'), (1, 'b'), (9, 'a'), (2, 'b'), (7, 'b'), (3, 'a'), (8, 'a'), (4, 'b')]
    with open(path, 'wb') as fh:
        writer = Writer(fh, chunk_size=60)
        writer.start(profile='ros2', library='test')
        schema = writer.register_schema('std_msgs/msg/String', 'ros2msg', b'string data\n')
        ids = {c: writer.register_channel(f'/{c}', 'cdr', schema) for c in 'ab'}
        for t, c in times:
            writer.add_message(ids[c], T0_NS + t, serialize_message(String(data=c)), T0_NS + t)
        writer.finish()
    reader = BagReader(path)
    chunks = reader._scans[0].chunks
    assert len(chunks) > 2 and any(a.end_ns > b.start_ns for a, b in zip(chunks, chunks[1:]))
    got = [(m.log_time_ns - T0_NS, m.topic) for m in reader.messages()]
    assert got == sorted((t, f'/{c}') for t, c in times)
    _assert_batches_are_the_messages(reader)


def _assert_batches_are_the_messages(reader):
    """
    Check that batches() (the replay's fast path, or its merge) gives what messages() gives.

    For all topics and for one; it counts every message read of every topic.
    """
    for topics in (None, sorted(reader.topics)[:1]):
        counts = {}
        batched = [m for batch in reader.batches(topics=topics, counts=counts)
                   for m in batch]
        assert batched == [(m.log_time_ns, m.publish_time_ns, m.topic, m.data)
                           for m in reader.messages(topics=topics)]
        assert counts == {name: t.message_count for name, t in reader.topics.items()
                          if t.message_count}


def test_batches_of_rosbag2_bags_and_of_a_truncated_one(tmp_path):
    for name in ('talker', 'cdr_test'):
        _assert_batches_are_the_messages(BagReader(rosbag2_bag(name)))
    bag = tmp_path / 'bag'
    _write_bag(bag, {'/a': range(0, 400, 2), '/b': range(1, 400, 2)}, chunk_bytes=300)
    mcap = next(bag.glob('*.mcap'))
    data = mcap.read_bytes()
    mcap.write_bytes(data[:len(data) // 2])
    reader = BagReader(bag)
    assert reader.damage and 0 < reader.message_count < 400
    _assert_batches_are_the_messages(reader)


def test_unknown_schema_and_undecodable_message_are_reported(tmp_path):
    path = tmp_path / 'odd.mcap'
    with open(path, 'wb') as fh:
        writer = Writer(fh)
        writer.start(profile='ros2', library='test')
        js = writer.register_schema('Thing', 'jsonschema', b'{}')
        odom = writer.register_schema('nav_msgs/msg/Odometry', 'ros2msg', b'')
        c_json = writer.register_channel('/json', 'json', js)
        c_odom = writer.register_channel('/com_state', 'cdr', odom)
        writer.add_message(c_json, T0_NS, b'{}', T0_NS)
        writer.add_message(c_odom, T0_NS + 1, serialize_message(Odometry()), T0_NS + 1)
        writer.add_message(c_odom, T0_NS + 2, b'\x00\x01\x00\x00\xff\xff', T0_NS + 2)
        writer.finish()
    reader = BagReader(path)
    assert 'jsonschema' in reader.topics['/json'].problem
    assert reader.topics['/com_state'].problem == ''
    good, bad = list(reader.messages(topics=['/com_state']))
    assert reader.decode(good).child_frame_id == ''
    with pytest.raises(DecodeError, match='does not decode as nav_msgs/msg/Odometry'):
        reader.decode(bad)


def test_bag_directory_problems(tmp_path):
    with pytest.raises(BagError, match='no such bag'):
        BagReader(tmp_path / 'missing')
    (tmp_path / 'empty').mkdir()
    with pytest.raises(BagError, match='not a bag'):
        BagReader(tmp_path / 'empty')
    (tmp_path / 'old.db3').write_bytes(b'SQLite format 3\0')
    reader = BagReader(tmp_path / 'old.db3')   # an sqlite3 bag, cut inside its header
    assert reader.storage == 'sqlite3' and reader.topics == {} and not reader.complete
    assert 'ends inside its header' in reader.describe_damage()
    # metadata.yaml lost: the .mcap files alone are read, in numeric order
    bag = tmp_path / 'bag'
    _write_bag(bag, {'/a': list(range(0, 3000, 10))}, max_file_bytes=1000, chunk_bytes=300)
    n_files = len(list(bag.glob('*.mcap')))
    assert n_files > 10  # bag_10 must sort after bag_9
    (bag / 'metadata.yaml').unlink()
    reader = BagReader(bag)
    assert [m.log_time_ns - T0_NS for m in reader.messages()] == list(range(0, 3000, 10))
    # a file listed in metadata.yaml that is gone is damage, the rest is read
    bag2 = tmp_path / 'bag2'
    _write_bag(bag2, {'/a': list(range(0, 3000, 10))}, max_file_bytes=1000, chunk_bytes=300)
    (bag2 / 'bag2_1.mcap').unlink()
    reader = BagReader(bag2)
    assert any('missing' in d.reason for d in reader.damage) and not reader.complete
    assert 0 < reader.message_count < 300
    # an unreadable metadata.yaml falls back to the files
    shutil.copytree(bag2, tmp_path / 'bag3')
    (tmp_path / 'bag3' / 'metadata.yaml').write_text('{{{ not yaml')
    reader = BagReader(tmp_path / 'bag3')
    assert any('unreadable' in d.reason for d in reader.damage)
    assert reader.message_count == BagReader(bag2).message_count


_YAML_VALUES = st.recursive(
    st.none() | st.booleans() | st.integers() | st.text(max_size=8),
    lambda children: st.lists(children, max_size=3)
    | st.dictionaries(st.sampled_from(['name', 'type', 'topic_metadata', 'message_count',
                                       'offered_qos_profiles', 'path', 'bag_0.mcap']),
                      children, max_size=3), max_leaves=10)


@settings(max_examples=60, deadline=None)
@given(fields=st.dictionaries(st.sampled_from(
    ['version', 'storage_identifier', 'relative_file_paths', 'topics_with_message_count',
     'compression_mode', 'files', 'starting_time']), _YAML_VALUES, max_size=5))
def test_any_metadata_yaml_gives_a_reader_or_a_bag_error(tmp_path_factory, fields):
    bag = tmp_path_factory.mktemp('meta') / 'bag'
    _write_bag(bag, {'/a': [1, 2, 3]})
    (bag / 'metadata.yaml').write_text(yaml.safe_dump({'rosbag2_bagfile_information': fields}))
    try:
        reader = BagReader(bag)
    except BagError:
        return
    assert [m.log_time_ns - T0_NS for m in reader.messages()] in ([1, 2, 3], [])
    reader.describe_topics()


# -- sqlite3 bags ---------------------------------------------------------------------------
def _stored(reader, topics=None):
    return [(m.topic, m.type_name, m.log_time_ns, bytes(m.data))
            for m in reader.messages(topics=topics)]


@pytest.mark.parametrize('name', sorted(DATA_BAGS))
def test_sqlite3_forms_of_the_rosbag2_bags_read_as_their_mcap_originals(name):
    """
    Read test/data/rosbag2/sqlite3 as the MCAP bags they copy, and as rosbags reads them.

    The same messages as the MCAP bags, written by rosbags.
    """
    sqlite_bag, original = rosbag2_bag(DATA_BAGS[name]), BagReader(rosbag2_bag(name))
    reader = BagReader(sqlite_bag)
    assert reader.storage == 'sqlite3' and reader.complete and reader.damage == []
    assert reader.files == [next(sqlite_bag.glob('*.db3'))]
    assert {n: (t.type_name, t.message_count, t.offered_qos_profiles, t.definition)
            for n, t in reader.topics.items()} == \
        {n: (t.type_name, t.message_count, t.offered_qos_profiles, t.definition)
         for n, t in original.topics.items()}
    assert _stored(reader) == _stored(original)
    assert [m.publish_time_ns for m in reader.messages()] == \
        [m.log_time_ns for m in reader.messages()]   # one time per message in sqlite3
    assert reader.time_range_ns() == original.time_range_ns()
    with RosbagsReader(sqlite_bag) as other:
        assert sorted((c.topic, t, bytes(d)) for c, t, d in other.messages()) == \
            sorted((m.topic, m.log_time_ns, bytes(m.data)) for m in reader.messages())
    _assert_batches_are_the_messages(reader)
    bare = BagReader(reader.files[0])
    assert bare.storage == 'sqlite3' and _stored(bare) == _stored(reader)
    assert {n: t.message_count for n, t in bare.topics.items()} == \
        {n: t.message_count for n, t in reader.topics.items()}


def test_sqlite3_talker_decodes_with_rclpy():
    reader = BagReader(rosbag2_bag(DATA_BAGS['talker']))
    assert [reader.decode(m).data for m in reader.messages(topics=['/topic'])] == \
        [f'Hello, world! {i}' for i in range(10)]
    assert reader.topics['/rosout'].offered_qos_profiles[0]['durability'] == 'transient_local'


@pytest.mark.parametrize('schema_version', [3, 2, 1])
def test_older_sqlite3_layouts_read_the_same(tmp_path, schema_version):
    """
    Read older sqlite3 layouts to the same topics, types and messages.

    Humble's schema 3 (no definitions, no type hash), Foxy's (no schema table) and the
    first one (no QoS column either).
    """
    source = rosbag2_bag(DATA_BAGS['talker'])
    db3 = tmp_path / 'old.db3'
    shutil.copy(next(source.glob('*.db3')), db3)
    older_layout(db3, max(schema_version, 2))
    if schema_version == 1:
        import sqlite3
        conn = sqlite3.connect(db3)
        conn.execute('ALTER TABLE topics DROP COLUMN offered_qos_profiles')
        conn.commit()
        conn.close()
    reader, new = BagReader(db3), BagReader(source)
    assert reader.complete and _stored(reader) == _stored(new)
    assert {n: (t.type_name, t.message_count) for n, t in reader.topics.items()} == \
        {n: (t.type_name, t.message_count) for n, t in new.topics.items()}
    assert reader.topics['/topic'].definition == ''
    qos = reader.topics['/topic'].offered_qos_profiles
    assert (qos == []) if schema_version == 1 else qos[0]['reliability'] == 'reliable'


def test_split_sqlite3_bag_is_merged_in_log_time_order(tmp_path):
    """Two .db3 files whose times interleave, listed in metadata.yaml: one time order."""
    mcap = tmp_path / 'mcap'
    _write_bag(mcap, {'/a': list(range(0, 400, 2)), '/b': list(range(1, 400, 2))})
    bag = tmp_path / 'split'
    bag.mkdir()
    for i, topic in enumerate(['/a', '/b']):
        part = write_db3(mcap, tmp_path / f'part{i}', topics=[topic])
        shutil.move(part / f'part{i}.db3', bag / f'split_{i}.db3')
    meta = yaml.safe_load((part / 'metadata.yaml').read_text())
    meta['rosbag2_bagfile_information']['relative_file_paths'] = ['split_0.db3', 'split_1.db3']
    meta['rosbag2_bagfile_information']['topics_with_message_count'] = []
    (bag / 'metadata.yaml').write_text(yaml.safe_dump(meta))
    reader = BagReader(bag)
    assert reader.storage == 'sqlite3' and len(reader.files) == 2 and reader.complete
    assert [m.log_time_ns - T0_NS for m in reader.messages()] == list(range(400))
    _assert_batches_are_the_messages(reader)
    (bag / 'metadata.yaml').unlink()   # without metadata.yaml: the .db3 files alone
    assert _stored(BagReader(bag)) == _stored(reader)


def _db3_copy(tmp_path, name='bag'):
    """Return a bag directory holding a .db3 copy of a generated 400-message bag."""
    mcap = tmp_path / f'{name}_mcap'
    _write_bag(mcap, {'/a': list(range(0, 4000, 20)), '/b': list(range(10, 4000, 20))})
    return write_db3(mcap, tmp_path / name), BagReader(mcap)


def test_damaged_sqlite3_bags_give_what_can_be_read_and_say_where(tmp_path):
    bag, original = _db3_copy(tmp_path)
    db3 = next(bag.glob('*.db3'))
    data = db3.read_bytes()
    db3.write_bytes(data[:len(data) * 4 // 5])   # its last leaf and index pages lost
    reader = BagReader(bag)
    assert not reader.complete and 0 < reader.message_count < 400
    got = _stored(reader)
    assert got == [m for m in _stored(original) if m in got]   # in order, none altered
    assert 'truncated' in reader.describe_damage()
    _assert_batches_are_the_messages(reader)
    # a missing messages table: the topics are there, with no message
    import sqlite3
    db3.write_bytes(data)
    conn = sqlite3.connect(db3)
    conn.execute('DROP TABLE messages')
    conn.commit()
    conn.close()
    reader = BagReader(bag)
    assert sorted(reader.topics) == ['/a', '/b'] and reader.message_count == 0
    assert 'no messages table' in reader.describe_damage() and not reader.complete
    assert list(reader.messages()) == []


def test_sqlite3_rows_of_unknown_topics_or_formats_are_reported(tmp_path):
    import sqlite3
    bag, _ = _db3_copy(tmp_path)
    db3 = next(bag.glob('*.db3'))
    conn = sqlite3.connect(db3)
    conn.execute("UPDATE topics SET serialization_format = 'json' WHERE name = '/b'")
    conn.execute('UPDATE messages SET topic_id = 9 WHERE id <= 3')
    conn.commit()
    conn.close()
    reader = BagReader(bag)
    assert reader.topics['/b'].problem == "serialization format 'json' is not cdr"
    assert '3 messages of topic ids that are not in its topics table' in \
        reader.describe_damage()
    assert reader.message_count == 397


def test_sqlite3_storage_in_metadata_and_refusals(tmp_path):
    bag, _ = _db3_copy(tmp_path)
    meta_path = bag / 'metadata.yaml'
    meta = yaml.safe_load(meta_path.read_text())
    assert meta['rosbag2_bagfile_information']['storage_identifier'] == 'sqlite3'
    for mode in ('message', 'file'):
        meta['rosbag2_bagfile_information']['compression_mode'] = mode
        meta_path.write_text(yaml.safe_dump(meta))
        with pytest.raises(BagError, match=f'{mode}-compressed bags are not supported'):
            BagReader(bag)
    meta['rosbag2_bagfile_information']['compression_mode'] = ''
    meta['rosbag2_bagfile_information']['storage_identifier'] = 'rosbag_v1'
    meta_path.write_text(yaml.safe_dump(meta))
    with pytest.raises(BagError, match="storage 'rosbag_v1' is not supported, only mcap and "
                                       'sqlite3'):
        BagReader(bag)
    meta_path.unlink()
    for f in bag.glob('*.db3'):
        f.unlink()
    with pytest.raises(BagError, match='not a bag'):
        BagReader(bag)
