# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``footstep-planner demo --repeat N``: the demo N times, and how often the robot recovered.

Each run is a whole demo (``demo.run_once``: fresh bridge and planner processes, its own
bag and plots) in ``OUT/run-01``, ``OUT/run-02``, ... on a ROS domain of its own (distinct
random domains, so a node that outlives its run cannot talk to the next one), or on
``ROS_DOMAIN_ID`` for every run when it is set (the user's isolation wins; each run's nodes
are stopped before the next starts: ``domains``). Prints each
run's summary, then the recovery rate, the replans per run and both nodes' exit codes per
run; ``--json`` prints one document ``{"runs": [...], "recovered": k, "of": N, ...}``.
The exit code is 0 only if every run recovered.
"""
from __future__ import annotations

import json
import os
from pathlib import Path
import random

NODES = ('bridge', 'planner')


def aggregate(runs: list) -> dict:
    """
    Return the report of ``runs`` (summaries of ``run_once``, in order).

    Recovered k ``of`` N, replans per run, exit codes per run and, per node, how many runs
    it exited 0.
    """
    codes = [r.get('exit_codes', {}) for r in runs]
    return {'runs': runs,
            'recovered': sum(1 for r in runs if r.get('recovered')),
            'of': len(runs),
            'replans': [r.get('replans') for r in runs],
            'exit_codes': codes,
            'clean_exits': {n: sum(1 for c in codes if c.get(n) == 0) for n in NODES}}


def print_report(report: dict) -> None:
    """Print the closing lines of a repeated demo (text)."""
    n = report['of']
    print(f"recovered {report['recovered']} of {n}")
    print('replans per run: ' + ', '.join('?' if r is None else str(r)
                                          for r in report['replans']))
    print('node exit codes per run: ' + '; '.join(
        f'run-{k + 1:02d} ' + ' '.join(f'{node} {c.get(node, "?")}' for node in NODES)
        for k, c in enumerate(report['exit_codes'])))
    print('exited 0: ' + ', '.join(f'{node} {report["clean_exits"][node]}/{n}'
                                   for node in NODES))


def run_domains(count: int, ros_domain_id: str | None) -> list:
    """Return the ROS domain of each of ``count`` runs: ``ros_domain_id`` if set, else random."""
    if ros_domain_id:
        return [int(ros_domain_id)] * count
    return random.SystemRandom().sample(range(1, 201), count)


def run_repeat(args) -> int:
    """``args.repeat`` demo runs; 0 if all recovered, else 1."""
    from footstep_planner.demo.pushes import pushes_from_args
    from footstep_planner.demo.session import print_summary, run_once
    out = Path(args.out).resolve()
    pushes = pushes_from_args(args)
    domains = run_domains(args.repeat, os.environ.get('ROS_DOMAIN_ID'))
    runs = []
    for k, domain in enumerate(domains):
        run_out = out / f'run-{k + 1:02d}'
        summary = dict(run_once(args, run_out, pushes, domain), run=k + 1)
        runs.append(summary)
        if not args.json:
            print(f'--- run {k + 1}/{args.repeat}: {run_out}')
            print_summary(summary)
            print(flush=True)
    report = aggregate(runs)
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print_report(report)
    return 0 if report['recovered'] == report['of'] else 1
