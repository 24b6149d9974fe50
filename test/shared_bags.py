"""Where the tests find the rosbag2-written bags: ``shared/bags`` beside the repository.

CI clones the repository somewhere else with ``shared/`` next to the clone, so the path is
derived from this file's location, never hard-coded."""
from pathlib import Path

import pytest

SHARED_BAGS = Path(__file__).resolve().parents[1].parent / 'shared' / 'bags'


def shared_bag(name: str) -> Path:
    """``<repo>/../shared/bags/<name>``; fails the test with a clear message if missing."""
    path = SHARED_BAGS / name
    if not path.exists():
        pytest.fail(f'test bag {path} is missing: the tests expect the shared/ folder '
                    f'(with bags/{name}) beside the repository ({SHARED_BAGS.parent.parent})',
                    pytrace=False)
    return path
