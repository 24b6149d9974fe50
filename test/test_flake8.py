# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""ament_flake8 with its own configuration, as ``ros2 pkg create`` sets it up."""
from ament_flake8.main import main_with_errors
from lint_paths import CHECKED, ROOT
import pytest


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8(monkeypatch):
    monkeypatch.chdir(ROOT)
    rc, errors = main_with_errors(argv=list(CHECKED))
    assert rc == 0, f'Found {len(errors)} code style errors / warnings:\n' + '\n'.join(errors)
