# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
How our nodes stop: SIGINT and SIGTERM end the spin in the main thread, exit code 0.

Why not rclpy's own handlers (``rclpy.init`` installs them for SIGINT *and* SIGTERM on
the default context in Jazzy): on a signal they shut the context down at once, from
rclpy's signal-handling thread, while the main thread may be in the middle of a timer
callback or building the executor's next wait set. Its next rcl call then fails with
RCLError ("failed to initialize wait set: ... context is not valid", "Failed to publish:
publisher's context is invalid"), which ``except (KeyboardInterrupt,
ExternalShutdownException)`` does not catch: exit code 1.

Why a signal only notes itself while the node spins, and raises nothing: a Python handler
runs in the main thread at the next bytecode, and that bytecode may be Python code that
rclpy's C++ runs on its behalf, such as the message class that ``take_message`` builds
from a received message. A KeyboardInterrupt raised there leaves the C++ code a null
object, and pybind11 raises ``RuntimeError: Unable to convert call argument '0' to Python
object`` instead: exit code 1 (the bridge's rare exit 1 in the demo; the design note
doc/design/node_exits.md has the reproduction and the counts). So a stop signal sets
``signum`` and the spin loop, which checks it after every callback, returns; ``main``
cleans up and returns 0. The main thread
sees a signal only once its wait returns: the nodes' own timers (1 ms tick) bound that
delay, as no rclpy guard condition wakes the wait from a Python handler.

A signal raises KeyboardInterrupt only inside :meth:`StopSignals.interruptible`, around
pure computation that may run for seconds (the planner's warm-up: numba, numpy, no rclpy),
and, ``grace_s`` after the first signal, when a callback still runs (a tick stuck after a
fall): SIGALRM then raises it in the main thread, as the old handler did at once. A
second signal during the clean-up is ignored.
"""
from __future__ import annotations

import contextlib
import signal

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
#: after a stop signal a callback may run this long before it is interrupted (s); the
#: demo's ``processes.stop`` kills after ``STOP_TIMEOUT_S``
GRACE_S = 2.0


class StopSignals:
    """
    SIGINT/SIGTERM handler of a node process: ``signum`` is the first signal received.

    ``signum`` is None before. Install it before ``rclpy.init``: see :func:`init_ros`.

    Args:
        grace_s: after the first signal, a callback still running this long later (s) is
            interrupted with KeyboardInterrupt (0: never).

    """

    def __init__(self, grace_s: float = GRACE_S):
        self.signum = None
        self.grace_s = float(grace_s)
        self._interruptible = False
        self._stopping = False  # the spin has ended: the clean-up must not be interrupted

    def install(self) -> 'StopSignals':
        for sig in STOP_SIGNALS:
            signal.signal(sig, self._on_signal)
        signal.signal(signal.SIGALRM, self._on_grace_over)
        return self

    def _on_signal(self, signum, _frame) -> None:
        if self.signum is not None:
            return  # a second signal: the stop is under way, let it finish
        self.signum = signum
        if self._interruptible:
            raise KeyboardInterrupt
        if self.grace_s > 0.0:
            signal.setitimer(signal.ITIMER_REAL, self.grace_s)

    def _on_grace_over(self, _signum, _frame) -> None:
        if self.signum is not None and not self._stopping:
            raise KeyboardInterrupt  # a callback did not return within grace_s

    @contextlib.contextmanager
    def interruptible(self):
        """
        Let a stop signal end this block with KeyboardInterrupt (pure computation only).

        A signal that came before the block raises at its start.
        """
        if self.signum is not None:
            raise KeyboardInterrupt
        self._interruptible = True
        try:
            yield
        finally:
            self._interruptible = False

    def stopping(self) -> None:
        """Say the spin is over: no signal (nor the grace timer) interrupts from now on."""
        self._stopping = True
        signal.setitimer(signal.ITIMER_REAL, 0.0)


def init_ros(args=None) -> StopSignals:
    """Our signal handlers, then ``rclpy.init`` without rclpy's (see the module doc)."""
    stop = StopSignals().install()
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    return stop


def spin_until_stopped(node, stop: StopSignals) -> None:
    """
    Run ``node``'s callbacks until a stop signal or until the context is shut down.

    A stop signal ends it with a normal return after the callback it came in (or with
    KeyboardInterrupt ``grace_s`` later if that callback is stuck); a context shut down
    from elsewhere with ExternalShutdownException. Returns at once if a signal came before.
    """
    executor = SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    try:
        while stop.signum is None and executor.context.ok():
            executor.spin_once()  # no timeout: a timeout would create an rcl timer per call
    finally:
        stop.stopping()
        executor.remove_node(node)
        executor.shutdown()
