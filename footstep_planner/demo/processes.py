# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Child processes we start, we stop: the demo's nodes and recorder, the DDS tests' nodes.

A node started here runs ``python -m MODULE ...`` in its own session with its output in a
log file; stopping it sends SIGINT (a clean rclpy shutdown; SIGTERM on request, which the
nodes treat the same) and kills it only if it hangs. On Linux a child also gets SIGTERM
when the process that started it dies (``PR_SET_PDEATHSIG``): a killed demo or test run
leaves no node running (see the design note doc/design/bags_demo.md).
"""
from __future__ import annotations

import ctypes
import math
import signal
import subprocess
import sys
import time

_PR_SET_PDEATHSIG = 1


def _die_with_parent() -> None:
    """In the child, before exec: SIGTERM when the parent dies (Linux; elsewhere nothing)."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
    except (OSError, AttributeError):
        pass


def start_python(args, log_path, env=None) -> subprocess.Popen:
    """``python ARGS...`` with stdout and stderr in ``log_path``."""
    with open(log_path, 'wb') as log:  # the child keeps its own handle
        return subprocess.Popen([sys.executable, *args], env=env, stdout=log,
                                stderr=subprocess.STDOUT, start_new_session=True,
                                preexec_fn=_die_with_parent if sys.platform == 'linux' else None)


def start_node(module: str, params_file, log_path, env=None, ros_args=()) -> subprocess.Popen:
    """Start a ROS node module (``footstep_planner.nodes.planner_node``) with a parameter file."""
    return start_python(['-m', module, '--ros-args', '--params-file', str(params_file),
                         *ros_args], log_path, env)


#: a node that has not exited this long after the signal hangs (s): on a loaded machine the
#: nodes' clean exit itself (destroy, rclpy shutdown, the interpreter's) can take seconds
#: (doc/design/node_exits.md), and a node interrupts a stuck callback after
#: ``nodes.shutdown.GRACE_S``
STOP_TIMEOUT_S = 10.0


def stop(proc: subprocess.Popen, timeout_s: float = STOP_TIMEOUT_S,
         sig: int = signal.SIGINT) -> tuple:
    """
    Stop ``proc``: send ``sig`` (SIGINT by default), then SIGKILL after ``timeout_s`` (s).

    Returns:
        (exit code, seconds it took to exit; inf if it had to be killed).

    """
    if proc.poll() is not None:
        return proc.returncode, 0.0
    t0 = time.monotonic()
    proc.send_signal(sig)
    try:
        return proc.wait(timeout_s), time.monotonic() - t0
    except subprocess.TimeoutExpired:
        proc.kill()
        return proc.wait(), math.inf


def rss_mb(pid: int) -> float:
    """
    Return the resident memory (MB = 2**20 bytes) of process ``pid``.

    Read from ``VmRSS`` (kB) of ``/proc/<pid>/status``; NaN if the process is gone or the
    line is missing.
    """
    try:
        with open(f'/proc/{pid}/status') as status:
            for line in status:
                if line.startswith('VmRSS:'):
                    return int(line.split()[1]) / 1024.0
    except (OSError, ValueError, IndexError):
        pass
    return math.nan
