# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Where a bag's files are and in which storage: metadata first, else the files."""
from pathlib import Path

from footstep_planner.bags.bag_files import natural_key, resolve_files, storage_of_files
from footstep_planner.exceptions import BagError
import pytest
import yaml


def _touch(path: Path, data: bytes = b'x') -> Path:
    path.write_bytes(data)
    return path


def test_split_files_come_in_natural_order():
    names = [Path(f'bag_{k}.mcap') for k in (10, 2, 1)]
    ordered = [p.name for p in sorted(names, key=natural_key)]
    assert ordered == ['bag_1.mcap', 'bag_2.mcap', 'bag_10.mcap']


def test_a_directory_of_db3_files_only_is_sqlite3_else_mcap(tmp_path):
    _touch(tmp_path / 'a_0.db3')
    assert storage_of_files(tmp_path) == 'sqlite3'
    _touch(tmp_path / 'a_1.mcap')
    assert storage_of_files(tmp_path) == 'mcap'


def test_metadata_names_the_storage_and_the_files_in_its_order(tmp_path):
    for name in ('run_10.db3', 'run_2.db3'):
        _touch(tmp_path / name)
    meta = {'rosbag2_bagfile_information': {
        'version': 5, 'storage_identifier': 'sqlite3',
        'relative_file_paths': ['run_2.db3', 'run_10.db3']}}
    (tmp_path / 'metadata.yaml').write_text(yaml.safe_dump(meta))
    damage = []
    found = resolve_files(tmp_path, damage)
    assert found.storage == 'sqlite3' and damage == []
    assert [p.name for p in found.files] == ['run_2.db3', 'run_10.db3']


def test_a_bare_file_and_a_missing_bag(tmp_path):
    bare = _touch(tmp_path / 'one.mcap')
    assert resolve_files(bare, []).files == [bare]
    assert resolve_files(bare, []).storage == 'mcap'
    with pytest.raises(BagError, match='no such bag'):
        resolve_files(tmp_path / 'nothing_here', [])
