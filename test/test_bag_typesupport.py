# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
typesupport: type names, rclpy classes, full definitions and type hashes.

Definitions with their dependencies are checked against two independent msg parsers
(rosbags' and Foxglove's mcap_ros2), type hashes against rosbags' own RIHS01 computation.
"""
from footstep_planner.bags import typesupport as ts
from mcap_ros2._dynamic import generate_dynamic
from nav_msgs.msg import Odometry
import pytest
from rosbags.typesys import get_types_from_msg, get_typestore, Stores

TYPES = ['nav_msgs/msg/Odometry', 'geometry_msgs/msg/PointStamped',
         'geometry_msgs/msg/WrenchStamped', 'sensor_msgs/msg/JointState',
         'sensor_msgs/msg/Imu', 'trajectory_msgs/msg/JointTrajectory', 'nav_msgs/msg/Path',
         'visualization_msgs/msg/MarkerArray', 'diagnostic_msgs/msg/DiagnosticArray',
         'rosgraph_msgs/msg/Clock', 'rcl_interfaces/msg/Log', 'std_msgs/msg/String']


def test_names_and_classes():
    assert ts.split_type_name('nav_msgs/msg/Odometry') == ('nav_msgs', 'Odometry')
    assert ts.normalize_type_name('geometry_msgs/Point') == 'geometry_msgs/msg/Point'
    assert ts.message_class('nav_msgs/msg/Odometry') is Odometry
    assert ts.type_name_of(Odometry()) == ts.type_name_of(Odometry) == 'nav_msgs/msg/Odometry'
    for bad in ('Odometry', 'std_srvs/srv/Trigger', 'a/b/c/d', ''):
        with pytest.raises(ts.UnknownTypeError):
            ts.split_type_name(bad)
    with pytest.raises(ts.UnknownTypeError, match='not installed'):
        ts.message_class('no_such_msgs/msg/Thing')
    with pytest.raises(ts.UnknownTypeError):
        ts.type_name_of(int)
    assert not ts.is_installed('test_msgs/msg/BasicTypes') and ts.is_installed(TYPES[0])


def test_dependencies_skip_primitives_constants_and_resolve_same_package():
    text = ('# comment with geometry_msgs/Point in it\nint8 LEVEL=1\nstring<=8 name\n'
            'Pose pose  # same package\nstd_msgs/Header header\nfloat64[36] covariance\n'
            'geometry_msgs/msg/Point[] points\nPose other\n')
    assert ts.field_dependencies(text, 'geometry_msgs') == [
        'geometry_msgs/msg/Pose', 'std_msgs/msg/Header', 'geometry_msgs/msg/Point']


@pytest.mark.parametrize('type_name', TYPES)
def test_definitions_parse_in_independent_parsers(type_name):
    definition = ts.message_definition(type_name)
    # Foxglove's decoder builds every type the definition names
    decoders = generate_dynamic(type_name, definition)
    assert type_name in decoders
    # rosbags parses the same text into the same fields as its bundled Jazzy store
    parsed = get_types_from_msg(definition, type_name)
    reference = get_typestore(Stores.ROS2_JAZZY)
    for name, (_, fields) in parsed.items():
        assert [f[0] for f in fields] == [f[0] for f in reference.fielddefs[name][1]], name


@pytest.mark.parametrize('type_name', TYPES)
def test_type_hash_matches_an_independent_computation(type_name):
    store = get_typestore(Stores.ROS2_JAZZY)
    assert ts.type_hash(type_name) == store.hash_rihs01(type_name)


def test_each_dependency_appears_once():
    definition = ts.message_definition('visualization_msgs/msg/MarkerArray')
    headers = [line for line in definition.splitlines() if line.startswith('MSG: ')]
    assert len(headers) == len(set(headers))
    assert 'MSG: std_msgs/Header' in headers and 'MSG: builtin_interfaces/Time' in headers
    assert definition.count(ts.DEFINITION_SEPARATOR) == len(headers)
    assert ts.type_hash('no_such_msgs/msg/Thing') == ''
