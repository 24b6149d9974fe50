# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Parameter specs: one declaration, packaged YAML agrees, bad values refused by name."""
from footstep_planner.config import load_param_file
from footstep_planner.exceptions import ConfigurationError
from footstep_planner.optimizer.params import (OPTIMIZER_PARAMS, PLANNER_PARAMS,
                                               resolve_planner_params, STRICT_PREFIXES)
import pytest


def test_every_spec_is_declared_once_with_unit_and_range():
    names = [s.name for s in PLANNER_PARAMS]
    assert len(names) == len(set(names))
    for s in OPTIMIZER_PARAMS:
        assert s.name.startswith(STRICT_PREFIXES) and s.description
        if isinstance(s.default, (int, float)) and not isinstance(s.default, bool):
            assert s.min is not None and s.max is not None and s.min <= s.default <= s.max


def test_packaged_yaml_declares_every_optimizer_parameter_with_its_default():
    values = load_param_file()
    for s in OPTIMIZER_PARAMS:
        assert s.name in values, s.name
        assert values[s.name] == s.default, s.name
    assert values['trigger.body_shift_m'] == 0.03
    assert values['discretization'] == 'exact'
    resolve_planner_params(values)


@pytest.mark.parametrize('name, value', [('planner.horizon_samples', 10),
                                         ('swing.step_height_m', -0.1),
                                         ('trigger.plan_tolerance_m', 'big'),
                                         ('planner.direct_max_iterations', 0)])
def test_out_of_range_refused_by_name(name, value):
    with pytest.raises(ConfigurationError, match=name):
        resolve_planner_params({name: value})


def test_cross_parameter_rules():
    with pytest.raises(ConfigurationError, match='first_step_time_min_s'):
        resolve_planner_params({'planner.first_step_time_min_s': 0.6})
    with pytest.raises(ConfigurationError, match='nominal_width_m'):
        resolve_planner_params({'limits.nominal_width_m': 0.1})
    with pytest.raises(ConfigurationError, match='horizon_samples'):
        resolve_planner_params({'planner.horizon_samples': 200})
    # names outside our sections (e.g. the node's) are not ours to refuse
    resolve_planner_params({'node.rate_hz': 1000.0, 'whole_body.iterations': 3})
