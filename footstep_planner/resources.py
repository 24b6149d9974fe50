# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Locate the package's data files (config, URDF, launch) from a source tree or an install.

Source tree (editable install, tests): files sit beside the Python packages.
Installed (colcon / ament): they are under ``share/footstep_planner`` of the install prefix,
found through the ament index.
"""
from __future__ import annotations

from pathlib import Path

PACKAGE_NAME = 'footstep_planner'
_SOURCE_ROOT = Path(__file__).resolve().parent.parent


def share_path(*parts: str) -> Path:
    """
    Return the path of one of the package's data files.

    ``parts`` are the path's parts under the package's root (source tree) or its share
    folder (ament install), e.g. ``'config', 'planner.yaml'``.

    Raises:
        FileNotFoundError: not found; the message names every place that was looked at.

    """
    candidates = [_SOURCE_ROOT.joinpath(*parts)]
    try:
        from ament_index_python.packages import get_package_share_directory
        candidates.append(Path(get_package_share_directory(PACKAGE_NAME)).joinpath(*parts))
    except Exception:  # ament index unset or package not installed: source tree only
        pass
    for path in candidates:
        if path.exists():
            return path
    raise FileNotFoundError(
        f"{'/'.join(parts)} not found; looked in: {', '.join(str(p) for p in candidates)}")
