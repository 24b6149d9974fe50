# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``footstep-planner bench``: every benchmark section in one run, text or ``--json``.

Each section is a module ``footstep_planner.bench.<name>`` with ``run(quick) -> dict``.
Figures are medians and p99 over many runs, each with a baseline measured in the same run
(a ratio), because these machines are shared and noisy.
"""
from __future__ import annotations

import importlib
import json
import platform
import sys

SECTIONS = ('core', 'optimizer', 'whole_body', 'tick', 'walking', 'bridge', 'replay', 'mujoco')


def add_arguments(parser) -> None:
    parser.add_argument('--json', action='store_true', help='print one JSON object')
    parser.add_argument('--quick', action='store_true', help='fewer runs (smoke test)')
    parser.add_argument('--only', nargs='*', choices=SECTIONS, help='sections to run')


def run(args) -> int:
    results = {'machine': {'python': platform.python_version(), 'cpu': platform.processor()
                           or platform.machine()}}
    status = 0
    for name in args.only or SECTIONS:
        try:
            module = importlib.import_module(f'footstep_planner.bench.{name}')
        except ImportError as exc:
            results.setdefault('skipped', {})[name] = str(exc)
            continue
        if not args.json:
            print(f'[{name}] running...', file=sys.stderr, flush=True)
        try:
            results.update(module.run(quick=args.quick))
        except Exception as exc:  # a broken section is reported, the others still run
            results.setdefault('failed', {})[name] = f'{type(exc).__name__}: {exc}'
            status = 1
    if args.json:
        print(json.dumps(results, indent=2))
    else:
        _print_text(results)
    return status


def _print_text(results: dict, indent: str = '') -> None:
    for key, value in results.items():
        if isinstance(value, dict):
            print(f'{indent}{key}:')
            _print_text(value, indent + '  ')
        elif isinstance(value, float):
            print(f'{indent}{key}: {value:.4g}')
        else:
            print(f'{indent}{key}: {value}')
