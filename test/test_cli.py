# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""The footstep-planner command line: help, sub-commands, bench JSON, the Makefile's set-up."""
import importlib
import json
from pathlib import Path
import shutil
import subprocess
import sys

from footstep_planner.cli import build_parser, COMMANDS, main
import pytest

REPO = Path(__file__).resolve().parents[1]


def run_cli(*args, timeout=300):
    return subprocess.run([sys.executable, '-m', 'footstep_planner', *args],
                          capture_output=True, text=True, timeout=timeout, cwd=REPO)


def test_help_lists_every_subcommand():
    out = run_cli('--help')
    assert out.returncode == 0
    for name in COMMANDS:
        assert name in out.stdout


def test_no_command_prints_help_and_succeeds(capsys):
    assert main([]) == 0
    assert 'usage' in capsys.readouterr().out


def test_unknown_command_is_a_usage_error():
    out = run_cli('fly')
    assert out.returncode == 2 and 'invalid choice' in out.stderr


def test_bench_core_json_has_median_and_p99():
    out = run_cli('bench', '--only', 'core', '--quick', '--json')
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    com = data['com_generation_n300_us']
    assert 0 < com['median'] <= com['p99']
    assert data['com_generation_ratio_vs_forward'] > 0
    assert data['residual_1000_candidates_us']['runs'] >= 50


@pytest.mark.parametrize('name', COMMANDS)
def test_every_subcommand_imports_and_parses_its_help(name, capsys):
    # imported here, not through build_parser, which turns an ImportError into a command
    # that only says it is not available
    module = importlib.import_module(COMMANDS[name][0])
    assert callable(module.add_arguments) and callable(module.run)
    with pytest.raises(SystemExit) as exc:
        build_parser().parse_args([name, '--help'])
    assert exc.value.code == 0
    assert f'footstep-planner {name}' in capsys.readouterr().out


def test_help_does_not_import_the_heavy_libraries():
    """
    Build every sub-command's parser for ``--help`` without the heavy libraries.

    None may pull in numba, scipy, rclpy or matplotlib (seconds of start-up) for it.
    """
    code = ('import sys; from footstep_planner.cli import build_parser; build_parser(); '
            'print(sorted({m.split(".")[0] for m in sys.modules} & '
            '{"numba", "scipy", "rclpy", "matplotlib"}))')
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                         timeout=120, cwd=REPO)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == '[]'


def test_make_does_not_reinstall_when_nothing_changed():
    make = shutil.which('make')
    assert make, 'make is needed for the two README commands'
    if not (REPO / '.venv' / '.installed').exists():
        pytest.skip('the venv was not made by `make` (no .venv/.installed)')
    out = subprocess.run([make, '-q', 'venv'], cwd=REPO, capture_output=True, text=True)
    assert out.returncode == 0, 'make would reinstall the venv although nothing changed'
