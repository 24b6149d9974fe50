# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""What the lint tests check: every Python source of the repository, by path from its root."""
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CHECKED = ('footstep_planner', 'msg_adapters', 'hrp3l_description', 'test', 'launch',
           'setup.py')
TYPED = ('footstep_planner', 'msg_adapters', 'hrp3l_description')


def python_files():
    """Return every checked ``.py`` file (Path), sorted."""
    out = []
    for name in CHECKED:
        path = ROOT / name
        out += [path] if path.is_file() else sorted(path.rglob('*.py'))
    return [p for p in out if '__pycache__' not in p.parts]
