# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Declare ROS parameters from our ParamSpecs (descriptors with ranges) and validate changes."""
from __future__ import annotations

from footstep_planner.exceptions import ConfigurationError
from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)


def descriptor(spec) -> ParameterDescriptor:
    """Return a descriptor with the spec's description and, for numbers, its inclusive range."""
    d = ParameterDescriptor(description=spec.description)
    if spec.choices:
        d.additional_constraints = 'one of: ' + ', '.join(spec.choices)
    if isinstance(spec.default, bool):
        return d
    if isinstance(spec.default, float) and spec.min is not None and spec.max is not None:
        d.floating_point_range = [FloatingPointRange(from_value=float(spec.min),
                                                     to_value=float(spec.max), step=0.0)]
    elif isinstance(spec.default, int) and spec.min is not None and spec.max is not None:
        d.integer_range = [IntegerRange(from_value=int(spec.min), to_value=int(spec.max),
                                        step=1)]
    return d


def declare_from_specs(node, specs) -> dict:
    """
    Declare every spec on ``node``; values come from --params-file or the defaults.

    Returns ``{name: value}``. A value out of its range raises ConfigurationError naming it
    (rclpy refuses it at declaration).
    """
    values = {}
    for spec in specs:
        try:
            param = node.declare_parameter(spec.name, spec.default, descriptor(spec))
        except Exception as exc:  # InvalidParameterValueException and type errors
            raise ConfigurationError(f'{spec.name}: {exc}') from None
        values[spec.name] = spec.validate(param.value)
    return values


def validating_callback(specs, apply):
    """
    Return an on-set-parameters callback that checks each value against its spec.

    Then ``apply(changes)`` may refuse the whole set by raising ConfigurationError.
    """
    by_name = {s.name: s for s in specs}

    def callback(params):
        changes = {}
        for p in params:
            spec = by_name.get(p.name)
            if spec is None:
                continue
            try:
                changes[p.name] = spec.validate(p.value)
            except ConfigurationError as exc:
                return SetParametersResult(successful=False, reason=str(exc))
        try:
            apply(changes)
        except ConfigurationError as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    return callback
