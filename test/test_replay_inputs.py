# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
replay_inputs: a bag's topics mapped to the planner's inputs by name and type.

By name after --remap; a bag lacking one is refused with a message that lists what it has
and needs.
"""
from types import SimpleNamespace

from footstep_planner.bags.reader import TopicInfo
from footstep_planner.bags.replay_inputs import (absolute, MissingInputsError, parse_remaps,
                                                 resolve_inputs)
from footstep_planner.exceptions import BagError
from hypothesis import given
from hypothesis import strategies as st
import pytest

INPUT_TOPICS = {'com_state': 'com_state', 'zmp': '/zmp'}
INPUT_TYPES = {'com_state': 'nav_msgs/msg/Odometry', 'zmp': 'geometry_msgs/msg/PointStamped'}


def _reader(topics: dict, damage=()):
    infos = {name: TopicInfo(name, type_name, 'cdr', [], 3, '', 'ros2msg', '', problem)
             for name, (type_name, problem) in topics.items()}
    return SimpleNamespace(path='bag', topics=infos, damage=list(damage),
                           describe_topics=lambda: '\n'.join(f'  {n}' for n in infos),
                           describe_damage=lambda: '  damage here')


@given(st.text(st.characters(whitelist_categories=('Ll',)), min_size=1, max_size=8))
def test_names_resolve_in_the_root_namespace(name):
    assert absolute(name) == '/' + name == absolute('/' + name)
    assert parse_remaps([f'{name}:=/x', f' /b{name} := y ']) == {
        f'/{name}': '/x', f'/b{name}': '/y'}


@pytest.mark.parametrize('item', ['a=b', ':=b', 'a:=', ' :=  '])
def test_bad_remaps_are_bag_errors(item):
    with pytest.raises(BagError, match='--remap'):
        parse_remaps([item])


def test_inputs_found_by_name_remap_and_type():
    reader = _reader({'/com_state': ('nav_msgs/msg/Odometry', ''),
                      '/robot/zmp': ('geometry_msgs/msg/PointStamped', ''),
                      '/zmp': ('std_msgs/msg/String', ''), '/imu': ('sensor_msgs/msg/Imu', '')})
    assert resolve_inputs(reader, {'/robot/zmp': '/zmp', '/zmp': '/old_zmp'}, INPUT_TOPICS,
                          INPUT_TYPES) == {'/com_state': 'com_state', '/robot/zmp': 'zmp'}


def test_missing_wrong_type_and_undecodable_inputs_are_listed():
    reader = _reader({'/com_state': ('nav_msgs/msg/Odometry', 'no schema for this channel'),
                      '/zmp': ('std_msgs/msg/String', '')}, damage=['x'])
    with pytest.raises(MissingInputsError) as info:
        resolve_inputs(reader, {}, INPUT_TOPICS, INPUT_TYPES)
    text = str(info.value)
    assert 'lacks planner inputs: com_state, zmp' in text
    assert '/com_state (com_state) cannot be decoded: no schema' in text
    assert '/zmp is std_msgs/msg/String, the zmp input must be' in text
    assert 'damage starts in' in text and text.count('<- missing') == 2
    # only the required roles must be there
    assert resolve_inputs(_reader({'/zmp': ('geometry_msgs/msg/PointStamped', '')}), {},
                          INPUT_TOPICS, INPUT_TYPES, required=['zmp']) == {'/zmp': 'zmp'}
