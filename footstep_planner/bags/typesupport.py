# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Message types by name: the rclpy class, the full ``ros2msg`` definition and the type hash.

A bag names its types as ``pkg/msg/Type`` and has to carry each type's complete definition
(the type's own ``.msg`` text followed by every type it uses, recursively) so that tools
without our packages installed (Foxglove, ``ros2 bag info`` on another machine) can decode
it. The definitions are read from the installed interface files,
``<prefix>/share/<pkg>/msg/<Type>.msg``, the same source rosbag2's recorder uses
(``LocalMessageDefinitionSource``), and laid out the way it lays them out: each dependency
after a line of 80 ``=`` and a ``MSG: pkg/Type`` line. The RIHS01 type hash comes from the
``<Type>.json`` type description generated beside it.

Nothing here converts message fields; that is ``msg_adapters``' job.
"""
from __future__ import annotations

import functools
import importlib
import json
import os
from pathlib import Path
import re
import sys

from footstep_planner.exceptions import BagError

# Built-in field types of the ROS 2 interface language; anything else is a nested message.
PRIMITIVE_TYPES = frozenset((
    'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16',
    'int32', 'uint32', 'int64', 'uint64', 'string', 'wstring'))

DEFINITION_SEPARATOR = '=' * 80

_FIELD_TYPE = re.compile(r'^\s*([A-Za-z_][\w/]*)')


class UnknownTypeError(BagError):
    """A message type is not installed (no Python class or no ``.msg`` file)."""


def split_type_name(type_name: str) -> tuple:
    """
    ``'geometry_msgs/msg/Point'`` (or ``'geometry_msgs/Point'``) -> ``('geometry_msgs', 'Point')``.

    Raises UnknownTypeError for anything else (services, actions, junk).
    """
    parts = str(type_name).strip('/').split('/')
    if len(parts) == 2:
        parts = [parts[0], 'msg', parts[1]]
    if len(parts) != 3 or parts[1] != 'msg' or not all(parts):
        raise UnknownTypeError(f"not a message type name: {type_name!r} (want 'pkg/msg/Type')")
    return parts[0], parts[2]


def normalize_type_name(type_name: str) -> str:
    """Return the canonical ``pkg/msg/Type`` spelling."""
    pkg, name = split_type_name(type_name)
    return f'{pkg}/msg/{name}'


@functools.lru_cache(maxsize=None)
def message_class(type_name: str):
    """Return the rclpy message class for ``pkg/msg/Type``; UnknownTypeError if not installed."""
    pkg, name = split_type_name(type_name)
    try:
        module = importlib.import_module(f'{pkg}.msg')
        cls = getattr(module, name)
    except (ImportError, AttributeError) as exc:
        raise UnknownTypeError(f'message type {type_name} is not installed ({exc})') from None
    return cls


def type_name_of(msg_or_class) -> str:
    """``pkg/msg/Type`` of an rclpy message instance or class."""
    cls = msg_or_class if isinstance(msg_or_class, type) else type(msg_or_class)
    module = cls.__module__.split('.')
    if len(module) < 2 or module[1] != 'msg':
        raise UnknownTypeError(f'{cls!r} is not a ROS message class')
    return f'{module[0]}/msg/{cls.__name__}'


def _share_roots() -> list:
    """
    Return the install prefixes' ``share`` folders, in the order the node searches them.

    The venv / Python prefix first, then the ament prefixes: the order in which the node
    itself would find its interfaces.
    """
    roots = [Path(sys.prefix) / 'share']
    for prefix in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep):
        if prefix:
            roots.append(Path(prefix) / 'share')
    seen, out = set(), []
    for root in roots:
        if root not in seen:
            seen.add(root)
            out.append(root)
    return out


@functools.lru_cache(maxsize=None)
def _interface_file(pkg: str, name: str, suffix: str) -> Path:
    for root in _share_roots():
        path = root / pkg / 'msg' / f'{name}{suffix}'
        if path.is_file():
            return path
    raise UnknownTypeError(
        f'{pkg}/msg/{name}{suffix} not found under '
        + ', '.join(str(r) for r in _share_roots()))


def msg_text(type_name: str) -> str:
    """Return the type's own ``.msg`` file, as installed."""
    pkg, name = split_type_name(type_name)
    return _interface_file(pkg, name, '.msg').read_text(encoding='utf-8')


def field_dependencies(text: str, own_package: str) -> list:
    """
    Return the nested message types (``pkg/msg/Type``) of one ``.msg`` text's fields.

    In order of first use. Constants and primitive fields are skipped; an unqualified type
    means the same package, as in the interface language.
    """
    found = []
    for raw_line in text.splitlines():
        line = raw_line.split('#', 1)[0].strip()
        if not line:
            continue
        match = _FIELD_TYPE.match(line)
        if match is None:
            continue
        base = match.group(1)
        # 'string<=10' and 'int32[3]' keep their base type; constants ('int8 A=1') are
        # always primitive, so skipping primitives skips them too
        if base in PRIMITIVE_TYPES:
            continue
        dep = normalize_type_name(base if '/' in base else f'{own_package}/{base}')
        if dep not in found:
            found.append(dep)
    return found


@functools.lru_cache(maxsize=None)
def message_definition(type_name: str) -> str:
    """
    Return the full ``ros2msg`` schema text of a type, with all its dependencies.

    The dependencies come depth first, each once, as rosbag2 writes them into MCAP schemas.
    """
    root = normalize_type_name(type_name)
    order, stack, seen = [], [root], set()
    while stack:
        current = stack.pop()
        if current in seen:
            continue
        seen.add(current)
        order.append(current)
        pkg, _ = split_type_name(current)
        deps = field_dependencies(msg_text(current), pkg)
        # reversed so the first field's type comes out first (pre-order, as rosbag2 does)
        stack.extend(d for d in reversed(deps) if d not in seen)
    parts = [msg_text(root).rstrip('\n') + '\n']
    for dep in order[1:]:
        pkg, name = split_type_name(dep)
        parts.append(f'{DEFINITION_SEPARATOR}\nMSG: {pkg}/{name}\n'
                     + msg_text(dep).rstrip('\n') + '\n')
    return ''.join(parts)


@functools.lru_cache(maxsize=None)
def type_hash(type_name: str) -> str:
    """
    Return the RIHS01 type hash from the generated type description.

    '' if it is not installed (rosbag2 writes '' too when it cannot know it).
    """
    pkg, name = split_type_name(type_name)
    try:
        data = json.loads(_interface_file(pkg, name, '.json').read_text(encoding='utf-8'))
    except (UnknownTypeError, OSError, ValueError):
        return ''
    wanted = f'{pkg}/msg/{name}'
    for entry in data.get('type_hashes', []):
        if entry.get('type_name') == wanted:
            return str(entry.get('hash_string', ''))
    return ''


def is_installed(type_name: str) -> bool:
    """Whether both the Python class and the ``.msg`` definition are available."""
    try:
        message_class(type_name)
        msg_text(type_name)
    except UnknownTypeError:
        return False
    return True
