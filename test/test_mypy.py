# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""mypy over the package (its configuration: setup.cfg's [mypy] section)."""
import subprocess
import sys

from lint_paths import ROOT, TYPED
import pytest


@pytest.mark.linter
def test_mypy():
    run = subprocess.run([sys.executable, '-m', 'mypy', '--config-file', 'setup.cfg', *TYPED],
                         cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout[-6000:] + run.stderr[-2000:]
