"""Task trees drawn: the graph, DOT text, SVG/PNG through graphviz, and the CLI options.

``retrieve``/``plan --dot/--svg/--png OUT`` draw the task tree (issue 12,
item 8) so that a 34-step tree need not be read as 260-character lines.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

import pytest

from foonlogic.cli import main
from foonlogic.kb import EXAMPLES
from foonlogic.model import Node, State, Step, TaskTree
from foonlogic.viz.tree_graph import render_tree, tree_dot, tree_graph

WEIGHTED = EXAMPLES / "weighted"
TEA = [
    "--foon",
    WEIGHTED,
    "--goal",
    WEIGHTED / "tea_goal.json",
    "--kitchen",
    WEIGHTED / "tea_kitchen.json",
    "--robot",
    "nao",
]

needs_dot = pytest.mark.skipif(
    shutil.which("dot") is None and not os.environ.get("CI"),
    reason="graphviz's dot is not installed (scripts/setup.sh installs it)",
)


def _run(capsys, argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def _toy_tree() -> TaskTree:
    tea, sweet = Node("tea", (State("plain"),)), Node("tea", (State("sweet"),))
    cup = Node('cup "best" <b>', (State("in", "tray"),))
    return TaskTree(
        sweet,
        (
            Step(1, "pour", (tea, cup), (tea, cup), 0.5, "human"),
            Step(2, "stir", (tea, Node("spoon")), (sweet,), 0.9),
        ),
        success_probability=0.45,
        human_steps=1,
    )


def test_graph_shares_objects_between_steps():
    g = tree_graph(_toy_tree())
    objects = [n for n in g["nodes"] if n["kind"] == "object"]
    motions = [n for n in g["nodes"] if n["kind"] == "motion"]
    assert [m["performer"] for m in motions] == ["human", "robot"]
    # tea [plain] is made by step 1 and used by step 2: one node
    assert sorted(o["text"] for o in objects) == sorted(
        ["tea [plain]", 'cup "best" <b> [in [tray]]', "spoon", "tea [sweet]"]
    )
    assert [o["text"] for o in objects if o["goal"]] == ["tea [sweet]"]
    assert {o["text"] for o in objects if o["leaf"]} == {"spoon"}
    assert len(g["edges"]) == 4 + 3


def test_dot_quotes_labels():
    dot = tree_dot(_toy_tree())
    assert 'label="cup \\"best\\" <b> [in [tray]]"' in dot
    assert dot.count("->") == 7


@needs_dot
def test_retrieve_draws_the_tea_tree(tmp_path, capsys):
    outs = {fmt: tmp_path / f"tea.{fmt}" for fmt in ("dot", "svg", "png")}
    code, out, err = _run(
        capsys, ["retrieve", *TEA, "--dot", outs["dot"], "--svg", outs["svg"], "--png", outs["png"]]
    )
    assert code == 0, err
    assert "8 step(s)" in out
    dot = outs["dot"].read_text()
    assert dot.count("shape=box") == 8  # one motion node per step
    assert "8. stir (robot 95%)" in dot
    svg = outs["svg"].read_text()
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg and "8. stir (robot 95%)" in svg
    assert outs["png"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for p in outs.values():
        assert f"wrote {p}" in err
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temp files


def test_plan_draws_the_chosen_tree_with_human_steps(tmp_path, capsys):
    out_file = tmp_path / "plan.dot"
    code, out, err = _run(capsys, ["plan", *TEA, "--dot", out_file])
    assert code == 0, err
    dot = out_file.read_text()
    assert "chosen M = 4" in out
    assert dot.count('fillcolor="#dd8452"') == 4  # the 4 human steps, orange
    assert dot.count('fillcolor="#4c72b0"') == 4
    assert "4 by the human" in dot


def test_dot_to_stdout_moves_the_text_to_stderr(capsys):
    code, out, err = _run(capsys, ["retrieve", *TEA, "--dot", "-"])
    assert code == 0
    assert out.startswith('digraph "task tree" {') and out.rstrip().endswith("}")
    assert "task tree for tea" in err


def test_no_tree_draws_nothing(tmp_path, capsys):
    out_file = tmp_path / "none.dot"
    code, out, err = _run(
        capsys,
        [
            "retrieve",
            "--foon",
            WEIGHTED,
            "--goal",
            WEIGHTED / "tea_goal.json",
            "--kitchen",
            '[{"label": "spoon", "states": ["clean"]}]',
            "--dot",
            out_file,
        ],
    )
    assert code == 2
    assert "nothing drawn" in err
    assert not out_file.exists()


@pytest.mark.parametrize(
    "bad, message",
    [
        ("{folder}", "is a folder"),
        ("{missing}/x.dot", "no such folder"),
    ],
)
def test_bad_output_path_fails_before_loading(tmp_path, capsys, bad, message):
    path = bad.format(folder=tmp_path, missing=tmp_path / "nope")
    with pytest.raises(SystemExit) as exc:
        main(["retrieve", *map(str, TEA), "--dot", path])
    assert exc.value.code == 2
    assert message in capsys.readouterr().err


def test_method_all_is_refused(tmp_path, capsys):
    code, out, err = _run(
        capsys, ["retrieve", *TEA, "--method", "all", "--dot", tmp_path / "x.dot"]
    )
    assert code == 1 and "not with --method all" in err
    assert out == ""


def test_never_replaces_a_non_regular_file(tmp_path):
    (tmp_path / "d.dot").mkdir()
    with pytest.raises(ValueError, match="not a regular file"):
        render_tree(_toy_tree(), tmp_path / "d.dot")
    assert (tmp_path / "d.dot").is_dir()


@needs_dot
def test_cli_in_a_subprocess(tmp_path):
    out_file = tmp_path / "t.svg"
    proc = subprocess.run(
        [sys.executable, "-m", "foonlogic", "retrieve", *map(str, TEA), "--svg", str(out_file)],
        capture_output=True,
        text=True,
        timeout=120,
        stdin=subprocess.DEVNULL,
    )
    assert proc.returncode == 0, proc.stderr
    assert "<svg" in out_file.read_text()
