# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Parameters: one declaration (ParamSpec) drives the library, the ROS node and the CLI.

Files are ROS 2 parameter files (``node_name: ros__parameters: {...}``); nested mappings
become dotted names (``limits: {step_length_max_m: 0.4}`` -> ``limits.step_length_max_m``),
exactly as ``ros2 run ... --params-file`` flattens them.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

from footstep_planner.exceptions import ConfigurationError
from footstep_planner.resources import share_path
from footstep_planner.types import DISCRETIZATIONS
import yaml


@dataclass(frozen=True)
class ParamSpec:
    """
    One parameter: its name, default, description and allowed values.

    Dotted ``name`` (unit in the name), ``default``, a one-sentence description, optional
    inclusive ``min``/``max`` for numbers and ``choices`` for strings.
    """

    name: str
    default: Any
    description: str
    # min/max shadow builtins inside the class only; every caller spells them spec.min/.max
    min: float | None = None  # noqa: A003
    max: float | None = None  # noqa: A003
    choices: tuple | None = None

    @property
    def kind(self) -> type:
        return type(self.default)

    def validate(self, value: Any) -> Any:
        """
        Return the value converted to the spec's type, checked against its range or choices.

        Raises:
            ConfigurationError: the value does not fit; the message names the parameter.

        """
        kind = self.kind
        if kind is bool:
            if not isinstance(value, bool):
                raise ConfigurationError(f'{self.name}: expected true/false, got {value!r}')
            return value
        if kind in (int, float):
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ConfigurationError(f'{self.name}: expected a number, got {value!r}')
            if kind is int and int(value) != value:
                raise ConfigurationError(f'{self.name}: expected an integer, got {value!r}')
            value = kind(value)
            if not math.isfinite(value):
                raise ConfigurationError(f'{self.name}: must be finite, got {value!r}')
            if self.min is not None and value < self.min:
                raise ConfigurationError(f'{self.name}: {value!r} is below the minimum {self.min}')
            if self.max is not None and value > self.max:
                raise ConfigurationError(f'{self.name}: {value!r} is above the maximum {self.max}')
            return value
        if kind is str:
            if not isinstance(value, str):
                raise ConfigurationError(f'{self.name}: expected a string, got {value!r}')
            if self.choices is not None and value not in self.choices:
                raise ConfigurationError(
                    f'{self.name}: {value!r} is not one of {", ".join(self.choices)}')
            return value
        raise ConfigurationError(f'{self.name}: unsupported parameter type {kind.__name__}')


def flatten(tree: Mapping, prefix: str = '') -> dict:
    """Nested mapping -> dotted names, the way ROS 2 parameter files are read."""
    out = {}
    for key, value in tree.items():
        name = f'{prefix}{key}'
        if isinstance(value, Mapping):
            out.update(flatten(value, name + '.'))
        else:
            out[name] = value
    return out


def default_param_file() -> Path:
    return share_path('config', 'planner.yaml')


def load_param_file(path: str | Path | None = None, node_name: str = 'footstep_planner') -> dict:
    """
    Flat ``{dotted name: value}`` of ``node_name``'s ``ros__parameters`` in a file.

    ``path`` None means the packaged ``config/planner.yaml``. A ``/**`` wildcard section
    applies too (its values first, the node's own override them).
    """
    path = Path(path) if path is not None else default_param_file()
    try:
        doc = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise ConfigurationError(f'parameter file not found: {path}') from None
    except yaml.YAMLError as exc:
        raise ConfigurationError(f'parameter file {path} is not valid YAML: {exc}') from None
    if not isinstance(doc, Mapping):
        raise ConfigurationError(f'parameter file {path}: expected a mapping at the top')
    values: dict = {}
    found = False
    for key in ('/**', node_name, '/' + node_name):
        section = doc.get(key)
        if section is None:
            continue
        params = section.get('ros__parameters') if isinstance(section, Mapping) else None
        if not isinstance(params, Mapping):
            raise ConfigurationError(f'parameter file {path}: {key} has no ros__parameters')
        values.update(flatten(params))
        found = True
    if not found:
        raise ConfigurationError(
            f'parameter file {path}: no section for node {node_name!r} '
            f'(found: {", ".join(map(str, doc))})')
    return values


def resolve(specs: Sequence[ParamSpec], values: Mapping | None = None,
            strict_prefixes: Iterable[str] = ()) -> dict:
    """
    Validate ``{name: value}`` for ``specs``: defaults filled in, given values checked.

    Names in ``values`` that are not in ``specs`` are ignored unless they start with one of
    ``strict_prefixes`` (a section the caller owns), where they are refused as unknown:
    a misspelt ``limits.step_lenght_max_m`` must not silently fall back to the default.
    """
    values = dict(values or {})
    by_name = {s.name: s for s in specs}
    for name in values:
        if name not in by_name and any(name.startswith(p) for p in strict_prefixes):
            raise ConfigurationError(f'{name}: unknown parameter')
    return {s.name: s.validate(values[s.name]) if s.name in values else s.default
            for s in specs}


# The pendulum model shared by the planner, the whole body and the simulations.
MODEL_PARAMS = (
    ParamSpec('dt_s', 0.005, 'sample period of plans (s)', min=0.0005, max=0.05),
    ParamSpec('com_height_m', 0.62, 'COM height above the floor, z_h of eq. 7 (m)',
              min=0.2, max=2.0),
    ParamSpec('gravity_mps2', 9.80665, 'gravity (m/s^2)', min=1.0, max=20.0),
    ParamSpec('discretization', 'exact',
              "'euler' = paper eq. 5; 'exact' = zero-order hold of the continuous LIPM",
              choices=DISCRETIZATIONS),
)
