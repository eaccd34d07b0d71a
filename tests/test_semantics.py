"""The execution semantics (kb/execution/semantics.pl) through retrieval, the simulator and the CLI.

Fixtures are the FOONs of tests/fixtures/semantics/: the knife conflict
(orderable), one needing a restoring unit (washing the knife), one that is
impossible (the conflict is reported), water that never runs out, and two
bowls of one label.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from foonlogic import KnowledgeBase
from foonlogic.cli import main
from foonlogic.execution import Kitchen, SimulatedRobot, execute, plan_kitchen
from foonlogic.model import Node, Step
from foonlogic.objects_io import Unlimited, object_from_json, parse_objects
from foonlogic.retrieval import describe_missing, plan_text, retrieve, success_table, task_trees
from foonlogic.semantics import step_effects, unit_effects
from foonlogic.weights import load_profile

sys.path.insert(0, str(Path(__file__).resolve().parent))
from semantics_cases import (  # noqa: E402
    BATTER,
    BATTER_KITCHEN,
    BOWL,
    FIX,
    KNIFE_KITCHEN,
    NOODLE_KITCHEN,
    NOODLES,
    SALAD,
    SALAD_KITCHEN,
    SANDWICH,
    WATER,
    n,
)


def runs_through(tree, kitchen) -> bool:
    """Whether the simulator runs every step of ``tree`` (every attempt succeeds)."""
    report = execute(tree, plan_kitchen(tree, kitchen), robot=SimulatedRobot(0))
    return report.status == "done" and report.goal_made


def unit_of(kb, motion: str, output: Node) -> int:
    return next(u.id for u in kb.units() if u.motion == motion and output in u.outputs)


# -- the rules -----------------------------------------------------------------------


def test_effects_keep_change_and_add():
    e = step_effects(
        [
            (
                (n("tomato", "whole"), n("knife", "clean"), Node("cutting board")),
                (n("tomato", "sliced"), n("knife", "dirty"), Node("cutting board")),
            )
        ]
    )[0]
    assert e.keeps == (Node("cutting board"),)
    assert e.changes == (
        (n("tomato", "whole"), n("tomato", "sliced")),
        (n("knife", "clean"), n("knife", "dirty")),
    )
    assert e.adds == (n("tomato", "sliced"), n("knife", "dirty"))


def test_unit_effects_come_with_motion_and_rate(fix_kb):
    kb = fix_kb("restore")
    wash = unit_of(kb, "wash", n("knife", "clean"))
    (e,) = unit_effects(kb, [wash])
    assert (e.unit, e.motion, e.rate) == (wash, "wash", 1.0)
    assert e.changes == ((n("knife", "dirty"), n("knife", "clean")),)


# -- the simulator's kitchen ------------------------------------------------------------


def test_kitchen_two_bowls_are_two_objects():
    k = Kitchen([BOWL, BOWL, n("egg", "whole"), n("flour", "dry")])
    assert k.count(BOWL) == 2
    k.apply(Step(1, "crack", (n("egg", "whole"), BOWL), (n("bowl", "egg inside"),), 1.0))
    assert k.count(BOWL) == 1 and k.has(n("bowl", "egg inside"))
    added, removed = k.apply(
        Step(2, "pour", (n("flour", "dry"), BOWL), (n("bowl", "flour inside"),), 1.0)
    )
    assert removed == (BOWL,) and not k.has(BOWL)


def test_kitchen_unlimited_item_never_runs_out():
    k = Kitchen([Unlimited(WATER), n("pot", "empty")])
    fill = Step(
        1, "fill", (WATER, n("pot", "empty")), (n("water", "in pot"), n("pot", "full")), 1.0
    )
    added, removed = k.apply(fill)
    assert removed == (n("pot", "empty"),)
    assert k.has(WATER) and k.count(WATER) is None


def test_kitchen_refuses_a_step_whose_input_is_missing():
    with pytest.raises(ValueError, match="cannot start: not in the kitchen: knife"):
        Kitchen([n("tomato", "whole")]).apply(
            Step(
                1, "cut", (n("tomato", "whole"), n("knife", "clean")), (n("tomato", "sliced"),), 1.0
            )
        )


def test_unlimited_in_kitchen_files():
    (water, bowl) = parse_objects(
        '[{"label": "water", "states": ["in faucet"], '
        '"unlimited": true}, {"label": "bowl", "unlimited": false}]'
    )
    assert water == Unlimited(WATER) and bowl == Node("bowl")
    assert water.to_json()["unlimited"] is True
    with pytest.raises(ValueError, match='unlimited: expected true or false, not the string "yes"'):
        object_from_json({"label": "salt", "unlimited": "yes"})


# -- retrieval's post-pass ---------------------------------------------------------------


def test_knife_conflict_is_ordered(fix_kb):
    kb = fix_kb("knife")
    tree = retrieve(kb, SANDWICH, KNIFE_KITCHEN)
    assert tree.found and tree.order in ("as_found", "reordered")
    motions = [s.motion for s in tree.steps]
    assert motions.index("spread") < motions.index("cut")
    assert runs_through(tree, KNIFE_KITCHEN)


def test_restoring_unit_is_added_and_counted(fix_kb, tmp_path):
    kb = fix_kb("restore")
    profile = tmp_path / "washer.txt"
    profile.write_text("wash\t0.5\ncut\t0.9\nmix\t1.0\n")
    load_profile(kb, profile)
    before = retrieve(kb, SALAD, SALAD_KITCHEN, robot="washer", executable=False)
    tree = retrieve(kb, SALAD, SALAD_KITCHEN, robot="washer")
    wash = unit_of(kb, "wash", n("knife", "clean"))
    assert [s.motion for s in before.steps].count("wash") == 0
    assert tree.found and tree.order == "repaired" and tree.restoring_units == (wash,)
    assert [s.motion for s in tree.steps] == ["cut", "wash", "cut", "mix"]
    assert tree.success_probability == pytest.approx(before.success_probability * 0.5)
    assert runs_through(tree, SALAD_KITCHEN) and not runs_through(before, SALAD_KITCHEN)
    assert "units added to restore used-up objects" in plan_text(tree)
    # the M-human-steps rule covers the added unit: the wash is the worst step
    helped = retrieve(kb, SALAD, SALAD_KITCHEN, robot="washer", human_steps=1)
    assert [s.performer for s in helped.steps] == ["robot", "human", "robot", "robot"]
    assert helped.success_probability == pytest.approx(0.9 * 0.9)


@pytest.mark.parametrize(
    "wash, motions, order",
    [
        (0.2, ["cut", "tear", "mix"], ("as_found", "reordered")),  # 0.45 beats 0.81 * 0.2
        (0.9, ["cut", "wash", "cut", "mix"], ("repaired",)),  # 0.81 * 0.9 beats 0.45
    ],
)
def test_optimal_takes_the_best_tree_that_executes(fix_kb, tmp_path, wash, motions, order):
    """The most probable tree (two cuts, one knife) conflicts: optimal weighs its repair
    against the next tree (tearing the onion), which executes as it is."""
    kb = fix_kb("alternative")
    profile = tmp_path / f"wash{wash}.txt"
    profile.write_text(f"cut\t0.9\ntear\t0.5\nmix\t1.0\nwash\t{wash}\n")
    name = load_profile(kb, profile, name=f"wash{wash}")
    plain = retrieve(kb, SALAD, SALAD_KITCHEN, robot=name, executable=False)
    assert sorted(s.motion for s in plain.steps) == ["cut", "cut", "mix"]
    assert plain.success_probability == pytest.approx(0.81)
    tree = retrieve(kb, SALAD, SALAD_KITCHEN, robot=name)
    assert tree.found and tree.order in order
    assert sorted(s.motion for s in tree.steps) == sorted(motions)
    assert tree.success_probability == pytest.approx(max(0.45, 0.81 * wash))
    assert runs_through(tree, SALAD_KITCHEN)
    # without repairs the tearing tree is the best that executes
    unrepaired = retrieve(kb, SALAD, SALAD_KITCHEN, robot=name, repair=False)
    assert sorted(s.motion for s in unrepaired.steps) == ["cut", "mix", "tear"]
    assert unrepaired.success_probability == pytest.approx(0.45)
    # every tree, each made executable: the tearing tree and the repaired cuts
    trees = list(task_trees(kb, SALAD, SALAD_KITCHEN, robot=name))
    assert len(trees) == 2 and sum(t.order == "repaired" for t in trees) == 1
    assert all(runs_through(t, SALAD_KITCHEN) for t in trees)
    only = list(task_trees(kb, SALAD, SALAD_KITCHEN, robot=name, repair=False))
    assert [sorted(s.motion for s in t.steps) for t in only] == [["cut", "mix", "tear"]]
    assert len(list(task_trees(kb, SALAD, SALAD_KITCHEN, robot=name, executable=False))) == 2
    # every row of the success table is the best tree that executes for its human steps
    table = success_table(kb, SALAD, SALAD_KITCHEN, robot=name, max_human_steps=1)
    assert table[0].success_probability == pytest.approx(tree.success_probability)
    assert all(t.found and runs_through(t, SALAD_KITCHEN) for t in table)


def test_all_reports_the_conflict_when_no_tree_executes(fix_kb, tmp_path, capsys):
    kb = fix_kb("impossible")
    assert list(task_trees(kb, SALAD, SALAD_KITCHEN)) == []
    kitchen = _file(tmp_path, "k.json", SALAD_KITCHEN)
    status = main(
        [
            "retrieve",
            "--foon",
            str(FIX / "impossible.txt"),
            "--goal",
            json.dumps(SALAD.to_json()),
            "--kitchen",
            kitchen,
            "--method",
            "all",
        ]
    )
    out = capsys.readouterr().out
    assert status == 2 and "changes into knife [dirty]" in out


def test_no_repair_reports_the_conflict(fix_kb):
    tree = retrieve(fix_kb("restore"), SALAD, SALAD_KITCHEN, repair=False)
    assert not tree.found and tree.reason == "conflict"


def test_impossible_tree_is_reported_not_returned(fix_kb):
    kb = fix_kb("impossible")
    tree = retrieve(kb, SALAD, SALAD_KITCHEN)
    assert not tree.found and tree.reason == "conflict" and tree.steps == ()
    assert "needs knife [clean], which step 1" in tree.conflict
    assert "changes into knife [dirty]" in tree.conflict
    assert "does not execute as the kitchen changes" in describe_missing(tree)
    assert retrieve(kb, SALAD, SALAD_KITCHEN, executable=False).found


def test_unlimited_items(fix_kb):
    kb = fix_kb("unlimited")
    limited = retrieve(kb, NOODLES, [WATER, *NOODLE_KITCHEN])
    assert not limited.found and limited.reason == "conflict"
    for kitchen, extra in (
        ([Unlimited(WATER), *NOODLE_KITCHEN], {}),
        ([WATER, *NOODLE_KITCHEN], {"unlimited": ["water"]}),
    ):
        tree = retrieve(kb, NOODLES, kitchen, **extra)
        assert tree.found, tree
        report = execute(tree, plan_kitchen(tree, kitchen, **extra), robot=SimulatedRobot(0))
        assert report.status == "done"


def test_two_bowls(fix_kb):
    kb = fix_kb("bowls")
    one = retrieve(kb, BATTER, [BOWL, *BATTER_KITCHEN])
    assert not one.found and "needs bowl [empty]" in one.conflict
    two = retrieve(kb, BATTER, [BOWL, BOWL, *BATTER_KITCHEN])
    assert two.found and runs_through(two, [BOWL, BOWL, *BATTER_KITCHEN])


def test_large_kitchens_keep_their_flags(fix_kb):
    """Eight items or more travel once, by digest: counts and flags must survive."""
    kb = fix_kb("unlimited")
    pad = [n(f"spare {i}") for i in range(10)]
    assert retrieve(kb, NOODLES, [Unlimited(WATER), *NOODLE_KITCHEN, *pad]).found
    assert not retrieve(kb, NOODLES, [WATER, *NOODLE_KITCHEN, *pad]).found
    bowls = fix_kb("bowls")
    assert retrieve(bowls, BATTER, [BOWL, BOWL, *BATTER_KITCHEN, *pad]).found
    assert not retrieve(bowls, BATTER, [BOWL, *BATTER_KITCHEN, *pad]).found


def test_prepared_kitchens_keep_counts_and_flags(fix_kb):
    """A prepared kitchen gives the post-pass its items as given: two bowls, unlimited water."""
    kb = fix_kb("unlimited")
    with kb.kitchen([Unlimited(WATER), *NOODLE_KITCHEN]) as kitchen:
        tree = retrieve(kb, NOODLES, kitchen)
        assert tree.found, tree
        assert runs_through(tree, [Unlimited(WATER), *NOODLE_KITCHEN])
    with kb.kitchen([WATER, *NOODLE_KITCHEN]) as kitchen:
        assert retrieve(kb, NOODLES, kitchen).reason == "conflict"
        assert retrieve(kb, NOODLES, kitchen, unlimited=["water"]).found
    bowls = fix_kb("bowls")
    with bowls.kitchen([BOWL, BOWL, *BATTER_KITCHEN]) as kitchen:
        tree = retrieve(bowls, BATTER, kitchen)
        assert tree.found and runs_through(tree, [BOWL, BOWL, *BATTER_KITCHEN])
        assert [t.found for t in task_trees(bowls, BATTER, kitchen)] == [True]
    with bowls.kitchen([BOWL, *BATTER_KITCHEN]) as kitchen:
        assert retrieve(bowls, BATTER, kitchen).reason == "conflict"
        assert list(task_trees(bowls, BATTER, kitchen)) == []


# -- the command line -----------------------------------------------------------------------


def _file(tmp_path, name, objs) -> str:
    path = tmp_path / name
    path.write_text(json.dumps([o.to_json() for o in objs]))
    return str(path)


def test_cli_reports_the_conflict(tmp_path, capsys):
    kitchen = _file(tmp_path, "k.json", SALAD_KITCHEN)
    goal = json.dumps(SALAD.to_json())
    status = main(
        ["retrieve", "--foon", str(FIX / "impossible.txt"), "--goal", goal, "--kitchen", kitchen]
    )
    out = capsys.readouterr().out
    assert status == 2 and "step 2 (unit" in out and "changes into knife [dirty]" in out
    status = main(
        [
            "retrieve",
            "--foon",
            str(FIX / "impossible.txt"),
            "--goal",
            goal,
            "--kitchen",
            kitchen,
            "--search-order",
        ]
    )
    assert status == 0 and "3 step(s)" in capsys.readouterr().out


def test_cli_unlimited_label(tmp_path, capsys):
    kitchen = _file(tmp_path, "k.json", [WATER, *NOODLE_KITCHEN])
    args = [
        "retrieve",
        "--foon",
        str(FIX / "unlimited.txt"),
        "--goal",
        json.dumps(NOODLES.to_json()),
        "--kitchen",
        kitchen,
    ]
    assert main(args) == 2
    capsys.readouterr()
    assert main([*args, "--unlimited", "water"]) == 0
    assert "3 step(s)" in capsys.readouterr().out
    # schedule takes the option too (it used to accept it and plan without it)
    schedule = ["schedule", *args[1:], "--json"]
    assert main(schedule) == 2
    capsys.readouterr()
    assert main([*schedule, "--unlimited", "water"]) == 0
    assert len(json.loads(capsys.readouterr().out)["schedule"]["steps"]) == 3


def test_cli_execute_a_repaired_plan(tmp_path, capsys):
    kitchen = _file(tmp_path, "k.json", SALAD_KITCHEN)
    status = main(
        [
            "execute",
            "--foon",
            str(FIX / "restore.txt"),
            "--goal",
            json.dumps(SALAD.to_json()),
            "--kitchen",
            kitchen,
            "--human-rate",
            "1",
            "--seed",
            "1",
            "--log",
            str(tmp_path / "run.rrd"),
            "--headless",
            "--json",
        ]
    )
    out = capsys.readouterr().out
    assert status == 0, out
    report = json.loads(out)
    assert report["status"] == "done" and [s["motion"] for s in report["steps"]] == [
        "cut",
        "wash",
        "cut",
        "mix",
    ]


# -- the sample corpus ---------------------------------------------------------------------


def test_sample_corpus_trees_execute(sample_dir):
    """Every tree retrieve returns on the merged corpus runs without a stall.

    The kitchen holds all starting objects; the goals are all the objects some
    unit outputs (867; about 15 s), with every step succeeding.
    """
    from foonlogic.experiment import goal_pool, starting_pool

    kb = KnowledgeBase([sample_dir])
    try:
        kitchen, goals = starting_pool(kb), goal_pool(kb)
        ran = 0
        for goal in goals:
            tree = retrieve(kb, goal, kitchen, explain=False)
            if tree.found:
                ran += 1
                report = execute(tree, plan_kitchen(tree, kitchen), robot=SimulatedRobot(0))
                assert report.status == "done", (str(goal), report.reason)
            else:
                assert tree.reason in ("missing", "conflict")
        assert ran >= len(goals) // 4
    finally:
        kb.close()
