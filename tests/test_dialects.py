"""What FOON files look like in the wild loads, round-trips and can be
queried from Python: both dialects, CRLF line ends, comments, weighted
motion lines, ``<start,end>`` times, several states, related objects,
ingredients, quoted labels, the ``*`` motion marker, ``!`` goal markers and
recipe categories."""

from __future__ import annotations

import json
import os
import subprocess
from collections import Counter
from pathlib import Path

import pytest

from foonlogic import KnowledgeBase, Node, State
from foonlogic.cli import main

ROOT = Path(__file__).resolve().parents[1]

ID_DIALECT = """# Source:\thttps://example.org/a.mp4
//
O1\tonion\t1
S1\twhole
O2\tknife\t0
S2\tclean
M1\tchop\t0:01\t0:09
O1\tonion\t0
S3\tchopped
S4\ton\t[cutting board]
//
"""
LABEL_DIALECT = """O\tonion
S\twhole
O\tknife
S\tclean
M\tchop
O\tonion
S\tchopped
S\ton\t[cutting board]
//
"""


def _keys(kb: KnowledgeBase, level: int) -> Counter:
    def node(n: Node):
        return n.key(level)

    return Counter(
        (
            u.motion,
            frozenset(Counter(map(node, u.inputs)).items()),
            frozenset(Counter(map(node, u.outputs)).items()),
        )
        for u in kb.units(level)
    )


def _round_trip(kb: KnowledgeBase, tmp_path: Path) -> KnowledgeBase:
    out = tmp_path / "round_trip.txt"
    kb.write(out)
    return KnowledgeBase([out])


def test_dialects_are_one_unit(fresh_kb, tmp_path):
    (tmp_path / "id.txt").write_text(ID_DIALECT)
    (tmp_path / "label.txt").write_text(LABEL_DIALECT)
    assert fresh_kb.load(tmp_path / "id.txt") == 1
    assert fresh_kb.load(tmp_path / "label.txt") == 0  # same unit: identity is by label
    [unit] = fresh_kb.units(3)
    assert unit.motion == "chop"
    assert unit.outputs == (Node("onion", (State("chopped"), State("on", "cutting board"))),)
    assert unit.time == ("0:01", "0:09")
    assert [Path(s).name for s in unit.sources] == ["id.txt", "label.txt"]
    assert [u.active for u in unit.objects] == [1, 0, 0]


def test_crlf_and_comments(fresh_kb, tmp_path):
    text = "# a recipe\n\n" + ID_DIALECT.replace("//\nO1", "//\n# step 1\n   \nO1")
    (tmp_path / "crlf.txt").write_bytes(text.replace("\n", " \t\r\n").encode())
    (tmp_path / "lf.txt").write_text(ID_DIALECT)
    crlf = KnowledgeBase([tmp_path / "crlf.txt"])
    lf = KnowledgeBase([tmp_path / "lf.txt"])
    try:
        assert [u.motion for u in crlf.units()] == ["chop"]
        for level in (1, 2, 3):
            assert _keys(crlf, level) == _keys(lf, level)
        assert crlf.sources()[0]["urls"] == ["https://example.org/a.mp4"]
    finally:
        crlf.close()
        lf.close()


@pytest.fixture
def extras_kb(fixtures_dir):
    with KnowledgeBase([fixtures_dir / "extras.txt"]) as kb:
        yield kb


def test_weighted_motion_line(extras_kb):
    rinse = next(u for u in extras_kb.units() if u.motion == "rinse")
    assert (rinse.performer, rinse.success_rate, rinse.time) == ("robot", 0.85, ("0:21", "0:25"))


def test_angle_bracket_times(extras_kb):
    by_motion = {u.motion: u for u in extras_kb.units()}
    assert by_motion["stir"].time == ("0:05", "0:20")
    assert by_motion["pour"].time == ("Assumed", "Assumed")
    assert (by_motion["pour"].performer, by_motion["pour"].success_rate) == ("human", 1.0)


def test_star_marker(extras_kb):
    starred = [u.motion for u in extras_kb.units() if u.starred]
    assert starred == ["stir"]  # 'stir*' in the file; the label loses the star
    assert "stir*" not in {u.motion for u in extras_kb.units()}


def test_goal_markers_and_recipe_categories(extras_kb):
    goals = [
        (u.motion, o.node.label, o.recipe_category)
        for u in extras_kb.units()
        for o in u.objects
        if o.goal
    ]
    assert goals == [("stir", "tea cup", 3), ("pour", "tea cup", None)]


def test_states_related_objects_ingredients(extras_kb):
    stir = next(u for u in extras_kb.units() if u.motion == "stir")
    cup, spoon = stir.inputs
    assert cup == Node("tea cup", (State("contains"), State("unsweetened")), ("sugar", "tea"))
    assert spoon.states == (State("clean"), State("in", "drawer"))
    # ingredients tell level 3 from level 2
    assert cup.key(2) == ("tea cup", (State("contains"), State("unsweetened")))


def test_extras_round_trip(extras_kb, tmp_path):
    back = _round_trip(extras_kb, tmp_path)
    try:

        def essence(kb):
            return [
                (
                    u.motion,
                    u.inputs,
                    u.outputs,
                    u.starred,
                    u.time,
                    u.performer,
                    u.success_rate,
                    [(o.role, o.active, o.goal, o.recipe_category) for o in u.objects],
                )
                for u in kb.units()
            ]

        assert essence(back) == essence(extras_kb)
    finally:
        back.close()


QUOTED = [
    'bowl\'s "best" ).',
    'it\'s "cup"',
    "X",
    "_y",
    "a\\b",
    "Onion",
    "crème fraîche",
    "mix'n'match",
    "foo), halt, (bar",
]


def test_quoted_labels_load_and_query(fresh_kb, fixtures_dir, tmp_path):
    fresh_kb.load(fixtures_dir / "quoted.txt")
    hostile = tmp_path / "hostile.txt"
    hostile.write_text(
        "O\tfoo), halt, (bar\nS\t'quoted'\nM\tcut\nO\tfoo), halt, (bar\nS\tcut\n//\n"
    )
    fresh_kb.load(hostile)
    labels = {n.label for n in fresh_kb.objects(1)}
    assert {'bowl\'s "best" ).', "Onion", "crème fraîche", "foo), halt, (bar"} <= labels
    [unit] = [u for u in fresh_kb.units() if u.motion == "mix'n'match"]
    assert unit.inputs[0] == Node('bowl\'s "best" ).', (State("in", 'it\'s "cup"'),))
    assert unit.inputs[1].ingredients == ("X", "_y", "a\\b")
    objects3 = fresh_kb.objects(3)
    assert Node("foo), halt, (bar", (State("'quoted'"),)) in objects3


def test_quoted_labels_round_trip(fresh_kb, fixtures_dir, tmp_path):
    fresh_kb.load(fixtures_dir / "quoted.txt")
    back = _round_trip(fresh_kb, tmp_path)
    try:
        for level in (1, 2, 3):
            assert _keys(back, level) == _keys(fresh_kb, level)
        assert back.objects(3) == fresh_kb.objects(3)
    finally:
        back.close()


def test_quoted_labels_in_json(fresh_kb, fixtures_dir, tmp_path):
    fresh_kb.load(fixtures_dir / "quoted.txt")
    out = tmp_path / "units.json"
    fresh_kb.write_json(out)
    data = json.loads(out.read_text(encoding="utf-8"))
    assert (data["format"], data["version"]) == ("foonlogic-units", 1)
    [unit] = data["units"]
    assert unit["inputs"][0]["label"] == 'bowl\'s "best" ).'
    assert unit["inputs"][0]["states"] == [{"label": "in", "relative": 'it\'s "cup"'}]
    assert unit["motion"] == "mix'n'match"


def test_quoted_label_from_swipl(fixtures_dir):
    # swipl users query with constant goal text; the label comes as a value
    goal = (
        "getenv('FOON_LABEL', L), atom_string(A, L), "
        "aggregate_all(count, unit_object(_, _, _, A, _, _), N), "
        "format('~w~n', [N])"
    )
    env = dict(os.environ, FOON_LABEL='bowl\'s "best" ).')
    run = subprocess.run(
        [
            str(ROOT / ".venv" / "bin" / "foonlogic"),
            "prolog",
            str(fixtures_dir / "quoted.txt"),
            "--",
            "-q",
            "-g",
            goal,
            "-t",
            "halt",
        ],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip().splitlines()[-1] == "2"


def test_label_dialect_fixture_round_trips_through_cli(fixtures_dir, tmp_path, capsys):
    out = tmp_path / "merged.txt"
    assert (
        main(
            [
                "merge",
                str(fixtures_dir / "label_dialect.txt"),
                str(fixtures_dir / "orange_juice.txt"),
                "-o",
                str(out),
            ]
        )
        == 0
    )
    capsys.readouterr()
    text = out.read_text(encoding="utf-8")
    assert sum(line.startswith("M") for line in text.splitlines()) == 5  # 2 + 3 units
    with (
        KnowledgeBase([fixtures_dir / "label_dialect.txt", fixtures_dir / "orange_juice.txt"]) as a,
        KnowledgeBase([out]) as b,
    ):
        for level in (1, 2, 3):
            assert _keys(a, level) == _keys(b, level)
