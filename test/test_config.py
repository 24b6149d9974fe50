# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Parameter files and ParamSpec validation."""
from footstep_planner.config import flatten, load_param_file, MODEL_PARAMS, ParamSpec, resolve
from footstep_planner.exceptions import ConfigurationError
import pytest


def test_packaged_file_loads_with_model_parameters():
    values = load_param_file()
    model = resolve(MODEL_PARAMS, values)
    assert model['dt_s'] == 0.005 and model['com_height_m'] == 0.62


def test_nested_sections_flatten_to_dotted_names():
    assert flatten({'a': {'b': 1, 'c': {'d': 2}}, 'e': 3}) == {'a.b': 1, 'a.c.d': 2, 'e': 3}


def test_wildcard_section_then_node_section(tmp_path):
    f = tmp_path / 'p.yaml'
    f.write_text('/**:\n  ros__parameters:\n    dt_s: 0.01\n    x: 1\n'
                 'footstep_planner:\n  ros__parameters:\n    dt_s: 0.002\n')
    assert load_param_file(f) == {'dt_s': 0.002, 'x': 1}


@pytest.mark.parametrize('text, match', [
    ('other_node:\n  ros__parameters:\n    a: 1\n', 'no section'),
    ('footstep_planner: [1, 2\n', 'not valid YAML'),
    ('- 1\n', 'mapping'),
    ('footstep_planner:\n  params: {}\n', 'ros__parameters')])
def test_bad_files_are_refused_with_a_reason(tmp_path, text, match):
    f = tmp_path / 'p.yaml'
    f.write_text(text)
    with pytest.raises(ConfigurationError, match=match):
        load_param_file(f)


def test_missing_file_is_named(tmp_path):
    with pytest.raises(ConfigurationError, match='not found'):
        load_param_file(tmp_path / 'nope.yaml')


@pytest.mark.parametrize('value, match', [
    (-0.1, 'dt_s.*below'), (1.0, 'dt_s.*above'), ('fast', 'dt_s.*number'),
    (float('nan'), 'dt_s.*finite'), (True, 'dt_s.*number')])
def test_out_of_range_values_are_refused_with_the_name(value, match):
    with pytest.raises(ConfigurationError, match=match):
        resolve(MODEL_PARAMS, {'dt_s': value})


def test_choices_ints_and_unknown_names():
    spec = [ParamSpec('limits.n', 3, 'count', min=1, max=5),
            ParamSpec('mode', 'a', 'mode', choices=('a', 'b'))]
    assert resolve(spec, {'limits.n': 4.0}) == {'limits.n': 4, 'mode': 'a'}
    with pytest.raises(ConfigurationError, match='integer'):
        resolve(spec, {'limits.n': 2.5})
    with pytest.raises(ConfigurationError, match="mode: 'c'"):
        resolve(spec, {'mode': 'c'})
    with pytest.raises(ConfigurationError, match='limits.m: unknown'):
        resolve(spec, {'limits.m': 1}, strict_prefixes=('limits.',))
    assert resolve(spec, {'other.x': 1}, strict_prefixes=('limits.',))['limits.n'] == 3
