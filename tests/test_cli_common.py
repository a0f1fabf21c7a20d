"""Helpers the sub-commands share: one grammar for mode lists, one format per number kind."""

import argparse

import pytest

from torvib.cli.common import margin_percent, mode_list, percent, signed_percent
from torvib.cli.main import build_parser


def test_mode_list_grammar():
    assert mode_list("3,10") == [3, 10]
    assert mode_list("2-5,13") == [2, 3, 4, 5, 13]
    assert mode_list(" 13 ") == [13]
    for bad in ("0", "5-2", "x", "2-", ""):
        with pytest.raises(argparse.ArgumentTypeError):
            mode_list(bad)


@pytest.mark.parametrize("command", ["sensitivity", "tune"])
def test_sensitivity_and_tune_read_modes_alike(command):
    args = build_parser().parse_args([command, "model.yaml", "--modes", "12-14,20"])
    assert args.modes == [12, 13, 14, 20]


def test_number_formats_say_what_they_are():
    assert percent(0.449) == "45%"  # an energy share
    assert margin_percent(0.1) == "10 %"  # a separation margin as the model file writes it
    assert signed_percent(-0.0153) == "-1.53%"  # a mode's signed margin


@pytest.mark.parametrize("argv", [
    ["modal", "m.yaml", "--modes", "5", "--json", "-"], ["check", "m.yaml"],
    ["resonance", "m.yaml"], ["sensitivity", "m.yaml", "--method", "central", "--top", "3"],
    ["tune", "m.yaml", "--modes", "2-3"], ["response", "m.yaml"], ["transient", "m.yaml"],
    ["draw", "m.yaml", "-o", "x.png"], ["report", "m.yaml", "-o", "x.html"]])
def test_a_parser_built_for_one_command_reads_it_as_the_full_parser_does(argv):
    # the CLI builds only the named sub-command's arguments (start-up time); the invariant:
    # the same namespace as the parser of every command
    full, alone = build_parser().parse_args(argv), build_parser(argv).parse_args(argv)
    assert vars(alone) == vars(full)
    one = build_parser(argv)._subparsers._group_actions[0].choices  # noqa: SLF001
    assert argv[0] in one and len(one) <= 2
