# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Bridge parameters: config/bridge.yaml against the declared specs."""
from footstep_planner.bridge.drivers.mock.driver import MockDriver
from footstep_planner.bridge.params import (BRIDGE_PARAMS, driver_kwargs, load_bridge_params,
                                            NODE_NAME, RUNTIME_MUTABLE)
from footstep_planner.exceptions import ConfigurationError
from footstep_planner.resources import share_path
import pytest
import yaml


def test_the_packaged_file_sets_every_declared_parameter_and_nothing_else():
    from footstep_planner.config import load_param_file
    values = load_param_file(share_path('config', 'bridge.yaml'), NODE_NAME)
    assert set(values) == {s.name for s in BRIDGE_PARAMS}
    resolved = load_bridge_params()
    assert resolved['driver'] == 'mock' and resolved['rate_hz'] == 1000.0
    assert set(RUNTIME_MUTABLE) <= set(resolved)


def test_driver_kwargs_build_the_mock():
    values = load_bridge_params()
    d = MockDriver(**driver_kwargs(values))
    assert d.tau_s == values['mock.servo_time_constant_s']
    assert driver_kwargs(dict(values, driver='hrp3l')) == {}


@pytest.mark.parametrize('override, match', [
    ({'rate_hz': 5.0}, 'rate_hz'), ({'driver': 'ur5'}, 'driver'),
    ({'mock': {'servo_lag_s': 0.1}}, 'mock.servo_lag_s'),
    ({'push': {'profile': 'square'}}, 'push.profile')])
def test_bad_values_are_refused_by_name(tmp_path, override, match):
    doc = yaml.safe_load(share_path('config', 'bridge.yaml').read_text())
    params = doc[NODE_NAME]['ros__parameters']
    for key, value in override.items():
        if isinstance(value, dict):
            params.setdefault(key, {}).update(value)
        else:
            params[key] = value
    path = tmp_path / 'bridge.yaml'
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(ConfigurationError, match=match):
        load_bridge_params(path)
