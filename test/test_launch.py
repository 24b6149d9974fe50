# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The launch file names executables and parameter files that the package really installs."""
import ast
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
LAUNCH = REPO / 'launch' / 'footstep_planner.launch.py'


def _constants():
    tree = ast.parse(LAUNCH.read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.Assign) and isinstance(node.value, ast.Constant):
            out[node.targets[0].id] = node.value.value
    return tree, out


def test_launch_file_is_valid_python_with_generate_launch_description():
    tree, _ = _constants()
    assert any(isinstance(n, ast.FunctionDef) and n.name == 'generate_launch_description'
               for n in tree.body)


def test_executables_are_entry_points_and_parameter_files_exist():
    _, c = _constants()
    setup = (REPO / 'setup.py').read_text()
    for exe in (c['PLANNER_EXECUTABLE'], c['BRIDGE_EXECUTABLE']):
        assert f"'{exe} = footstep_planner.nodes." in setup, exe
    for cfg in (c['PLANNER_PARAMS'], c['BRIDGE_PARAMS']):
        assert (REPO / 'config' / cfg).is_file(), cfg
    assert c['PACKAGE'] == 'footstep_planner'


def test_entry_point_modules_have_main():
    import importlib
    setup = (REPO / 'setup.py').read_text()
    for line in setup.splitlines():
        if 'footstep_planner.nodes.' in line and ' = ' in line:
            target = line.split(' = ')[1].strip(" ',")
            module, func = target.split(':')
            assert callable(getattr(importlib.import_module(module), func)), target
