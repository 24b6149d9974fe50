# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
doc/foxglove_layout.json, the Foxglove layout for the demo's bag, against the code.

A layout Foxglove loads (panel ids ``Type!id``, a config for each, a layout tree over them),
whose every topic is one the demo records (``footstep_planner.demo.session.RECORDED_TOPICS``),
whose every message path names fields of that topic's type (the types the nodes publish and
subscribe, from their own tables), and whose diagnostics filters name statuses and keys the
planner and the bridge publish.
"""
import json
from pathlib import Path
import re

from footstep_planner.bags import typesupport
from footstep_planner.bags.replay_inputs import absolute
import pytest

LAYOUT = Path(__file__).resolve().parents[1] / 'doc' / 'foxglove_layout.json'
#: panel types used, as Foxglove names them in panel ids
PANEL_TYPES = {'3D', 'Plot', 'StateTransitions', 'RawMessages', 'DiagnosticSummary',
               'DiagnosticStatusPanel', 'Tab'}
NUMERIC = {'double', 'float', 'int8', 'uint8', 'int16', 'uint16', 'int32', 'uint32', 'int64',
           'uint64', 'octet'}
_TOKEN = re.compile(r'\.([A-Za-z_]\w*)|\[([^\]]*)\]|\{([^}]*)\}')
_FILTER = re.compile(r'^(\w+)=="([^"]*)"$')


@pytest.fixture(scope='module')
def layout():
    return json.loads(LAYOUT.read_text())


def _leaves(node):
    """Panel ids of a layout tree (a panel id, or a split of two trees)."""
    if isinstance(node, str):
        return [node]
    assert set(node) >= {'first', 'second', 'direction'}, node
    assert node['direction'] in ('row', 'column')
    assert 0 < node.get('splitPercentage', 50) < 100
    return _leaves(node['first']) + _leaves(node['second'])


def _panel_ids(layout):
    """Every panel id placed in the layout, tabs followed."""
    out, todo = [], [layout['layout']]
    while todo:
        for panel in _leaves(todo.pop()):
            out.append(panel)
            if panel.startswith('Tab!'):
                todo += [tab['layout'] for tab in layout['configById'][panel]['tabs']]
    return out


def _message_paths(layout):
    """
    Return (panel id, message path) of every topic reference of the layout.

    Plotted series, raw messages, diagnostics topics, and the 3D panel's topics (a bare
    topic name).
    """
    out = []
    for panel, config in layout['configById'].items():
        out += [(panel, p['value']) for p in config.get('paths', [])]
        out += [(panel, config[k]) for k in ('topicPath', 'topicToRender') if k in config]
        out += [(panel, topic) for topic in config.get('topics', {})]
    return out


def _topic_of(path: str) -> str:
    return re.match(r'/[\w/]*\w', path).group(0)


def _recorded_types() -> dict:
    """Topic -> message class, for the demo's topics the nodes' own tables type."""
    from footstep_planner.nodes.planner_node import OUTPUTS
    from msg_adapters.planner_inputs import PLANNER_INPUTS
    types = {absolute(name): cls for name, cls in OUTPUTS.items()}
    types.update({absolute(role): cls for role, (cls, _) in PLANNER_INPUTS.items()})
    return types


def _resolve(cls, path: str):
    """
    Resolve a Foxglove message path ``/topic.field[:]{key=="x"}.value`` on ``cls``.

    Returns (type of the field the path ends on, [(filter field, value)]); AssertionError
    naming what does not exist.
    """
    rest = path[len(_topic_of(path)):]
    assert ''.join(m.group(0) for m in _TOKEN.finditer(rest)) == rest, f'{path}: syntax'
    current, filters = typesupport.type_name_of(cls), []
    for field, index, condition in (m.groups() for m in _TOKEN.finditer(rest)):
        if field is not None:
            assert '/' in current and not current.startswith('sequence<'), \
                f'{path}: .{field} on {current}'
            fields = typesupport.message_class(current).get_fields_and_field_types()
            assert field in fields, f'{path}: {current} has no field {field!r}'
            current = _full_name(fields[field])
        elif index is not None:
            assert current.startswith('sequence<') or current.endswith(']'), \
                f'{path}: [{index}] on {current}'
            current = _full_name(current[len('sequence<'):-1] if current.startswith(
                'sequence<') else current[:current.index('[')])
        else:
            match = _FILTER.match(condition.strip())
            assert match, f'{path}: filter {{{condition}}}'
            fields = typesupport.message_class(current).get_fields_and_field_types()
            assert match.group(1) in fields, f'{path}: {current} has no {match.group(1)!r}'
            filters.append(match.groups())
    return current, filters


def _full_name(type_string: str) -> str:
    """'geometry_msgs/Pose' -> 'geometry_msgs/msg/Pose'; primitives and sequences kept."""
    if type_string.startswith('sequence<'):
        return f'sequence<{_full_name(type_string[len("sequence<"):-1])}>'
    if '/' in type_string and '/msg/' not in type_string:
        pkg, name = type_string.split('/')
        return f'{pkg}/msg/{name.split("[")[0]}' + (
            name[name.index('['):] if '[' in name else '')
    return type_string


def test_layout_is_a_foxglove_layout(layout):
    assert set(layout) >= {'configById', 'layout', 'globalVariables', 'userNodes',
                           'playbackConfig'}
    placed = _panel_ids(layout)
    assert sorted(placed) == sorted(layout['configById']), 'each panel placed exactly once'
    for panel in placed:
        kind, _, suffix = panel.partition('!')
        assert kind in PANEL_TYPES and re.fullmatch(r'[a-z0-9]+', suffix), panel
    for panel, config in layout['configById'].items():
        if panel.startswith('Plot!'):
            assert config['xAxisVal'] in ('timestamp', 'index')
            for series in config['paths']:
                assert series['timestampMethod'] in ('receiveTime', 'headerStamp')
                assert series['enabled'] is True and series['label']
        if panel.startswith('Tab!'):
            assert 0 <= config['activeTabIdx'] < len(config['tabs'])
            assert all(tab['title'] for tab in config['tabs'])


def test_every_topic_is_one_the_demo_records(layout):
    from footstep_planner.demo.session import RECORDED_TOPICS
    topics = {_topic_of(path) for _, path in _message_paths(layout)}
    assert topics <= set(RECORDED_TOPICS), topics - set(RECORDED_TOPICS)
    # what the layout is for: plans, measured COM and ZMP, decisions, diagnostics
    assert {'/planned_footstep_markers', '/planned_footsteps', '/planned_com', '/planned_zmp',
            '/com_state', '/zmp', '/planner_decision', '/diagnostics'} <= topics


def test_every_message_path_names_fields_of_its_topic_type(layout):
    types = _recorded_types()
    for panel, path in _message_paths(layout):
        topic = _topic_of(path)
        assert topic in types, f"{panel}: {topic} has no type in the nodes' tables"
        leaf, _ = _resolve(types[topic], path)
        if panel.startswith('Plot!'):
            # numbers, or a diagnostics value (a number as text, which Foxglove plots)
            assert leaf in NUMERIC or path.endswith('}.value'), f'{panel}: {path} is {leaf}'


@pytest.fixture(scope='module')
def published_diagnostics():
    """{status name: {keys}} of what the planner and the bridge publish on /diagnostics."""
    from footstep_planner.config import load_param_file
    from footstep_planner.runtime.planner_runtime import PlannerRuntime
    from footstep_planner.sim.robot_loop import SimulatedRobotLoop
    import msg_adapters as ma
    runtime = PlannerRuntime(load_param_file())
    core = SimulatedRobotLoop(runtime).core
    core.lateness_s[:3] = 0.001   # trajectories accepted: the bridge reports their lateness
    msgs = [runtime.diagnostics_msg(1.0), ma.diagnostics_to_msg(1.0, core.diagnostics(1.0))]
    return {status.name: {kv.key for kv in status.values}
            for msg in msgs for status in msg.status}


def test_diagnostics_filters_name_published_statuses_and_keys(layout, published_diagnostics):
    types, seen = _recorded_types(), set()
    for panel, path in _message_paths(layout):
        if not path.startswith('/diagnostics.'):
            continue
        _, filters = _resolve(types['/diagnostics'], path)
        (name_field, name), (key_field, key) = filters
        assert (name_field, key_field) == ('name', 'key'), path
        assert name in published_diagnostics, f'{panel}: no status {name!r}'
        assert key in published_diagnostics[name], f'{panel}: {name!r} has no key {key!r}'
        seen.add((name, key))
    # tick stats, input age, output delay: of the planner, and the bridge's tick
    keys = {key for _, key in seen}
    assert {'tick_p99_us', 'sample_age_p99_ms', 'output_delay_p99_ms', 'work_p99_us',
            'input_age_com_state_s'} <= keys
    selected = [c['selectedName'] for p, c in layout['configById'].items()
                if p.startswith('DiagnosticStatusPanel!')]
    assert selected and set(selected) <= set(published_diagnostics)


def test_message_path_checks_can_fail():
    from diagnostic_msgs.msg import DiagnosticArray
    from nav_msgs.msg import Odometry
    assert _resolve(Odometry, '/com_state.pose.pose.position.x')[0] == 'double'
    for bad in ('/com_state.pose.position.x', '/com_state.pose.pose.position[0]',
                '/com_state.pose.pose.covariance.x'):
        with pytest.raises(AssertionError):
            _resolve(Odometry, bad)
    assert _resolve(DiagnosticArray, '/diagnostics.status[:]{name=="a"}.values[:]'
                                     '{key=="b"}.value') == ('string', [('name', 'a'),
                                                                        ('key', 'b')])
    with pytest.raises(AssertionError):
        _resolve(DiagnosticArray, '/diagnostics.status[:]{nom=="a"}.values')
