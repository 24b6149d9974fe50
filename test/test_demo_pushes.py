# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
``--push FORCE_N@TIME_S[:DIRECTION_DEG[:DURATION_S]]``: what parses and what is refused.

Refused: an argparse error, exit code 2; the parts left out are taken from the old flags.
"""
import argparse
from types import SimpleNamespace

from footstep_planner import cli
from footstep_planner.demo.pushes import parse_push, Push, pushes_from_args
import pytest


def test_the_parts_of_a_push():
    assert parse_push('597@0.5') == Push(597.0, 0.5)
    assert parse_push('400@1.5:90') == Push(400.0, 1.5, 90.0)
    assert parse_push('500@3:-45:0.2') == Push(500.0, 3.0, -45.0, 0.2)


@pytest.mark.parametrize('text', ['597', '597@', '@1', 'x@1', '597@y', '597@1:', '597@1::0.2',
                                  '597@1:0:0.1:3', '597@-1', '0@1', '-5@1', 'nan@1',
                                  '597@1:inf', '597@1:0:0', '597@1:0:11', '597@1:0:abc'])
def test_malformed_or_out_of_range_pushes_are_refused(text):
    with pytest.raises(argparse.ArgumentTypeError):
        parse_push(text)


def test_a_bad_push_is_an_argparse_error_with_exit_code_2(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(['demo', '--push', '597@soon'])
    assert exc.value.code == 2
    assert "argument --push: push time: not a number: 'soon'" in capsys.readouterr().err


def test_a_duration_outside_the_bridge_range_is_refused_on_the_old_flag_too(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(['demo', '--duration-s', '20'])
    assert exc.value.code == 2
    assert 'push.duration_s range' in capsys.readouterr().err


def _args(**kw):
    base = {'push': None, 'force_n': 597.0, 'push_time_s': 0.5, 'direction_deg': 10.0,
            'duration_s': 0.1}
    return SimpleNamespace(**dict(base, **kw))


def test_without_push_the_old_flags_make_the_single_push():
    assert pushes_from_args(_args()) == [Push(597.0, 0.5, 10.0, 0.1)]


def test_pushes_in_time_order_with_left_out_parts_from_the_old_flags():
    args = _args(push=[parse_push('400@3:90:0.2'), parse_push('597@0.5')], duration_s=0.15)
    assert pushes_from_args(args) == [Push(597.0, 0.5, 10.0, 0.15), Push(400.0, 3.0, 90.0, 0.2)]


def test_parsed_by_the_demo_parser():
    args = cli.build_parser().parse_args(['demo', '--push', '597@0.5', '--push', '400@3:90'])
    assert args.push == [Push(597.0, 0.5), Push(400.0, 3.0, 90.0)]
    assert args.repeat == 1 and args.soak_s is None
