# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The planner's inputs between ticks: latest samples, receive times, rejections, COM backlog.

The COM samples the trigger has not judged yet wait in the backlog. Samples are our types
(``msg_adapters`` converts messages); times in s. Presence is judged on receive time (what
the node can trust about its own inputs), pairing on the samples' own stamps (what the
robot measured together). The bridge's command echoes are optional: kept when they come,
never required.
"""
from __future__ import annotations

from collections import deque
import math

from footstep_planner.types import ComState

INPUT_ROLES = ('com_state', 'zmp', 'lfsensor', 'rfsensor', 'joint_states')
#: inputs paired with each COM sample by stamp
PAIRED_ROLES = ('zmp', 'lfsensor', 'rfsensor')
#: inputs used when present, never waited for
OPTIONAL_ROLES = ('command_echo',)
#: walking commands (the node's ``cmd_vel`` and ``footstep_goal``): never waited for, their
#: refusals counted beside the sensors'
COMMAND_ROLES = ('cmd_vel', 'footstep_goal')


class InputBuffer:
    """
    Latest samples by role, receive times, rejection counts, and the COM backlog.

    Args:
        joint_names: joints a ``joint_states`` sample must contain.
        timeout_s: an input older than this (receive time) is stale.

    """

    def __init__(self, joint_names, timeout_s: float):
        self.joint_names = frozenset(joint_names)
        self.timeout_s = float(timeout_s)
        self.rejected = dict.fromkeys(INPUT_ROLES + COMMAND_ROLES, 0)
        self.last_rejection = ''
        self.clear()

    def clear(self) -> None:
        """Forget every sample (counters stay)."""
        self.latest: dict = dict.fromkeys(INPUT_ROLES)
        self.received_s = {role: -math.inf for role in INPUT_ROLES}
        # (COM sample, receive time s) not yet shown to the trigger, and the last ZMP and
        # force samples to pair them with by stamp: every sample is judged, whatever the
        # ticks' timing
        self.com_backlog: deque[tuple[ComState, float]] = deque(maxlen=100)
        self._recent: dict[str, deque] = {role: deque(maxlen=8) for role in PAIRED_ROLES}
        self.echoes: deque = deque(maxlen=16)   # CommandEcho samples not taken by the runtime yet

    def store(self, role: str, sample, now_s: float) -> bool:
        """
        Keep ``sample`` of input ``role`` received at ``now_s`` (s); False if it is refused.

        A sample inconsistent with the robot (e.g. missing joints) is a counted rejection.
        An unknown role raises KeyError (a programming error).
        """
        if role == 'command_echo':
            self.echoes.append(sample)
            return True
        if role not in self.latest:
            raise KeyError(f'unknown input role {role!r}; expected one of '
                           f'{INPUT_ROLES + OPTIONAL_ROLES}')
        if role == 'joint_states':
            missing = self.joint_names - set(sample.names)
            if missing:
                return self.reject(role, f'joint_states lacks joints {sorted(missing)}')
        self.latest[role] = sample
        self.received_s[role] = now_s
        if role == 'com_state':
            self.com_backlog.append((sample, now_s))
        elif role in self._recent:
            self._recent[role].append(sample)
        return True

    def reject(self, role: str, reason: str) -> bool:
        """Count an input that could not be used; always False."""
        self.rejected[role] = self.rejected.get(role, 0) + 1
        self.last_rejection = f'{role}: {reason}'
        return False

    def problem(self, now_s: float) -> str:
        """Return '' when every input is present and fresh, else what is wrong."""
        for role in INPUT_ROLES:
            if self.latest[role] is None:
                return f'no {role} received yet'
            age = now_s - self.received_s[role]
            if age > self.timeout_s:
                return f'{role} is stale: {age:.3f} s old > {self.timeout_s} s'
        return ''

    def next_com(self, now_s: float, pair_wait_s: float):
        """
        Take the oldest COM sample not judged yet off the backlog, with its paired samples.

        Returns ``(COM sample, {role: paired sample})``; None when there is none, or while
        the ZMP and force samples of its stamp have not all arrived and it was received
        less than ``pair_wait_s`` (s) ago.

        The wait is timed on our clock, not counted in ticks: on a loaded machine the bridge
        can be descheduled between publishing the COM and the ZMP of one instant for more
        than a tick, and a COM paired with an older ZMP is a (slightly) different state --
        a live planner would then decide otherwise than a replay of its own recording.
        """
        if not self.com_backlog:
            return None
        com, received_s = self.com_backlog[0]
        paired = self.paired(com.stamp_s, wait=now_s - received_s < pair_wait_s)
        if paired is None:
            return None
        self.com_backlog.popleft()
        return com, paired

    def paired(self, stamp_s: float, wait: bool):
        """
        Return ``{role: sample}`` of the ZMP and the forces for the COM stamped ``stamp_s``.

        For each, the newest sample not after it. None while ``wait`` and one of that
        instant has not arrived yet (the bridge publishes the ZMP just after the COM: a tick
        may fall in between).
        """
        out: dict = {}
        for role, recent in self._recent.items():
            if not recent:
                out[role] = self.latest[role]
                continue
            if wait and recent[-1].stamp_s < stamp_s:
                return None
            for sample in reversed(recent):
                if sample.stamp_s <= stamp_s:
                    break
            out[role] = sample  # (the oldest kept, if all are newer)
        return out

    def adopt(self, other: 'InputBuffer') -> None:
        """Take over the samples and counters of ``other`` (a runtime being replaced)."""
        self.latest, self.received_s = dict(other.latest), dict(other.received_s)
        self.rejected = dict(other.rejected)
        self.last_rejection = other.last_rejection
