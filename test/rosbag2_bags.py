# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Where the tests find the rosbag2-written bags: ``test/data/rosbag2`` in the repository.

The bags are copied into the repository (origin and licence in its ``README.md``) so the tests
need nothing beside the clone; the path is derived from this file's location, so it holds
wherever the repository is cloned.
"""
from pathlib import Path

import pytest

ROSBAG2_BAGS = Path(__file__).resolve().parent / 'data' / 'rosbag2'


def rosbag2_bag(name: str) -> Path:
    """``test/data/rosbag2/<name>``; fails the test with a clear message if missing."""
    path = ROSBAG2_BAGS / name
    if not path.exists():
        pytest.fail(f'test bag {path} is missing: the tests expect it in {ROSBAG2_BAGS} '
                    f'(see the README.md there)', pytrace=False)
    return path
