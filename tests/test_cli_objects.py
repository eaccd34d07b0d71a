"""Goal and kitchen files a user gets wrong, through the commands that read them.

``retrieve``, ``plan`` and ``execute`` read ``--goal`` and ``--kitchen``
with :mod:`foonlogic.objects_io`; a damaged file must give one
``foonlogic: error: FILE:LINE: ...`` message (and the line, where there is
one) and exit status 1, never a traceback.
"""

from __future__ import annotations

import json

import pytest

from foonlogic.cli import main
from foonlogic.errors import FoonSyntaxError
from foonlogic.kb import EXAMPLES
from foonlogic.objects_io import parse_objects, read_goals, read_objects

WEIGHTED = EXAMPLES / "weighted"
FOON = WEIGHTED / "tea_fig7_1.txt"
GOAL = WEIGHTED / "tea_goal.json"
KITCHEN = WEIGHTED / "tea_kitchen.json"

# name: (file content, the reason the error gives, the line it names)
DAMAGED = {
    "cut-off object": (b"{\n", "not valid JSON", 1),
    "cut-off list": (b'[{"label": "tea",\n  "states": ["hot"],\n\n', "not valid JSON", 2),
    "empty": (b"", "the file is empty", 1),
    "whitespace": (b" \n\t\n  \n", "the file is empty", 1),
    "invalid UTF-8": (b'[\n{"label": "t\xffa"}]\n', "not UTF-8 text", 2),
}


def _run(capsys, argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("damage", sorted(DAMAGED))
@pytest.mark.parametrize("command", ("retrieve", "plan", "execute"))
@pytest.mark.parametrize("option", ("--goal", "--kitchen"))
def test_damaged_file_is_one_error(tmp_path, capsys, command, option, damage):
    content, reason, line = DAMAGED[damage]
    bad = tmp_path / "bad.json"
    bad.write_bytes(content)
    files = {"--goal": GOAL, "--kitchen": KITCHEN, option: bad}
    extra = ["--seed", "1", "--log", tmp_path / "run.rrd"] if command == "execute" else []
    code, out, err = _run(
        capsys,
        [
            command,
            "--foon",
            FOON,
            "--goal",
            files["--goal"],
            "--kitchen",
            files["--kitchen"],
            *extra,
        ],
    )
    assert code == 1
    lines = err.splitlines()
    assert lines[0].startswith(f"foonlogic: error: {bad}:{line}: {reason}"), err
    assert len(lines) <= 2 and "Traceback" not in err
    if damage in ("empty", "whitespace"):
        assert len(lines) == 1  # no empty line shown
    assert out == ""


def test_cut_off_json_names_its_last_line():
    with pytest.raises(FoonSyntaxError, match="ends before the JSON does") as info:
        parse_objects('[{"label": "tea",\n "states": ["hot"]}\n\n', "g.json")
    assert (info.value.line, info.value.text) == (2, ' "states": ["hot"]}')
    with pytest.raises(FoonSyntaxError) as info:  # an error inside the text keeps its line
        parse_objects('[{"label": "tea",\n ]\n', "g.json")
    assert info.value.line == 2 and "ends before" not in info.value.reason


def test_byte_order_mark_is_read_like_plain_utf8(tmp_path, capsys):
    plain = GOAL.read_bytes()
    marked = tmp_path / "goal.json"
    marked.write_bytes(b"\xef\xbb\xbf" + plain)
    assert read_goals(marked) == read_goals(GOAL)
    kitchen = tmp_path / "kitchen.json"
    kitchen.write_bytes(b"\xef\xbb\xbf" + KITCHEN.read_bytes())
    assert read_objects(kitchen) == read_objects(KITCHEN)
    answers = []
    for goal, kit in ((GOAL, KITCHEN), (marked, kitchen)):
        code, out, err = _run(
            capsys, ["retrieve", "--foon", FOON, "--goal", goal, "--kitchen", kit, "--json"]
        )
        assert code == 0, err
        answers.append(json.loads(out))
    assert answers[0] == answers[1] and answers[0]["found"]


def test_foon_text_blocks_with_byte_order_mark(tmp_path):
    marked = tmp_path / "kitchen.txt"
    marked.write_bytes("\ufeffO\tkettle\nS\tempty\n".encode("utf-8"))
    assert [str(o) for o in read_objects(marked)] == ["kettle [empty]"]


# name: (file content, what the error says after the file's name)
BREAKS_A_RULE = {
    "numeric states": ('[{"label": "tea", "states": 5}]', ": item 1: states: expected a list"),
    "deep": ("[" * 5000, ":1: JSON nested more than 100 deep"),
    "huge number": (
        '{"label": ' + "1" * 5000 + "}",
        ": item 1: label: expected a string, not a number of 5,000 characters",
    ),
    "unknown key": ('[{"label": "tea", "ingredient": []}]', ': item 1: unknown key "ingredient"'),
}


@pytest.mark.parametrize("case", sorted(BREAKS_A_RULE))
@pytest.mark.parametrize("command", ("retrieve", "plan", "execute"))
@pytest.mark.parametrize("option", ("--goal", "--kitchen"))
def test_file_breaking_a_rule_is_one_error(tmp_path, capsys, command, option, case):
    content, says = BREAKS_A_RULE[case]
    bad = tmp_path / "bad.json"
    bad.write_text(content)
    files = {"--goal": GOAL, "--kitchen": KITCHEN, option: bad}
    extra = ["--seed", "1", "--log", tmp_path / "run.rrd"] if command == "execute" else []
    code, out, err = _run(
        capsys,
        [
            command,
            "--foon",
            FOON,
            "--goal",
            files["--goal"],
            "--kitchen",
            files["--kitchen"],
            *extra,
        ],
    )
    assert code == 1 and out == ""
    assert err.startswith(f"foonlogic: error: {bad}{says}"), err
    assert len(err.splitlines()) <= 2 and len(err) < 600
    assert not (tmp_path / "run.rrd").exists()


def test_syntax_error_on_a_long_line_quotes_around_it(tmp_path, capsys):
    bad = tmp_path / "goal.json"
    bad.write_text('[{"label": "' + "tea" * 400_000 + '" "states": []}]')
    code, out, err = _run(capsys, ["retrieve", "--foon", FOON, "--goal", bad, "--kitchen", KITCHEN])
    assert code == 1 and out == ""
    first, shown = err.splitlines()
    assert first == (
        f"foonlogic: error: {bad}:1: not valid JSON: Expecting ',' delimiter (column 1200015)"
    )
    assert shown.startswith("    …") and shown.endswith('" "states": []}]')
    assert len(shown) < 220


def test_kitchen_from_a_pipe_and_a_folder_refused(tmp_path, capsys):
    import os
    import threading

    fifo = tmp_path / "kitchen.fifo"  # what --kitchen <(...) passes: /dev/fd/N
    os.mkfifo(fifo)

    def feed() -> None:
        with open(fifo, "wb") as f:
            f.write(KITCHEN.read_bytes())

    writer = threading.Thread(target=feed, daemon=True)
    writer.start()
    code, out, err = _run(
        capsys, ["retrieve", "--foon", FOON, "--goal", GOAL, "--kitchen", fifo, "--json"]
    )
    writer.join(timeout=10)
    assert code == 0, err
    assert json.loads(out)["found"] is True
    code, out, err = _run(
        capsys, ["retrieve", "--foon", FOON, "--goal", GOAL, "--kitchen", tmp_path]
    )
    assert code == 1 and out == ""
    assert err == f"foonlogic: error: {tmp_path} is a folder, not a goal or kitchen file\n"
