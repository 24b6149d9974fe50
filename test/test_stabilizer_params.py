# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The stabiliser's gains: one table for the NamedTuple and the ROS parameters."""
import math

from footstep_planner.bridge.drivers.stabilizer import param_specs, StabilizerParams
from footstep_planner.bridge.drivers.stabilizer.params import _TABLE
from footstep_planner.config import ConfigurationError
import pytest


def test_the_named_tuple_and_the_param_specs_share_one_table():
    defaults = StabilizerParams()
    assert StabilizerParams._fields == tuple(row[0] for row in _TABLE)
    for name, default, _, low, high in _TABLE:
        assert getattr(defaults, name) == default
        assert low <= default <= high
    specs = param_specs()
    assert [s.name for s in specs] == [f'stabilizer.{row[0]}' for row in _TABLE]
    for spec in specs:
        assert spec.description.endswith('.') and spec.description.count('. ') == 0
        assert spec.validate(spec.default) == spec.default
    with pytest.raises(ConfigurationError):
        specs[0].validate(-1.0)


def test_gains_out_of_range_are_refused():
    assert StabilizerParams().checked() == StabilizerParams()
    with pytest.raises(ValueError, match='ankle_damping'):
        StabilizerParams(ankle_damping_nms_per_rad=0.0).checked()
    with pytest.raises(ValueError, match='dcm_gain'):
        StabilizerParams(dcm_gain_per_s=math.nan).checked()
