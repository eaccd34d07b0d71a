"""Goals, kitchens and interactive answers as users give them, through the CLI in a subprocess.

Issue 11 item 6 (checked goal/kitchen JSON, never a traceback) and item 5's
goal part (a 10 MB label), issue 12 items 1-3 (unknown keys and unmatched
kitchen items, goals by label in every command, bounded interactive input).
Each test runs ``python -m foonlogic`` on the bridge of ``FOONLOGIC_ENGINE``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from foonlogic.kb import EXAMPLES
from foonlogic.objects_io import MAX_LABEL_LENGTH

ROOT = Path(__file__).resolve().parents[1]
WEIGHTED = EXAMPLES / "weighted"
TEA = WEIGHTED / "tea_fig7_1.txt"
TEA_GOAL = WEIGHTED / "tea_goal.json"
TEA_KITCHEN = WEIGHTED / "tea_kitchen.json"
POTATO = WEIGHTED / "mashed_potato_fig7_3.txt"
POTATO_GOAL = WEIGHTED / "mashed_potato_goal.json"
POTATO_KITCHEN = WEIGHTED / "mashed_potato_kitchen.json"


def foonlogic(
    *args, cwd: Path, stdin=subprocess.DEVNULL, input: str | None = None, timeout: float = 120
) -> subprocess.CompletedProcess:
    """Run ``python -m foonlogic ARGS`` on this checkout, in ``cwd``."""
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(ROOT), *filter(None, [os.environ.get("PYTHONPATH")])]),
    }
    env.pop("FOONLOGIC_CACHE_DIR", None)
    return subprocess.run(
        [sys.executable, "-m", "foonlogic", *map(str, args)],
        cwd=cwd,
        env=env,
        stdin=None if input is not None else stdin,
        input=input,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def one_error(run: subprocess.CompletedProcess) -> str:
    """The one line of a user error: status 1, nothing on stdout, no traceback."""
    assert run.returncode == 1, (run.returncode, run.stdout[-500:], run.stderr[-2000:])
    assert "Traceback" not in run.stderr and run.stdout == ""
    lines = run.stderr.splitlines()
    assert lines and lines[0].startswith("foonlogic: error: "), run.stderr[-2000:]
    return lines[0]


# name: (the file's text, what the first line of the error says after "FILE")
BAD_JSON = {
    "numeric states": (
        '[{"label": "tea", "states": 5}]',
        ": item 1: states: expected a list of states (or one state as a string), not the number 5",
    ),
    "numeric ingredient": (
        '[{"label": "tea", "ingredients": ["sugar", 7]}]',
        ": item 1: ingredients: ingredient 2: expected a string, not the number 7",
    ),
    "numeric label": ('{"label": 42}', ": item 1: label: expected a string, not the number 42"),
    "state object without label": (
        '[{"label": "tea", "states": [{"relative": "cup"}]}]',
        ": item 1: states: state 1: label: missing",
    ),
    "100,000 nested lists": ("[" * 100_000, ":1: JSON nested more than 100 deep"),
    "a 100,000-digit number": (
        '[{"label": "tea", "states": [' + "9" * 100_000 + "]}]",
        ": item 1: states: state 1: expected a string or an object "
        '{"label": "in", "relative": "bowl"}, not a number of 100,000 '
        "characters",
    ),
    "lone surrogate": (
        '[{"label": "tea"}, {"label": "\\ud800"}]',
        ": item 2: label: a lone surrogate",
    ),
    "bidi control": ('[{"label": "tea\\u202e"}]', ": item 1: label: a bidirectional-text control"),
    "misspelt key": (
        '[{"label": "tea", "stats": ["hot"]}]',
        ': item 1: unknown key "stats" (did you mean "states"?); an object has the '
        "keys label, states, ingredients",
    ),
    "misspelt state key": (
        '[{"label": "tea", "states": [{"label": "in", "relativ": "cup"}]}]',
        ': item 1: states: state 1: unknown key "relativ" (did you mean "relative"?)',
    ),
    "key given twice": (
        '[{"label": "tea", "label": "coffee"}]',
        ": item 1: label: the key is given twice",
    ),
    "not objects": ("[1, 2]", ": item 1: expected an object such as"),
}


# each case once, as a goal or as a kitchen in turn (one process each: python and rerun take
# seconds to import on a busy machine); tests/test_cli_objects.py tries both in-process
@pytest.mark.parametrize(
    "case, option",
    [(case, ("--goal", "--kitchen")[i % 2]) for i, case in enumerate(sorted(BAD_JSON))],
)
def test_bad_goal_or_kitchen_json_is_one_error_naming_file_item_and_key(tmp_path, case, option):
    text, says = BAD_JSON[case]
    bad = tmp_path / "bad.json"
    bad.write_text(text, encoding="utf-8")
    files = {"--goal": TEA_GOAL, "--kitchen": TEA_KITCHEN, option: bad}
    line = one_error(
        foonlogic(
            "retrieve",
            "--foon",
            TEA,
            "--goal",
            files["--goal"],
            "--kitchen",
            files["--kitchen"],
            cwd=tmp_path,
        )
    )
    assert line.startswith(f"foonlogic: error: {bad}{says}"), line
    assert len(line) < 500  # quotes at most ~200 characters of the input


def test_course_form_states_string_is_one_state(tmp_path):
    # FOON course tools write "states": "sweetened"; it is that state, not s, w, e, t, n, d
    goal = tmp_path / "goal_nodes.json"
    goal.write_text(
        json.dumps(
            {"label": "tea", "states": "sweetened", "ingredients": [], "container": "tea cup"}
        )
    )
    run = foonlogic(
        "retrieve", "--foon", TEA, "--goal", goal, "--kitchen", TEA_KITCHEN, "--json", cwd=tmp_path
    )
    assert run.returncode == 0, run.stderr
    tree = json.loads(run.stdout)
    assert tree["found"] and tree["goal"]["label"] == "tea"
    assert "sweetened" in tree["goal"]["states"]


@pytest.mark.parametrize("command", ["retrieve", "plan", "execute"])
def test_empty_goal_list_is_an_error(tmp_path, command):
    goal = tmp_path / "goals.json"
    goal.write_text("[]\n")
    line = one_error(
        foonlogic(command, "--foon", TEA, "--goal", goal, "--kitchen", TEA_KITCHEN, cwd=tmp_path)
    )
    assert line == f"foonlogic: error: {goal}: holds no goal (an empty list); give at least one"
    assert not (tmp_path / "logs").exists()


def test_ten_megabyte_goal_label_is_a_short_clear_error(tmp_path):
    goal = tmp_path / "goal.json"
    goal.write_text(json.dumps({"label": "tea" * 3_500_000, "states": []}))
    run = foonlogic(
        "retrieve",
        "--foon",
        TEA,
        "--goal",
        goal,
        "--kitchen",
        TEA_KITCHEN,
        cwd=tmp_path,
        timeout=60,
    )
    line = one_error(run)
    assert line.startswith(
        f"foonlogic: error: {goal}: item 1: label: a label of 10,500,000 "
        f"characters is longer than the {MAX_LABEL_LENGTH:,} a label may have"
    )
    assert len(run.stderr) < 400


# -- issue 12, item 1: checked kitchens -------------------------------------------------


def _potato_kitchen_with(tmp_path: Path, old: str, new: str) -> Path:
    items = json.loads(POTATO_KITCHEN.read_text())
    for item in items:
        if item["label"] == old:
            item["label"] = new
    path = tmp_path / "kitchen.json"
    path.write_text(json.dumps(items))
    return path


def test_kitchen_items_matching_no_foon_object_are_warnings_in_json_and_errors_with_strict(
    tmp_path,
):
    kitchen = _potato_kitchen_with(tmp_path, "masher", "mashr")
    index = 1 + [i["label"] for i in json.loads(kitchen.read_text())].index("mashr")
    warning = (
        f"foonlogic: warning: {kitchen}: item {index}: 'mashr' matches no FOON object "
        "(nearest: masher"
    )
    common = ["--foon", POTATO, "--goal", POTATO_GOAL, "--kitchen", kitchen]
    for command in ("retrieve", "plan"):
        run = foonlogic(command, *common, "--json", cwd=tmp_path)
        assert run.returncode == 0, run.stderr
        assert run.stderr.startswith(warning) and run.stderr.count("\n") == 1, run.stderr
        [unmatched] = json.loads(run.stdout)["unmatched_kitchen"]
        assert unmatched["item"] == index and unmatched["label"] == "mashr"
        assert unmatched["nearest"][0] == "masher"
        # with --strict the same is an error, and nothing is planned
        line = one_error(foonlogic(command, *common, "--strict", cwd=tmp_path))
        assert line.startswith(
            f"foonlogic: error: {kitchen}: item {index}: 'mashr' matches no "
            "FOON object (nearest: masher"
        )
    clean = foonlogic(
        "retrieve",
        "--foon",
        POTATO,
        "--goal",
        POTATO_GOAL,
        "--kitchen",
        POTATO_KITCHEN,
        "--json",
        cwd=tmp_path,
    )
    assert clean.returncode == 0 and clean.stderr == ""
    assert json.loads(clean.stdout)["unmatched_kitchen"] == []


def test_unknown_kitchen_key_names_file_item_and_key(tmp_path):
    items = json.loads(POTATO_KITCHEN.read_text())
    items[2]["stats"] = items[2].pop("states")
    kitchen = tmp_path / "kitchen.json"
    kitchen.write_text(json.dumps(items))
    line = one_error(
        foonlogic(
            "execute", "--foon", POTATO, "--goal", POTATO_GOAL, "--kitchen", kitchen, cwd=tmp_path
        )
    )
    assert line.startswith(
        f'foonlogic: error: {kitchen}: item 3: unknown key "stats" (did you mean "states"?)'
    )
    assert not (tmp_path / "logs").exists()


# -- issue 12, item 2: goals by label everywhere -----------------------------------------


@pytest.mark.parametrize("command", ["retrieve", "plan", "execute"])
def test_goal_by_label_in_every_command(tmp_path, command):
    extra = ["--seed", "1", "--log", tmp_path / "run.rrd"] if command == "execute" else []
    kitchen = '[{"label": "potato", "states": ["boiled"]}, {"label": "fork", "states": ["clean"]}]'
    by_label = foonlogic(
        command, "--foon", POTATO, "--goal", "potato", "--kitchen", kitchen, *extra, cwd=tmp_path
    )
    line = one_error(by_label)
    assert line.startswith(
        "foonlogic: error: goal 'potato' names 5 FOON objects (potato [boiled], potato [mashed], "
    )
    assert "give its states, e.g. --goal '{" in line
    assert not (tmp_path / "run.rrd").exists()
    # the goal's states pick one; a label of one FOON object ("fork"-like) needs none
    mashed = '{"label": "potato", "states": ["mashed"]}'
    for goal in (mashed, "O\tpotato\nS\tmashed\n"):
        run = foonlogic(
            command,
            "--foon",
            POTATO,
            "--goal",
            goal,
            "--kitchen",
            kitchen,
            *extra,
            "--json",
            cwd=tmp_path,
        )
        assert run.returncode == 0, run.stderr
        out = json.loads(run.stdout)
        steps = (
            out["steps"]
            if command == "execute"
            else out["plan"]["units"]
            if command == "plan"
            else out["units"]
        )
        assert [s["motion"] for s in steps] == ["mash"]
        (tmp_path / "run.rrd").unlink(missing_ok=True)
    juice = tmp_path / "juice.txt"
    juice.write_text(
        "O\torange\nS\twhole\nO\tsqueezer\nS\tclean\nM\tsqueeze\tAssumed\tAssumed\n"
        "O\tjuice\nS\tfresh\n//\n"
    )
    run = foonlogic(
        command,
        "--foon",
        juice,
        "--goal",
        "juice",
        "--kitchen",
        '[{"label": "orange", "states": ["whole"]}, {"label": "squeezer", "states": ["clean"]}]',
        *extra,
        "--json",
        cwd=tmp_path,
    )
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    goal = out["plan"]["goal"] if command == "plan" else out["goal"]
    assert goal == {"label": "juice", "states": ["fresh"], "ingredients": []}


def test_goal_that_looks_like_a_missing_file_says_so(tmp_path):
    line = one_error(
        foonlogic(
            "retrieve",
            "--foon",
            POTATO,
            "--goal",
            "goals/potato.json",
            "--kitchen",
            POTATO_KITCHEN,
            cwd=tmp_path,
        )
    )
    assert line == "foonlogic: error: no such goal file: goals/potato.json"


# -- issue 12, item 3: bounded interactive input -------------------------------------------

INTERACTIVE = [
    "execute",
    "--foon",
    POTATO,
    "--goal",
    POTATO_GOAL,
    "--kitchen",
    POTATO_KITCHEN,
    "--human-steps",
    "1",
    "--seed",
    "2",
    "--interactive",
]


def test_interactive_input_that_never_answers_gets_three_tries(tmp_path):
    # what `yes banana | foonlogic execute ... --interactive` gives, bounded
    run = foonlogic(
        *INTERACTIVE,
        "--log",
        tmp_path / "run.rrd",
        cwd=tmp_path,
        input="banana\n" * 100_000,
        timeout=60,
    )
    assert run.returncode == 1 and "Traceback" not in run.stderr
    assert run.stdout.count("please answer done, failed or skip (not 'banana')") == 3
    [line] = run.stderr.splitlines()
    assert line == (
        "foonlogic: error: no answer for step 3 (mash) after 3 tries (the input is "
        "not a terminal): the answers are done, failed or skip; the run so far is "
        f"recorded in {tmp_path / 'run.rrd'}"
    )
    summary = foonlogic("log", "summary", tmp_path / "run.rrd", "--json", cwd=tmp_path)
    assert json.loads(summary.stdout)["status"] == "interrupted"


def test_interactive_input_closed_is_one_line(tmp_path):
    run = foonlogic(*INTERACTIVE, "--log", tmp_path / "run.rrd", cwd=tmp_path)
    assert run.returncode == 1 and "Traceback" not in run.stderr
    [line] = run.stderr.splitlines()
    assert line == (
        "foonlogic: error: no answer for step 3 (mash): input closed; the run so far "
        f"is recorded in {tmp_path / 'run.rrd'}"
    )
    assert "Interaction" not in line and "Error" not in line
