"""The commands of chapter 6.

similar, expand, generalize, experiment, retrieve --substitute/--generalize.
"""

from __future__ import annotations

import json

import pytest

from foonlogic.cli import main
from foonlogic.kb import EXAMPLES, KnowledgeBase

SALAD_KITCHEN = [
    {"label": "lettuce", "states": ["whole", {"label": "on", "relative": "cutting board"}]},
    {"label": "knife", "states": ["clean"]},
    {"label": "spoon", "states": ["clean"]},
    {"label": "bowl", "states": ["contains"], "ingredients": ["tomato", "cucumber"]},
]
SALAD = {"label": "salad", "states": ["mixed", {"label": "in", "relative": "bowl"}]}


@pytest.fixture
def overrides(tmp_path):
    path = tmp_path / "ov.tsv"
    path.write_text("kale\tlettuce\t0.86\nkale\tspinach\t0.8\n")
    return str(path)


@pytest.fixture
def salad_files(tmp_path):
    g, k = tmp_path / "goal.json", tmp_path / "kitchen.json"
    g.write_text(json.dumps(SALAD))
    k.write_text(json.dumps(SALAD_KITCHEN))
    return str(g), str(k)


def test_similar(overrides, capsys):
    assert (
        main(
            [
                "similar",
                "kale",
                "--source",
                "overrides",
                "--overrides",
                overrides,
                "--top",
                "2",
                "--json",
            ]
        )
        == 0
    )
    assert json.loads(capsys.readouterr().out) == {
        "label": "kale",
        "source": "overrides",
        "similar": [{"label": "lettuce", "score": 0.86}, {"label": "spinach", "score": 0.8}],
    }


def test_similar_bad_top(capsys):
    assert main(["similar", "kale", "--source", "overrides", "--top", "-1"]) == 1
    assert "--top" in capsys.readouterr().err


def test_expand_writes_foon(tmp_path, overrides, capsys):
    out = tmp_path / "exp.txt"
    assert (
        main(
            [
                "expand",
                str(EXAMPLES / "kale_salad.txt"),
                "-o",
                str(out),
                "--threshold",
                "0.85",
                "--source",
                "overrides",
                "--overrides",
                overrides,
            ]
        )
        == 0
    )
    assert "3 new" in capsys.readouterr().out
    with KnowledgeBase([out]) as kb:
        assert len(kb) == 6
        assert any(n.label == "lettuce" for u in kb.units() for n in u.inputs)


def test_expand_table_csv(tmp_path, overrides, capsys):
    csv_path = tmp_path / "t.csv"
    assert (
        main(
            [
                "expand",
                str(EXAMPLES / "kale_salad.txt"),
                "--table",
                "0.9",
                "0.75",
                "--source",
                "overrides",
                "--overrides",
                overrides,
                "--csv",
                str(csv_path),
            ]
        )
        == 0
    )
    text = capsys.readouterr().out
    assert "Level 3" in text
    assert len(csv_path.read_text().splitlines()) == 1 + 6


def test_expand_needs_output(capsys):
    assert main(["expand", "--source", "overrides"]) == 1
    assert "-o" in capsys.readouterr().err


def test_generalize_command(tmp_path, capsys):
    out = tmp_path / "gen.txt"
    assert main(["generalize", str(EXAMPLES), "-o", str(out), "--json"]) == 0
    stats = json.loads(capsys.readouterr().out)
    assert stats["uncategorised"] == []
    with KnowledgeBase([out]) as kb:
        assert "leafy vegetables" in {n.label for u in kb.units() for n in u.inputs}


def test_experiment_command(tmp_path, capsys):
    csv_path, png = tmp_path / "rows.csv", tmp_path / "s.png"
    assert (
        main(
            [
                "experiment",
                "random-search",
                "--trials",
                "2",
                "--goals",
                "3",
                "--source",
                "overrides",
                "--csv",
                str(csv_path),
                "--plot",
                str(png),
            ]
        )
        == 0
    )
    text = capsys.readouterr().out
    assert "average time over trials" in text and "successes out of 3 goals" in text
    assert len(csv_path.read_text().splitlines()) == 1 + 2 * 3 * 4
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_retrieve_substitute(salad_files, overrides, capsys):
    goal, kitchen = salad_files
    foon = ["--foon", str(EXAMPLES / "kale_salad.txt")]
    assert main(["retrieve", *foon, "--goal", goal, "--kitchen", kitchen]) == 2
    capsys.readouterr()
    assert (
        main(
            [
                "retrieve",
                *foon,
                "--goal",
                goal,
                "--kitchen",
                kitchen,
                "--substitute",
                "--threshold",
                "0.85",
                "--source",
                "overrides",
                "--overrides",
                overrides,
            ]
        )
        == 0
    )
    assert "used lettuce for kale (0.86)" in capsys.readouterr().out
    assert (
        main(
            [
                "retrieve",
                *foon,
                "--goal",
                goal,
                "--kitchen",
                kitchen,
                "--substitute",
                "--threshold",
                "0.9",
                "--source",
                "overrides",
                "--overrides",
                overrides,
            ]
        )
        == 2
    )


def test_retrieve_generalize(salad_files, capsys):
    goal, kitchen = salad_files
    assert (
        main(
            [
                "retrieve",
                "--foon",
                str(EXAMPLES / "kale_salad.txt"),
                "--goal",
                goal,
                "--kitchen",
                kitchen,
                "--generalize",
                "--json",
            ]
        )
        == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert out["found"] is True
    assert {"slot", "label", "how"} <= set(out["fills"][0])
    assert any(
        f["label"] == "lettuce" and f["slot"]["label"] == "leafy vegetables" for f in out["fills"]
    )


# -- the review of the commands as a new user runs them ---------------------------------


def _parsers():
    import argparse

    from foonlogic.cli import build_parser

    todo = [("", build_parser())]
    while todo:
        name, parser = todo.pop()
        yield name, parser
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                todo.extend((f"{name} {k}".strip(), v) for k, v in action.choices.items())


@pytest.mark.parametrize(
    "command", ["similar", "expand", "generalize", "experiment", "experiment random-search"]
)
def test_every_option_states_its_default(command):
    import argparse

    parser = dict(_parsers())[command]
    for action in parser._actions:
        if (
            isinstance(action, (argparse._HelpAction, argparse._SubParsersAction))
            or action.nargs == 0
            or action.required
            or action.help == argparse.SUPPRESS
        ):
            continue  # flags, --help, required options, subcommands,
            # hidden deprecated spellings
        assert "default" in (action.help or ""), (
            f"{command} {action.option_strings or action.dest}: help states no default"
        )


@pytest.fixture
def odd_salad(tmp_path):
    """A salad FOON with two labels no shipped category file knows, and a category file for each."""
    foon = tmp_path / "odd_salad.txt"
    foon.write_text(
        (EXAMPLES / "kale_salad.txt")
        .read_text()
        .replace("kale", "glimmerleaf")
        .replace("tomato", "sparkroot")
    )
    leaf, root = tmp_path / "leaf.pl", tmp_path / "root.pl"
    leaf.write_text("object_category('glimmerleaf', 'leafy vegetables').\n")
    root.write_text("object_category('sparkroot', 'root vegetables').\n")
    return foon, leaf, root


def test_generalize_categories_once_per_file(odd_salad, tmp_path, capsys):
    foon, leaf, root = odd_salad
    out = tmp_path / "gen.txt"
    # The FOON path after --categories FILE is a FOON path, not one more category file.
    assert main(["generalize", "--categories", str(leaf), str(foon), "-o", str(out), "--json"]) == 0
    stats = json.loads(capsys.readouterr().out)
    assert stats["uncategorised"] == ["sparkroot"]
    with KnowledgeBase([foon]) as kb:
        assert stats["levels"]["1"]["regular"] == kb.stats(1).to_json()  # not the examples
    assert (
        main(
            [
                "generalize",
                "--categories",
                str(leaf),
                "--categories",
                str(root),
                str(foon),
                "-o",
                str(out),
                "--json",
            ]
        )
        == 0
    )
    assert json.loads(capsys.readouterr().out)["uncategorised"] == []
    with KnowledgeBase([out]) as kb:
        labels = {n.label for u in kb.units() for n in u.inputs} | {
            i for u in kb.units() for n in u.inputs for i in n.ingredients
        }
    assert {"leafy vegetables", "root vegetables"} <= labels
    assert not {"glimmerleaf", "sparkroot"} & labels


def _cache_runs(tmp_path, overrides):
    salad = str(EXAMPLES / "kale_salad.txt")
    return {
        "expand": [
            "expand",
            salad,
            "-o",
            str(tmp_path / "exp.txt"),
            "--source",
            "overrides",
            "--overrides",
            overrides,
            "--json",
        ],
        "generalize": ["generalize", salad, "-o", str(tmp_path / "gen.txt"), "--json"],
        "experiment": [
            "experiment",
            "random-search",
            salad,
            "--trials",
            "1",
            "--goals",
            "1",
            "--compare",
            "REG",
            "--source",
            "overrides",
            "--json",
        ],
    }


@pytest.mark.parametrize("command", ["expand", "generalize", "experiment"])
def test_cache_options_on_positional_path_commands(
    command, tmp_path, overrides, monkeypatch, capsys
):
    from foonlogic.cli.common import CACHE_ENV, cache_file

    argv = _cache_runs(tmp_path, overrides)[command]
    paths = [EXAMPLES / "kale_salad.txt"]
    chosen, env = tmp_path / "chosen", tmp_path / "env"
    monkeypatch.setenv(CACHE_ENV, str(env))
    assert main(argv + ["--cache", str(chosen)]) == 0
    first = json.loads(capsys.readouterr().out)
    assert cache_file(chosen, paths).is_file() and not env.exists()
    assert main(argv + ["--no-cache"]) == 0
    assert not env.exists()
    second = json.loads(capsys.readouterr().out)
    if command != "experiment":  # its JSON is mostly timings
        first.pop("seconds", None), second.pop("seconds", None)
        assert second == first  # the same FOON either way
    assert main(argv) == 0  # the environment's folder by default
    assert cache_file(env, paths).is_file()


def test_improvised_steps_print_like_plain_retrieval(salad_files, overrides, tmp_path, capsys):
    import re

    goal, _ = salad_files
    kale_kitchen = tmp_path / "kale_kitchen.json"
    kale_kitchen.write_text(json.dumps(SALAD_KITCHEN).replace("lettuce", "kale"))
    foon = ["--foon", str(EXAMPLES / "kale_salad.txt")]
    plain = ["retrieve", *foon, "--goal", goal, "--kitchen", str(kale_kitchen)]
    assert main(plain) == 0
    expected = capsys.readouterr().out
    # Nothing to substitute: --substitute prints exactly what plain retrieval does.
    assert main(plain + ["--substitute", "--source", "overrides", "--overrides", overrides]) == 0
    assert capsys.readouterr().out == expected
    step = re.compile(r"^ +\d+\. \[(robot|human) +\d[\d.e+-]*%\] [^:]+: .+ -> .+$")
    steps = [line for line in expected.splitlines()[1:]]
    assert len(steps) == 3 and all(step.match(line) for line in steps)
    _, lettuce_kitchen = salad_files
    for option in (
        ["--substitute", "--threshold", "0.85", "--source", "overrides", "--overrides", overrides],
        ["--generalize"],
    ):
        assert main(["retrieve", *foon, "--goal", goal, "--kitchen", lettuce_kitchen, *option]) == 0
        lines = capsys.readouterr().out.splitlines()
        assert lines[0].startswith("task tree for salad")
        numbered = [line for line in lines if re.match(r"^ +\d+\. ", line)]
        assert len(numbered) == 3 and all(step.match(line) for line in numbered), lines
        assert not any("(robot, " in line for line in lines)


def test_expand_vocabulary_once_per_label(tmp_path, overrides, capsys):
    # the FOON path after --vocabulary is a path, not one more label
    out = tmp_path / "exp.txt"
    assert (
        main(
            [
                "expand",
                "--threshold",
                "0.79",
                "--source",
                "overrides",
                "--overrides",
                overrides,
                "--vocabulary",
                "spinach",
                str(EXAMPLES / "kale_salad.txt"),
                "-o",
                str(out),
            ]
        )
        == 0
    )
    capsys.readouterr()
    with KnowledgeBase([out]) as kb:
        labels = {n.label for u in kb.units() for n in u.inputs}
    assert {"kale", "spinach"} <= labels  # kale_salad.txt was read and expanded
    assert "orange" not in labels and "tea bag" not in labels  # not the other examples
