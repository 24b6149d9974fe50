# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``footstep-planner``: the command-line tool (where ROS users would type ros2 bag/launch).

Each sub-command lives in its own module, which provides ``add_arguments(parser)`` and
``run(args) -> int`` (the exit code). Building the parser imports every one of them (for its
arguments), so a module imports what is heavy (numba, scipy, rclpy, the planner) inside the
functions that need it, and ``--help`` stays fast; a module that fails to import only
disables its own command (it reports why when run).
"""
from __future__ import annotations

import argparse
import importlib
import sys

# name -> (module, one-line help)
COMMANDS = {
    'demo': ('footstep_planner.demo.main',
             "the paper's push-recovery experiment on the mock robot"),
    'pushes': ('footstep_planner.sim.push_benchmark',
               'largest recovered push per direction vs the capturability bound'),
    'bench': ('footstep_planner.bench', 'timing benchmarks (median, p99, ratios)'),
    'replay': ('footstep_planner.bags.replay_cli', 'run the planner over a recorded bag'),
    'record': ('footstep_planner.bags.record_cli', 'record live topics to a rosbag2 MCAP bag'),
    'params': ('footstep_planner.params_cli', 'list the parameters of a node (Markdown)'),
}


class _IntermixedParser(argparse.ArgumentParser):
    """
    Sub-command parser that takes options between positionals, via ``parse_intermixed_args``.

    E.g. ``record OUT --duration 5 /a /b``. The top level cannot use it (its sub-command
    positional is refused), so each sub-command parser does; the library's intermixed parse
    calls ``parse_known_args`` itself, which then must be the plain one.
    """

    _intermixing = False

    def parse_known_args(self, args=None, namespace=None):
        if self._intermixing:
            return super().parse_known_args(args, namespace)
        self._intermixing = True
        try:
            return self.parse_known_intermixed_args(args, namespace)
        finally:
            self._intermixing = False


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog='footstep-planner',
        description='Online foot placement for humanoid push recovery '
                    '(singular LQ preview regulation + DIRECT).')
    sub = parser.add_subparsers(dest='command', metavar='COMMAND',
                                parser_class=_IntermixedParser)
    for name, (module_name, help_text) in COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        p.set_defaults(_module=module_name)
        try:
            module = importlib.import_module(module_name)
        except ImportError as exc:
            p.set_defaults(_import_error=exc)
            continue
        module.add_arguments(p)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, 'command', None):
        parser.print_help()
        return 0
    if getattr(args, '_import_error', None) is not None:
        print(f'footstep-planner {args.command}: not available: {args._import_error}',
              file=sys.stderr)
        return 2
    module = importlib.import_module(args._module)
    try:
        return int(module.run(args) or 0)
    except KeyboardInterrupt:
        print('interrupted', file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. `footstep-planner params | head`
        return 0


if __name__ == '__main__':
    sys.exit(main())
