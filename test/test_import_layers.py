# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The layers of the data flow hold (import-linter's contracts in setup.cfg), no cycles.

A cycle among modules is found with grimp (import-linter's graph): the strongly
connected components of the import graph, by Tarjan's algorithm, must be single modules.
"""
from pathlib import Path
import subprocess
import sys

import grimp
from lint_paths import ROOT
import pytest

PACKAGES = ('footstep_planner', 'msg_adapters', 'hrp3l_description')


@pytest.mark.linter
def test_the_import_contracts_are_kept():
    lint_imports = Path(sys.executable).with_name('lint-imports')
    run = subprocess.run([str(lint_imports), '--config', 'setup.cfg'],
                         cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-6000:] + run.stderr[-2000:]
    assert '0 broken' in run.stdout


def cycles(edges: dict) -> list:
    """Return the strongly connected components of more than one node (Tarjan)."""
    index, low, stack, on, out, count = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = count[0]
        count[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in list(edges):
        if v not in index:
            visit(v)
    return out


def test_cycles_finds_a_cycle_and_no_false_one():
    assert cycles({'a': ['b'], 'b': ['c'], 'c': ['a'], 'd': ['a']}) == [['a', 'b', 'c']]
    assert cycles({'a': ['b'], 'b': ['c'], 'd': ['a']}) == []


def test_no_module_takes_part_in_an_import_cycle():
    graph = grimp.build_graph(*PACKAGES)
    edges = {m: graph.find_modules_directly_imported_by(m) for m in graph.modules}
    # a package's __init__ that re-exports its modules is not a cycle of design
    edges = {m: [w for w in ws if not m.startswith(w + '.')] for m, ws in edges.items()}
    assert cycles(edges) == []
