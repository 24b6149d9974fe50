# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Measured delays of the live loop: input ages when judged, publication to the bridge.

How old the inputs are when the planner judges them, and how long a published message
takes to reach the bridge.

Both are measured, never assumed: an input's age is the planner's clock minus the sample's
stamp (moved onto the planner's clock by the stated ``node.clock_offset_s``); the output
delay is the bridge's echo time of a message minus the time the planner published it (both
on the robot's clock). Two kinds of message measure it: the first trajectory of each plan,
and the output probes the planner sends from start-up on (``types.OutputProbe``), so that
the first plan, sent after a push, is dated with a measured delay, not an assumed one.
Ring buffers, preallocated; summaries are for the 1 Hz diagnostics. Times in s.
"""
from __future__ import annotations

import math

from footstep_planner.types import ECHO_PROBE, ECHO_TRAJECTORY
import numpy as np

#: what the estimate is made of, by the sources in its window
_SOURCE_NAMES = {(): 'assumed', (ECHO_PROBE,): 'probe', (ECHO_TRAJECTORY,): 'trajectory echo',
                 (ECHO_PROBE, ECHO_TRAJECTORY): 'probe + trajectory echo'}


def stamp_key(stamp_s: float) -> int:
    """
    Return a stamp (s) as whole ns, as a message header carries it.

    It is the key that matches a trajectory with its echo.
    """
    return int(round(stamp_s * 1e9))


class DelayStats:
    """The last ``size`` delays (s): p50/p99/max for diagnostics, and the largest recent."""

    def __init__(self, size: int):
        self._buf = np.zeros(int(size))
        self.count = 0

    def record(self, delay_s: float) -> None:
        self._buf[self.count % self._buf.size] = delay_s
        self.count += 1

    def recent(self, n: int) -> np.ndarray:
        """Return the last ``n`` delays (s), newest first (fewer before ``n`` were recorded)."""
        k = min(n, self.count, self._buf.size)
        return self._buf[(self.count - 1 - np.arange(k)) % self._buf.size]

    def recent_max(self, n: int) -> float:
        """Return the largest of the last ``n`` delays (s); NaN before the first."""
        if self.count == 0:
            return math.nan
        return float(self.recent(n).max())

    def summary_ms(self) -> dict:
        """Return ``{'p50', 'p99', 'max', 'n'}`` in ms over the buffer (zeros before the first)."""
        n = min(self.count, self._buf.size)
        if n == 0:
            return {'p50': 0.0, 'p99': 0.0, 'max': 0.0, 'n': 0}
        v = self._buf[:n] * 1e3
        return {'p50': float(np.percentile(v, 50)), 'p99': float(np.percentile(v, 99)),
                'max': float(v.max()), 'n': self.count}


class OutputDelay:
    """
    Publication-to-bridge delay of the planner's messages, from the bridge's echoes.

    Echoes of trajectories and of output probes both measure it. Probes published before
    the bridge received the first one measure nothing: they were sent while the connection
    formed (DDS discovery; a reliable writer resends its first samples only after the
    match), and their delays would set the estimate for a window.

    Args:
        assumed_s: the delay used until an echo has measured it (s).
        window: measurements (of either source, newest) the estimate is taken over.
        percentile: the estimate is this percentile of the window (0-100): above the
            median, so that a plan rarely reaches the bridge after it should act, yet low
            enough that a minority of stalled messages (a quarter of the window at 75)
            does not date every plan by the stall for a whole window.
        max_s: a measured delay longer than this (s) is refused: no plan should be dated
            that far ahead, and the message was held up, not representative.

    """

    def __init__(self, assumed_s: float, window: int = 50, percentile: float = 75.0,
                 max_s: float = 1.0):
        self.assumed_s = float(assumed_s)
        self.window = int(window)
        self.percentile = float(percentile)
        self.max_s = float(max_s)
        self.stats = DelayStats(200)            # every measurement, for diagnostics
        self.by_source = {ECHO_PROBE: DelayStats(200), ECHO_TRAJECTORY: DelayStats(200)}
        # the last `window` measurements (s) and whether each came from a probe
        self._window_s = np.zeros(self.window)
        self._window_probe = np.zeros(self.window, dtype=bool)
        self._measured = 0
        # per source, stamp_key(stamp) -> our publication time (s): a probe and a plan may
        # carry the same stamp
        self._sent: dict[str, dict[int, float]] = {ECHO_PROBE: {}, ECHO_TRAJECTORY: {}}
        self._estimate_s = self.assumed_s
        self._connected_s = math.inf    # when the bridge received the first probe (s)
        self.before_connection = 0      # probe echoes not used: sent before that
        self.refused = 0                # echoes refused (see echoed), and the last reason
        self.last_refusal = ''

    def sent(self, stamp_s: float, published_s: float, source: str = ECHO_TRAJECTORY) -> None:
        """
        Note that a message stamped ``stamp_s`` went out at ``published_s``.

        Args:
            stamp_s: its header stamp (s, robot clock): the first trajectory of a plan, or
                (``source`` ``ECHO_PROBE``) a probe.
            published_s: when it was published (s, robot clock).
            source: ``ECHO_TRAJECTORY`` or ``ECHO_PROBE``.

        """
        pending = self._sent[source]
        if len(pending) > 32:   # the oldest was lost (or its echo is): forget it
            pending.pop(next(iter(pending)))
        pending.setdefault(stamp_key(stamp_s), published_s)

    def echoed(self, echo) -> float:
        """
        Take a CommandEcho and return the delay it measured (s), NaN if it measured none.

        None is measured by the echo of a later window of a plan (not counted), or by a
        refused echo, counted in ``refused`` with the reason in ``last_refusal``: one with
        non-finite stamps, of a probe this planner did not send (or forgot), from before its
        message was sent, or longer than ``max_s``. A probe sent before the connection
        formed is counted in ``before_connection``.
        """
        source = echo.source
        if source not in self._sent:
            return self._refuse(f"command_echo: unknown source '{source}'")
        if not (math.isfinite(echo.stamp_s) and math.isfinite(echo.trajectory_stamp_s)):
            return self._refuse(f'command_echo: non-finite stamps ({echo.stamp_s!r}, '
                                f'{echo.trajectory_stamp_s!r})')
        published = self._sent[source].pop(stamp_key(echo.trajectory_stamp_s), None)
        if published is None:
            if source == ECHO_PROBE:
                return self._refuse(f'command_echo: echo of an unknown output probe stamped '
                                    f'{echo.trajectory_stamp_s:.9f} s (not sent by this '
                                    'planner, echoed twice, or too old)')
            return math.nan    # a later window of a plan: its first one measured the delay
        delay = echo.stamp_s - published
        if source == ECHO_PROBE:
            self._connected_s = min(self._connected_s, echo.stamp_s)
            if published < self._connected_s:
                self.before_connection += 1
                return math.nan
        if delay < 0.0:
            return self._refuse(f'command_echo: {source} echoed {-1e3 * delay:.3f} ms before '
                                'it was sent: is node.clock_offset_s (robot minus planner) '
                                'right?')
        if delay > self.max_s:
            return self._refuse(f'command_echo: {source} took {delay:.3f} s, longer than '
                                f'{self.max_s} s: not used')
        self._record(delay, source)
        return delay

    def _record(self, delay_s: float, source: str) -> None:
        """Add a measured delay (s) of ``source`` to the window and take the percentile."""
        i = self._measured % self.window
        self._window_s[i], self._window_probe[i] = delay_s, source == ECHO_PROBE
        self._measured += 1
        self.stats.record(delay_s)
        self.by_source[source].record(delay_s)
        n = min(self._measured, self.window)
        self._estimate_s = float(np.percentile(self._window_s[:n], self.percentile))

    def _refuse(self, reason: str) -> float:
        """Count a refused echo with its reason; return NaN (no measurement)."""
        self.refused += 1
        self.last_refusal = reason
        return math.nan

    def adopt(self, other: OutputDelay) -> None:
        """
        Carry the measurements and the messages awaiting their echo over from ``other``.

        ``other`` is the estimator this one replaces: the node rebuilds its runtime on a
        parameter change, and the probes then in flight still measure.
        """
        for source, pending in other._sent.items():
            self._sent[source].update(pending)
        self._connected_s = other._connected_s
        n = min(other._measured, other.window)
        for k in range(other._measured - n, other._measured):
            i = k % other.window
            self._record(float(other._window_s[i]),
                         ECHO_PROBE if other._window_probe[i] else ECHO_TRAJECTORY)

    @property
    def estimate_s(self) -> float:
        """Return the delay to plan with (s): the window's ``percentile``, else the assumed."""
        return max(self._estimate_s, 0.0)

    @property
    def source(self) -> str:
        """Return what the estimate comes from: assumed, probe, trajectory echo, or both."""
        n = min(self._measured, self.window)
        probes = int(self._window_probe[:n].sum())
        present = tuple(s for s, k in ((ECHO_PROBE, probes), (ECHO_TRAJECTORY, n - probes))
                        if k > 0)
        return _SOURCE_NAMES[present]

    def summary_ms(self) -> dict:
        """
        Return the figures for diagnostics.

        Returns:
            p50/p99/max (ms) of every measurement (``all``) and per source (``probe``,
            ``trajectory``), the estimate (``estimate_ms``), its ``source``, the refusals
            (``refused``, ``last_refusal``) and the probes sent before the connection
            (``before_connection``).

        """
        return {'all': self.stats.summary_ms(),
                'probe': self.by_source[ECHO_PROBE].summary_ms(),
                'trajectory': self.by_source[ECHO_TRAJECTORY].summary_ms(),
                'estimate_ms': 1e3 * self.estimate_s, 'source': self.source,
                'refused': self.refused, 'last_refusal': self.last_refusal,
                'before_connection': self.before_connection}
