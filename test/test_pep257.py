# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
ament_pep257 with the ament convention, as ``ros2 pkg create`` sets it up.

Two codes are added to the ignored ones: D406 and D407 ask for numpy's section headings
(no colon, a dashed underline), and the docstrings here use Google's ``Args:``,
``Returns:`` and ``Raises:`` sections (as pink does).
"""
from ament_pep257.main import main
from lint_paths import CHECKED, ROOT
import pytest


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257(monkeypatch):
    monkeypatch.chdir(ROOT)
    rc = main(argv=[*CHECKED, '--add-ignore', 'D406', 'D407'])
    assert rc == 0, 'Found code style errors / warnings (printed above)'
