# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
BagWriter: what it writes is read back by independent readers.

The readers are rosbags, the mcap library and Foxglove's mcap_ros2 schema-driven decoder,
so ros2 bag and Foxglove accept it.
"""
from pathlib import Path

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from footstep_planner.bags import typesupport
from footstep_planner.bags.qos import qos_to_dict
from footstep_planner.bags.writer import BagWriter
from footstep_planner.exceptions import BagError
from geometry_msgs.msg import WrenchStamped
from hypothesis import given, settings
from hypothesis import strategies as st
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from nav_msgs.msg import Odometry
import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosbags.rosbag2 import Reader as RosbagsReader
from rosbags.typesys import get_typestore, Stores
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
from visualization_msgs.msg import Marker, MarkerArray
import yaml

T0_NS = 1_700_000_000_123_456_789


def _odometry(i: int) -> Odometry:
    msg = Odometry()
    msg.header.frame_id = 'odom'
    msg.header.stamp.sec, msg.header.stamp.nanosec = 1_700_000_000 + i, 1000 * i
    msg.child_frame_id = 'com'
    msg.pose.pose.position.x = 0.001 * i
    msg.pose.pose.position.z = 0.803
    msg.twist.twist.linear.y = -0.25 * i
    return msg


def _trajectory() -> JointTrajectory:
    msg = JointTrajectory()
    msg.joint_names = [f'j{k}' for k in range(12)]
    for k in range(3):
        point = JointTrajectoryPoint()
        point.positions = [0.1 * k + 0.01 * j for j in range(12)]
        point.velocities = [0.0] * 12
        point.time_from_start.nanosec = 1_000_000 * (k + 1)
        msg.points.append(point)
    return msg


def _markers() -> MarkerArray:
    marker = Marker()
    marker.ns, marker.id, marker.type = 'footsteps', 3, Marker.CUBE
    marker.pose.position.x, marker.scale.x, marker.color.a = 0.2, 0.24, 1.0
    return MarkerArray(markers=[marker])


def _diagnostics() -> DiagnosticArray:
    status = DiagnosticStatus(level=DiagnosticStatus.WARN, name='footstep_planner: tick',
                              message='p99 over budget',
                              values=[KeyValue(key='tick_p99_us', value='812.5')])
    return DiagnosticArray(status=[status])


SAMPLES = {
    '/com_state': [_odometry(i) for i in range(5)],
    '/joint_trajectory': [_trajectory()],
    '/planned_footstep_markers': [_markers()],
    '/diagnostics': [_diagnostics()],
    '/lfsensor': [WrenchStamped()],
}


def _write_samples(path: Path, **kwargs) -> list:
    """Write SAMPLES interleaved; returns [(topic, msg, log_ns, publish_ns)] in write order."""
    written = []
    with BagWriter(path, **kwargs) as writer:
        k = 0
        for topic, msgs in SAMPLES.items():
            for msg in msgs:
                log_ns = T0_NS + 1_000_000 * k
                writer.write_message(topic, msg, log_ns, log_ns - 250_000)
                written.append((topic, msg, log_ns, log_ns - 250_000))
                k += 1
    return written


def _field(obj, name):
    return obj[name] if isinstance(obj, dict) else getattr(obj, name)


@pytest.mark.parametrize('compression', ['zstd', 'lz4', 'none'])
def test_rosbags_reads_metadata_and_messages(tmp_path, compression):
    bag = tmp_path / 'bag'
    written = _write_samples(bag, compression=compression)
    typestore = get_typestore(Stores.ROS2_JAZZY)
    with RosbagsReader(bag) as reader:
        assert reader.message_count == len(written)
        counts = {c.topic: c.msgcount for c in reader.connections}
        assert counts == {t: len(m) for t, m in SAMPLES.items()}
        types = {c.topic: c.msgtype for c in reader.connections}
        assert types['/com_state'] == 'nav_msgs/msg/Odometry'
        qos = next(c for c in reader.connections if c.topic == '/com_state').ext
        assert qos.offered_qos_profiles[0].reliability.name == 'RELIABLE'
        # rmw_fastrtps' serialize pads messages with sequences past their end, which
        # rosbags' strict size check refuses (rosbag2 and Foxglove ignore it): the
        # schema-driven decode of those is checked in the Foxglove test below
        got = [(c.topic, ts, None if c.topic == '/joint_trajectory'
                else typestore.deserialize_cdr(raw, c.msgtype))
               for c, ts, raw in reader.messages()]
    assert [(t, ts) for t, ts, _ in got] == [(t, log) for t, _, log, _ in written]
    odom = [m for t, _, m in got if t == '/com_state']
    assert [m.pose.pose.position.x for m in odom] == [0.001 * i for i in range(5)]
    assert [m.twist.twist.linear.y for m in odom] == [-0.25 * i for i in range(5)]
    assert odom[3].child_frame_id == 'com' and odom[3].header.stamp.nanosec == 3000
    diag = next(m for t, _, m in got if t == '/diagnostics')
    assert diag.status[0].values[0].key == 'tick_p99_us'


def test_schemas_alone_decode_every_message_like_foxglove(tmp_path):
    """
    Decode every message from the schemas alone, as Foxglove does.

    mcap_ros2 builds its decoder from the schema text only: the definitions must be complete
    (all dependencies), or decoding fails.
    """
    bag = tmp_path / 'bag'
    written = _write_samples(bag)
    with open(bag / 'bag_0.mcap', 'rb') as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == 'ros2'
        decoded = list(reader.iter_decoded_messages())
        summary = reader.get_summary()
    assert len(decoded) == len(written)
    for schema in summary.schemas.values():
        assert schema.encoding == 'ros2msg'
        assert schema.data.decode() == typesupport.message_definition(schema.name)
    for channel in summary.channels.values():
        assert channel.message_encoding == 'cdr'
        qos = yaml.safe_load(channel.metadata['offered_qos_profiles'])
        assert qos[0]['history'] == 'keep_last' and qos[0]['depth'] == 10
        schema = summary.schemas[channel.schema_id]
        assert channel.metadata['topic_type_hash'] == typesupport.type_hash(schema.name)
        assert channel.metadata['topic_type_hash'].startswith('RIHS01_')
    for (schema, channel, message, value), (topic, msg, log_ns, pub_ns) in zip(
            decoded, written):
        assert channel.topic == topic
        assert (message.log_time, message.publish_time) == (log_ns, pub_ns)
    status = next(v for _, c, _, v in decoded if c.topic == '/diagnostics').status[0]
    assert status.name == 'footstep_planner: tick' and status.values[0].value == '812.5'
    traj = next(v for _, c, _, v in decoded if c.topic == '/joint_trajectory')
    assert list(traj.points[2].positions) == pytest.approx([0.2 + 0.01 * j for j in range(12)])
    assert traj.points[1].time_from_start.nanosec == 2_000_000
    marker = next(v for _, c, _, v in decoded if c.topic == '/planned_footstep_markers')
    assert marker.markers[0].scale.x == 0.24 and marker.markers[0].ns == 'footsteps'


def test_metadata_yaml_has_version_9_fields(tmp_path):
    bag = tmp_path / 'bag'
    written = _write_samples(bag)
    info = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert info['version'] == 9 and info['storage_identifier'] == 'mcap'
    for key in ('duration', 'starting_time', 'message_count', 'topics_with_message_count',
                'compression_format', 'compression_mode', 'relative_file_paths', 'files',
                'custom_data', 'ros_distro'):
        assert key in info
    logs = [log for _, _, log, _ in written]
    assert info['starting_time']['nanoseconds_since_epoch'] == min(logs)
    assert info['duration']['nanoseconds'] == max(logs) - min(logs)
    assert info['message_count'] == len(written) == info['files'][0]['message_count']
    assert info['relative_file_paths'] == ['bag_0.mcap'] == [f['path'] for f in info['files']]
    topic = next(t for t in info['topics_with_message_count']
                 if t['topic_metadata']['name'] == '/joint_trajectory')
    assert topic['message_count'] == 1
    meta = topic['topic_metadata']
    assert meta['type'] == 'trajectory_msgs/msg/JointTrajectory'
    assert meta['serialization_format'] == 'cdr'
    assert isinstance(meta['offered_qos_profiles'], list)  # v9: a list, not YAML text
    # the MCAP file carries the same metadata for tools that only get the .mcap
    with open(bag / 'bag_0.mcap', 'rb') as fh:
        records = list(make_reader(fh).iter_metadata())
    assert records[0].name == 'rosbag2' and records[0].metadata['ROS_DISTRO'] == 'jazzy'
    assert yaml.safe_load(records[0].metadata['serialized_metadata'])['message_count'] == \
        len(written)


@settings(max_examples=15, deadline=None)
@given(sizes=st.lists(st.integers(0, 3000), min_size=1, max_size=60),
       max_file_bytes=st.integers(2_000, 20_000))
def test_split_bags_keep_every_message_in_order(tmp_path_factory, sizes, max_file_bytes):
    from std_msgs.msg import String
    bag = tmp_path_factory.mktemp('split') / 'bag'
    with BagWriter(bag, max_file_bytes=max_file_bytes, chunk_bytes=4096,
                   compression='none') as writer:
        for k, size in enumerate(sizes):
            writer.write_message('/text', String(data='x' * size), T0_NS + k)
    info = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    names = info['relative_file_paths']
    assert names == [f'bag_{i}.mcap' for i in range(len(names))]
    assert sum(f['message_count'] for f in info['files']) == len(sizes)
    with RosbagsReader(bag) as reader:
        got = [(ts, len(raw)) for _, ts, raw in reader.messages()]
    assert [ts for ts, _ in got] == [T0_NS + k for k in range(len(sizes))]
    # every file holds messages; all but the last reached the size limit before the split
    assert all(f['message_count'] >= 1 for f in info['files'])
    disk = [(bag / name).stat().st_size for name in names]
    assert all(size >= max_file_bytes for size in disk[:-1])
    assert len(names) > 1 or sum(s + 40 for s in sizes[:-1]) < max_file_bytes


def test_qos_profiles_from_rclpy_and_older_bags():
    profile = QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    out = qos_to_dict(profile)
    assert (out['reliability'], out['durability'], out['depth']) == \
        ('best_effort', 'transient_local', 1)
    # rosbag2 v4-v8 wrote the rmw enum integers
    old = qos_to_dict({'history': 3, 'depth': 0, 'reliability': 1, 'durability': 2,
                       'liveliness': 1, 'deadline': {'sec': 0, 'nsec': 0}})
    assert (old['history'], old['reliability'], old['durability'], old['liveliness']) == \
        ('unknown', 'reliable', 'volatile', 'automatic')
    assert old['lifespan'] == {'sec': 0, 'nsec': 0}


def test_refuses_misuse_with_bag_errors(tmp_path):
    bag = tmp_path / 'bag'
    with BagWriter(bag) as writer:
        writer.write_message('/com_state', _odometry(0), T0_NS)
        with pytest.raises(BagError, match='already has type'):
            writer.add_topic('/com_state', 'std_msgs/msg/String')
        with pytest.raises(BagError, match='not declared'):
            writer.write('/nope', b'\0\1\0\0', T0_NS)
        with pytest.raises(BagError, match='negative'):
            writer.write('/com_state', b'\0\1\0\0', -1)
        with pytest.raises(typesupport.UnknownTypeError):
            writer.add_topic('/x', 'no_such_pkg/msg/Thing')
    with pytest.raises(BagError, match='closed'):
        writer.write('/com_state', b'', T0_NS)
    writer.close()  # idempotent
    with pytest.raises(BagError, match='not empty'):
        BagWriter(bag)
    (tmp_path / 'other').mkdir()
    (tmp_path / 'other' / 'notes.txt').write_text('keep me')
    with pytest.raises(BagError, match='does not look like a bag'):
        BagWriter(tmp_path / 'other', overwrite=True)
    assert (tmp_path / 'other' / 'notes.txt').exists()
    with BagWriter(bag, overwrite=True, compression='none') as writer:
        writer.write_message('/com_state', _odometry(1), T0_NS)
    with RosbagsReader(bag) as reader:
        assert reader.message_count == 1


def test_foreign_definition_is_copied_verbatim(tmp_path):
    """
    Write a type not installed here with the bag's own definition.

    A type from another robot's bag keeps its definition, so the copy stays decodable
    elsewhere.
    """
    bag = tmp_path / 'bag'
    definition = 'float64 x\nstring label\n'
    with BagWriter(bag) as writer:
        writer.add_topic('/foreign', 'their_msgs/msg/Thing', definition=definition)
        writer.write('/foreign', bytes.fromhex('00010000000000000000f03f020000006100'),
                     T0_NS)
    with open(bag / 'bag_0.mcap', 'rb') as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        (_, _, _, value), = list(reader.iter_decoded_messages())
    assert value.x == 1.0 and value.label == 'a'


@settings(max_examples=10, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(['/a', '/b']), st.binary(max_size=400),
                          st.integers(0, 10**9)), max_size=60),
       st.sampled_from([None, 2000]))
def test_write_many_is_write_one_by_one(tmp_path_factory, items, max_file_bytes):
    """
    Check that the replay's batched writes give the same bag as write() calls.

    Same messages, times, sequence numbers, metadata; a bad item writes nothing and raises a
    BagError.
    """
    bags = []
    for batched in (False, True):
        bag = tmp_path_factory.mktemp('w') / 'bag'
        with BagWriter(bag, chunk_bytes=1000, max_file_bytes=max_file_bytes) as writer:
            for topic in ('/a', '/b'):
                writer.add_topic(topic, 'std_msgs/msg/String')
            rows = [(topic, data, T0_NS + t, T0_NS + t // 2) for topic, data, t in items]
            if batched:
                half = len(rows) // 2
                writer.write_many(rows[:half])
                with pytest.raises(BagError, match='not declared'):
                    writer.write_many([('/a', b'x', T0_NS, T0_NS), ('/c', b'', T0_NS, None)])
                writer.write_many(rows[half:])
            else:
                for row in rows:
                    writer.write(*row)
        bags.append(bag)
    contents = []
    for bag in bags:
        with open(next(bag.glob('*_0.mcap')), 'rb') as fh:
            got = [(c.topic, m.log_time, m.publish_time, m.sequence, m.data)
                   for _, c, m in make_reader(fh).iter_messages(log_time_order=False)]
        meta = yaml.safe_load((bag / 'metadata.yaml').read_text())
        contents.append((got, meta['rosbag2_bagfile_information']['files'],
                         meta['rosbag2_bagfile_information']['topics_with_message_count']))
    assert contents[0] == contents[1]
