# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Which topics of a bag are the planner's inputs.

``--remap`` parsing, topic-name resolution as a node in the root namespace does it, and the
refusal of a bag that lacks some input, with a message that lists what the bag has and what
the planner needs (the replay exits with code 2 on it, no traceback).
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from footstep_planner.exceptions import BagError

if TYPE_CHECKING:
    from footstep_planner.bags.reader import BagReader


class MissingInputsError(BagError):
    """The bag lacks some planner inputs; the message lists what it has and what is needed."""


def absolute(topic: str) -> str:
    """Topic name as a node in the root namespace resolves it."""
    return topic if topic.startswith('/') else '/' + topic


def parse_remaps(items) -> dict:
    """``['FROM:=TO', ...]`` -> {'/FROM': '/TO'}; BagError on anything else."""
    out = {}
    for item in items or ():
        if ':=' not in item:
            raise BagError(f'--remap {item!r}: expected FROM:=TO')
        src, dst = (s.strip() for s in item.split(':=', 1))
        if not src or not dst:
            raise BagError(f'--remap {item!r}: empty topic name')
        out[absolute(src)] = absolute(dst)
    return out


def resolve_inputs(reader: BagReader, remap: dict, input_topics: dict, input_types: dict,
                   required=None) -> dict:
    """
    Map the bag's topics to the planner's input roles, by name (after ``remap``) and type.

    Args:
        reader: the open bag.
        remap: bag topic -> the topic it stands for (absolute names).
        input_topics: role -> the planner's topic for it.
        input_types: role -> the type it takes.
        required: the roles that must be found (default: all).

    Returns:
        Bag topic -> role, for every planner input found.

    Raises:
        MissingInputsError: a required role has no topic of the right type.

    """
    wanted = {absolute(topic): role for role, topic in input_topics.items()}
    found, wrong_type = {}, []
    for name, info in reader.topics.items():
        role = wanted.get(remap.get(name, name))
        if role is None:
            continue
        if info.problem:
            wrong_type.append(f'{name} ({role}) cannot be decoded: {info.problem}')
            continue
        if info.type_name != input_types[role]:
            wrong_type.append(f'{name} is {info.type_name or "of unknown type"}, the {role} '
                              f'input must be {input_types[role]}')
            continue
        found[name] = role
    required = list(input_topics) if required is None else list(required)
    missing = [r for r in required if r not in found.values()]
    if missing:
        width = max(len(absolute(t)) for t in input_topics.values())
        type_width = max(len(t) for t in input_types.values())
        needed = '\n'.join(
            f'  {absolute(input_topics[r]):<{width}}  {input_types[r]:<{type_width}}'
            + ('  <- missing' if r in missing else '') for r in input_topics)
        lines = [f'{reader.path}: the bag lacks planner inputs: {", ".join(missing)}',
                 'topics in the bag:', reader.describe_topics(),
                 'inputs the planner needs (use --remap BAG_TOPIC:=INPUT to map names):',
                 needed]
        if wrong_type:
            lines += ['unusable input topics:'] + [f'  {w}' for w in wrong_type]
        if reader.damage:
            lines += ['the bag is damaged; damage starts in:', reader.describe_damage()]
        raise MissingInputsError('\n'.join(lines))
    return found
