# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
How our nodes stop: SIGINT and SIGTERM end the spin in the main thread, exit code 0.

Why not rclpy's own handlers (``rclpy.init`` installs them for SIGINT *and* SIGTERM on
the default context in Jazzy): on a signal they shut the context down at once, from
rclpy's signal-handling thread, while the main thread may be in the middle of a timer
callback or building the executor's next wait set. In a node with a 1 kHz timer that is
where the main thread is most of the time, and its next rcl call then fails with RCLError
("failed to initialize wait set: ... context is not valid", "Failed to publish:
publisher's context is invalid"), which ``except (KeyboardInterrupt,
ExternalShutdownException)`` does not catch: exit code 1. With SIGINT a KeyboardInterrupt
is raised too and wins the race only sometimes; with SIGTERM nothing else is raised.

So the nodes init rclpy with ``SignalHandlerOptions.NO`` and take both signals in Python:
a Python handler runs in the main thread between two bytecodes, never while rclpy is half
way through a call, and the context stays valid until ``main`` shuts it down after the
spin. The first signal raises KeyboardInterrupt there, as Python's own SIGINT handler
does, so it also ends a callback that runs long (the planner's warm-up, or a tick stuck
after a fall) and ``main`` cleans up and returns 0; it also sets ``signum``, which the spin
loop checks after every callback, in case the exception landed in a finalizer (``__del__``:
Python prints and drops it). Inside :meth:`StopSignals.deferred` a signal only sets
``signum`` (the bridge: its driver, once made, must be closed by ``destroy_node``). The
main thread sees a signal only once its wait returns: the nodes' own timers (1 ms tick,
1 s diagnostics) bound that delay, as no rclpy signal guard condition wakes the wait.
"""
from __future__ import annotations

import contextlib
import signal

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class StopSignals:
    """
    SIGINT/SIGTERM handler of a node process: ``signum`` is the first signal received.

    ``signum`` is None before. Install it before ``rclpy.init``: see :func:`init_ros`.
    """

    def __init__(self):
        self.signum = None
        self._deferring = False

    def install(self) -> 'StopSignals':
        for sig in STOP_SIGNALS:
            signal.signal(sig, self._on_signal)
        return self

    def _on_signal(self, signum, _frame) -> None:
        if self.signum is not None:
            return  # a second signal: the stop is under way, let the clean-up finish
        self.signum = signum
        if not self._deferring:
            raise KeyboardInterrupt

    @contextlib.contextmanager
    def deferred(self):
        """
        Defer the stop: a signal inside this block only sets ``signum``.

        The block runs to its end and the spin then does not start.
        """
        self._deferring = True
        try:
            yield
        finally:
            self._deferring = False


def init_ros(args=None) -> StopSignals:
    """Our signal handlers, then ``rclpy.init`` without rclpy's (see the module doc)."""
    stop = StopSignals().install()
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    return stop


def spin_until_stopped(node, stop: StopSignals) -> None:
    """
    Run ``node``'s callbacks until a stop signal or until the context is shut down.

    A stop signal ends it with KeyboardInterrupt, or with a normal return when the signal
    came inside ``deferred`` or its exception was lost in a finalizer; a context shut down
    from elsewhere with ExternalShutdownException.
    """
    executor = SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    try:
        while stop.signum is None and executor.context.ok():
            executor.spin_once()  # no timeout: a timeout would create an rcl timer per call
    finally:
        executor.remove_node(node)
        executor.shutdown()
