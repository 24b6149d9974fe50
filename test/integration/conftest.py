# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The DDS tests' processes: the bridge (mock robot) and the planner node, started and stopped.

``node_pair`` is a factory: ``node_pair(domain_id=None, bridge_params=None,
planner_params=None)`` starts both nodes from the packaged parameter files (``-p`` overrides
from the dicts) in the given ROS domain (None: this run's ``ROS_DOMAIN_ID``), each with its
log file, and returns a :class:`NodePair`. Every pair it started is stopped when the test
module ends, by its process ids (SIGINT, then SIGKILL if a node hangs), whatever the test
did with it.
"""
from __future__ import annotations

from dataclasses import dataclass
import os
from pathlib import Path
from typing import Callable, Iterator

from footstep_planner.demo.processes import start_node, stop
import pytest

REPO = Path(__file__).resolve().parents[2]
NODES = {'bridge': ('footstep_planner.nodes.bridge_node', 'bridge.yaml'),
         'planner': ('footstep_planner.nodes.planner_node', 'planner.yaml')}


@dataclass
class NodePair:
    """The bridge and planner processes of one test module, their logs and ROS domain."""

    procs: dict        # 'bridge' / 'planner' -> subprocess.Popen
    logs: Path         # the folder of '<name>.log'
    domain_id: int


def _ros_args(params: dict | None) -> tuple:
    """Return ``('-p', 'name:=value', ...)`` for the parameter overrides ``params``."""
    args: list = []
    for name, value in (params or {}).items():
        text = str(value).lower() if isinstance(value, bool) else str(value)
        args += ['-p', f'{name}:={text}']
    return tuple(args)


def _stop_all(procs: list) -> None:
    """Stop every process in ``procs`` still running (SIGINT, then SIGKILL), each reaped."""
    for proc in procs:
        stop(proc)   # returns at once for one already exited


@pytest.fixture(scope='module')
def node_pair(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Callable[..., NodePair]]:
    """Return a factory of bridge + planner pairs; stop each process at the module's end."""
    started: list = []

    def start(domain_id: int | None = None, bridge_params: dict | None = None,
              planner_params: dict | None = None) -> NodePair:
        logs = tmp_path_factory.mktemp('logs')
        env = dict(os.environ)
        if domain_id is not None:
            env['ROS_DOMAIN_ID'] = str(domain_id)
        overrides = {'bridge': bridge_params, 'planner': planner_params}
        procs = {}
        for name, (module, params_file) in NODES.items():
            procs[name] = start_node(module, REPO / 'config' / params_file,
                                     logs / f'{name}.log', env,
                                     ros_args=_ros_args(overrides[name]))
            started.append(procs[name])
        return NodePair(procs, logs, int(env.get('ROS_DOMAIN_ID', '0')))

    yield start
    _stop_all(started)
