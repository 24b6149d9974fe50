# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Where a bag's files are and in which storage: ``metadata.yaml`` first, else the files.

A bag is a directory (``metadata.yaml`` and one or more ``.mcap`` or ``.db3`` files, split
bags in order) or a bare ``.mcap`` or ``.db3`` file, as ``ros2 bag record`` writes them. A
broken ``metadata.yaml``, or one that lists missing files, is damage, not an error: the
files found in the directory are read instead.
"""
from __future__ import annotations

from pathlib import Path
import re
from typing import NamedTuple

from footstep_planner.bags import sqlite_scan
from footstep_planner.bags.mcap_scan import Damage
from footstep_planner.exceptions import BagError
import yaml

#: storage identifier (metadata.yaml) -> file suffix
STORAGES = {'mcap': '.mcap', 'sqlite3': '.db3'}


class BagFiles(NamedTuple):
    """A bag's files in order, its storage ('mcap' or 'sqlite3') and its metadata, if read."""

    files: list
    storage: str
    metadata: dict | None


def natural_key(path: Path) -> list:
    """Return a sort key of a file name that orders ``bag_2`` before ``bag_10``."""
    return [int(t) if t.isdigit() else t for t in re.split(r'(\d+)', path.name)]


def storage_of_files(directory: Path) -> str:
    """Return a bag directory's storage as its files say: mcap unless it has only .db3 files."""
    if not any(directory.glob('*.mcap')) and any(directory.glob('*.db3')):
        return 'sqlite3'
    return 'mcap'


def resolve_files(path: Path, damage: list) -> BagFiles:
    """
    Find the files of the bag at ``path`` and its storage.

    Args:
        path: a bag directory, or a bare ``.mcap`` or ``.db3`` file.
        damage: list to which a broken ``metadata.yaml`` or a missing file is appended.

    Returns:
        The bag's :class:`BagFiles`.

    Raises:
        BagError: no such bag, not a bag, or a storage or compression not supported.

    """
    if not path.exists():
        raise BagError(f'{path}: no such bag (directory, .mcap or .db3 file)')
    if path.is_file():
        sqlite = path.suffix == '.db3' or sqlite_scan.is_sqlite(path)
        return BagFiles([path], 'sqlite3' if sqlite else 'mcap', None)
    metadata = None
    meta_path = path / 'metadata.yaml'
    if meta_path.is_file():
        metadata, storage, names = _read_metadata(path, meta_path, damage)
        files = _listed_files(path, names, damage)
        if files:
            return BagFiles(files, storage, metadata)
        if metadata is not None:
            return BagFiles(_files_of(path, storage), storage, metadata)
    storage = storage_of_files(path)
    return BagFiles(_files_of(path, storage), storage, metadata)


def _read_metadata(path: Path, meta_path: Path, damage: list) -> tuple:
    """Return (metadata or None, storage, listed file names) of ``metadata.yaml``, checked."""
    try:
        info = yaml.safe_load(meta_path.read_text(encoding='utf-8'))
        metadata = info['rosbag2_bagfile_information']
        if not isinstance(metadata, dict):
            raise ValueError('rosbag2_bagfile_information is not a mapping')
        storage = metadata.get('storage_identifier') or storage_of_files(path)
        names = [str(n) for n in metadata.get('relative_file_paths') or []]
    except Exception as exc:  # a broken metadata.yaml: fall back to the files
        damage.append(Damage(str(meta_path), 0, f'unreadable: {exc}'))
        metadata, storage, names = None, storage_of_files(path), []
    if not isinstance(storage, str) or storage not in STORAGES:
        raise BagError(f'{path}: storage {storage!r} is not supported, only '
                       + ' and '.join(STORAGES))
    mode = (metadata or {}).get('compression_mode')
    if mode in ('file', 'message'):
        raise BagError(f'{path}: {mode}-compressed bags are not supported '
                       '(ros2 bag decompress it first)')
    return metadata, storage, names


def _listed_files(path: Path, names: list, damage: list) -> list:
    """Return the files ``metadata.yaml`` lists that exist; each missing one is damage."""
    files = []
    for name in names:
        candidate = path / name
        if candidate.is_file():
            files.append(candidate)
        else:
            damage.append(Damage(str(candidate), 0, 'listed in metadata.yaml but missing'))
    return files


def _files_of(path: Path, storage: str) -> list:
    """Return the directory's files of ``storage``, in natural order; BagError if none."""
    files = sorted(path.glob('*' + STORAGES[storage]), key=natural_key)
    if not files:
        raise BagError(f'{path}: not a bag (no metadata.yaml and no '
                       f'{STORAGES[storage]} file)')
    return files


def declared_topics(metadata: dict | None) -> dict:
    """Return ``metadata.yaml``'s ``topic_metadata`` entries by topic name ({} if none)."""
    out = {}
    entries = (metadata or {}).get('topics_with_message_count')
    for entry in entries if isinstance(entries, list) else []:
        tm = entry.get('topic_metadata', {}) if isinstance(entry, dict) else {}
        if isinstance(tm, dict) and tm.get('name'):
            out[tm['name']] = tm
    return out
