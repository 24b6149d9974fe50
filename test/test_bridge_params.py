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


def _mujoco_values(**changes):
    return dict(load_bridge_params(), driver='mujoco', **changes)


def test_driver_kwargs_build_the_mujoco_driver_with_its_parameters():
    from footstep_planner.bridge.drivers.mujoco.driver import MujocoDriver
    from footstep_planner.bridge.params import stabilizer_params
    import mujoco
    values = _mujoco_values(**{'mujoco.friction': 1.1, 'mujoco.servo_kp_nm_per_rad': 5000.0,
                               'stabilizer.servo_kp_nm_per_rad': 5000.0,
                               'mujoco.servo_kv_nms_per_rad': 45.0,
                               'stabilizer.dcm_gain_per_s': 3.0, 'entry_blend_s': 0.08,
                               'mujoco.slip_ratio': 0.9})
    d = MujocoDriver(**driver_kwargs(values))
    floor = mujoco.mj_name2id(d.model, mujoco.mjtObj.mjOBJ_GEOM, 'floor')
    sole = mujoco.mj_name2id(d.model, mujoco.mjtObj.mjOBJ_GEOM, 'l_sole_box')
    assert d.model.geom_friction[floor][0] == 1.1 and d.model.geom_friction[sole][0] == 1.1
    # MuJoCo's position servo: force = kp (ctrl - q) - kv qdot, i.e. gain kp, bias (-kp, -kv)
    assert set(d.model.actuator_gainprm[:, 0]) == {5000.0}
    assert set(d.model.actuator_biasprm[:, 2]) == {-45.0}
    assert d.stabilizer is not None and d.stabilizer.params.dcm_gain_per_s == 3.0
    assert d.stabilizer.params == stabilizer_params(values)
    assert d.blend is not None and d.blend.duration_s == 0.08
    assert d.estimator.slip_ratio == 0.9


def test_the_mujoco_driver_runs_bare_when_the_stabiliser_and_the_blend_are_off():
    kwargs = driver_kwargs(_mujoco_values(**{'stabilizer.enabled': False, 'entry_blend_s': 0.0}))
    assert kwargs['stabilizer'] is None and kwargs['entry_blend_s'] == 0.0


def test_every_stabiliser_gain_is_a_bridge_parameter_with_its_range():
    from footstep_planner.bridge.drivers.stabilizer.params import param_specs
    declared = {s.name: s for s in BRIDGE_PARAMS}
    for spec in param_specs():
        assert declared[spec.name] == spec
    for name in ('stabilizer.enabled', 'entry_blend_s', 'mujoco.friction'):
        assert name in declared


def test_a_stabiliser_stiffness_other_than_the_servos_is_refused():
    with pytest.raises(ConfigurationError, match='servo_kp_nm_per_rad'):
        driver_kwargs(_mujoco_values(**{'stabilizer.servo_kp_nm_per_rad': 5000.0}))


@pytest.mark.parametrize('override, match', [
    ({'mujoco': {'friction': 0.5}}, 'mujoco.friction'),
    ({'mujoco': {'frction': 1.0}}, 'mujoco.frction'),
    ({'stabilizer': {'dcm_gain_per_s': -1.0}}, 'stabilizer.dcm_gain_per_s'),
    ({'ground_truth_rate_hz': 50.0}, 'ground_truth_rate_hz')])
def test_bad_mujoco_values_are_refused_by_name(tmp_path, override, match):
    test_bad_values_are_refused_by_name(tmp_path, override, match)
