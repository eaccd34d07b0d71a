"""Bad option values are usage errors (exit 2, one message), never tracebacks."""

from __future__ import annotations

import pytest

from foonlogic.cli import build_parser, main

BAD = [
    (["expand", "kb/examples", "-o", "x.txt", "--threshold", "2"], "from 0 to 1"),
    (["expand", "kb/examples", "-o", "x.txt", "--threshold", "high"], "not a number"),
    (["execute", "--seed", "-1"], "0 or more"),
    (["execute", "--human-rate", "1.2"], "from 0 to 1"),
    (["execute", "--human-steps", "many"], "'auto'"),
    (["retrieve", "--goal", "g", "--kitchen", "k", "--timeout", "0"], "more than 0"),
    (["retrieve", "--goal", "g", "--kitchen", "k", "--human-steps", "-2"], "'auto'"),
    (["experiment", "random-search", "--kitchen-fraction", "0"], "more than 0"),
]


@pytest.mark.parametrize(
    "argv,message", BAD, ids=lambda v: " ".join(v) if isinstance(v, list) else v
)
def test_bad_option_value_is_a_usage_error(argv, message, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert message in err
    assert "Traceback" not in err


def _subparsers(parser):
    for action in parser._actions:
        if action.__class__.__name__ == "_SubParsersAction":
            for name, sub in action.choices.items():
                yield [name], sub
                for path, subsub in _subparsers(sub):
                    yield [name, *path], subsub


def test_every_command_and_option_has_help():
    parser = build_parser()
    commands = list(_subparsers(parser))
    assert len(commands) > 10
    for path, sub in commands:
        assert sub.description or sub.format_usage(), path
        for action in sub._actions:
            if action.option_strings and action.dest != "help":
                assert action.help, (
                    f"foonlogic {' '.join(path)} {action.option_strings[0]} has no help"
                )
