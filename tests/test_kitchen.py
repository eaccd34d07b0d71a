"""Kitchens as values (foonlogic.kitchen) and the explanation budget, on both bridges.

A kitchen prepared once (KnowledgeBase.kitchen) must give the same
answers as the plain list it was made from, for every goal and every
query function, and stay right when more FOON is loaded; an explanation
of a goal without a tree that runs out of its budget must still come
back as a tree-less answer with a note, never as an error.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from foonlogic.cli import main
from foonlogic.execution import plan_kitchen
from foonlogic.kb import EXAMPLES, KnowledgeBase
from foonlogic.kitchen import Kitchen
from foonlogic.model import Node, State
from foonlogic.objects_io import CourseObject, read_objects
from foonlogic.retrieval import missing_items, plan_text, retrieve, success_table, task_trees
from foonlogic.weights import load_profile

ROOT = Path(__file__).resolve().parents[1]
WEIGHTED = EXAMPLES / "weighted"


@pytest.fixture(scope="module")
def examples_kb():
    kb = KnowledgeBase([EXAMPLES])
    load_profile(kb, "nao")
    yield kb
    kb.close()


def _starting_and_goals(kb: KnowledgeBase) -> tuple[list[Node], list[Node]]:
    units = kb.units(3)
    outs = {n for u in units for n in u.outputs}
    ins = {n for u in units for n in u.inputs}
    return sorted(ins - outs, key=str), sorted(outs, key=str)


def _answer(tree):
    return (
        tree.found,
        tree.units,
        round(tree.success_probability, 12),
        tree.human_steps,
        tree.reason,
        tree.missing_alternatives,
    )


def test_prepared_kitchen_same_answers_as_list(examples_kb):
    start, goals = _starting_and_goals(examples_kb)
    # a kitchen that makes some goals and lacks what others need, as
    # course-form items and nodes mixed, with items of no FOON object
    items = [
        CourseObject(
            n.label,
            tuple(s.label for s in n.states if s.relative is None),
            n.ingredients,
            next((s.relative for s in n.states if s.relative), None),
        )
        if i % 2
        else n
        for i, n in enumerate(start[: len(start) * 2 // 3])
    ]
    items += [Node("zester", (State("clean"),)), CourseObject("colander", ("dry",))]
    kitchen = examples_kb.kitchen(items, robot="nao")
    assert len(kitchen) == len(items) and list(kitchen) == items
    assert Node("zester", (State("clean"),)) in kitchen.unmatched
    assert CourseObject("colander", ("dry",)) in kitchen.unmatched
    assert not any(isinstance(i, Node) and i in start and i in kitchen.unmatched for i in items)
    found = 0
    for goal in goals:
        for kwargs in ({}, {"method": "greedy"}, {"human_steps": 1}, {"robot": "nao"}):
            a = retrieve(examples_kb, goal, items, **kwargs)
            b = retrieve(examples_kb, goal, kitchen, **kwargs)
            assert _answer(a) == _answer(b), (goal, kwargs)
            found += a.found
    assert found > 0 and found < 4 * len(goals)  # both kinds of answer were compared
    goal = next(g for g in goals if retrieve(examples_kb, g, items).found)
    assert [t.units for t in task_trees(examples_kb, goal, items)] == [
        t.units for t in task_trees(examples_kb, goal, kitchen)
    ]
    assert [
        t.success_probability for t in success_table(examples_kb, goal, items, robot="nao")
    ] == [t.success_probability for t in success_table(examples_kb, goal, kitchen, robot="nao")]
    lacking = next(g for g in goals if not retrieve(examples_kb, g, items).found)
    assert missing_items(examples_kb, lacking, items) == missing_items(
        examples_kb, lacking, kitchen
    )
    kitchen.close()


def test_prepared_kitchen_in_execution(examples_kb):
    start, goals = _starting_and_goals(examples_kb)
    kitchen = examples_kb.kitchen(start)
    goal = next(g for g in goals if retrieve(examples_kb, g, kitchen).found)
    tree = retrieve(examples_kb, goal, kitchen)
    assert plan_kitchen(tree, kitchen) == plan_kitchen(tree, start)
    assert set(plan_kitchen(tree, kitchen)) <= set(start)


def test_kitchen_follows_loads_and_close(fresh_kb):
    fresh_kb.load(WEIGHTED / "mashed_potato_fig7_3.txt")
    items = read_objects(WEIGHTED / "mashed_potato_kitchen.json")
    tea_items = read_objects(WEIGHTED / "tea_kitchen.json")
    kitchen = fresh_kb.kitchen(items + tea_items)
    before = set(map(str, kitchen.unmatched))
    assert {str(i) for i in tea_items} & before  # the tea FOON is not loaded yet
    fresh_kb.load(WEIGHTED / "tea_fig7_1.txt")
    after = set(map(str, kitchen.unmatched))
    assert after < before  # matched again after the load
    goal = next(n for u in fresh_kb.units() for n in u.outputs if n.label == "tea")
    assert _answer(retrieve(fresh_kb, goal, kitchen)) == _answer(
        retrieve(fresh_kb, goal, items + tea_items)
    )
    kitchen.close()
    kitchen.close()  # twice is fine
    with pytest.raises(ValueError):
        _ = kitchen.unmatched
    # a closed kitchen is still a list of items
    assert _answer(retrieve(fresh_kb, goal, kitchen)) == _answer(
        retrieve(fresh_kb, goal, items + tea_items)
    )


def test_kitchen_of_another_kb_is_a_list(examples_kb):
    start, goals = _starting_and_goals(examples_kb)
    with KnowledgeBase([EXAMPLES]) as other:
        kitchen = other.kitchen(start)
        assert not kitchen.belongs_to(examples_kb) and kitchen.belongs_to(other)
        for goal in goals[:10]:
            assert _answer(retrieve(examples_kb, goal, kitchen)) == _answer(
                retrieve(examples_kb, goal, start)
            )


def test_kitchen_bad_input(examples_kb):
    with pytest.raises(ValueError):
        examples_kb.kitchen([], level=4)
    with pytest.raises(TypeError):
        examples_kb.kitchen([3.5])
    assert isinstance(examples_kb.kitchen([]), Kitchen)


# -- the explanation budget ---------------------------------------------------------


@pytest.fixture(scope="module")
def synthetic_kb(tmp_path_factory):
    out = tmp_path_factory.mktemp("syn") / "syn.txt"
    subprocess.run(
        [
            sys.executable,
            str(ROOT / "benchmarks" / "gen_synthetic.py"),
            "--units",
            "800",
            "--seed",
            "3",
            "--dialect",
            "label",
            "--pantry",
            "300",
            "--vocabulary",
            str(EXAMPLES),
            "-o",
            str(out),
        ],
        check=True,
        capture_output=True,
        timeout=120,
    )
    kb = KnowledgeBase([out])
    yield kb
    kb.close()


def _no_tree_goal(kb, kitchen):
    _, goals = _starting_and_goals(kb)
    return next(g for g in goals if not retrieve(kb, g, kitchen, explain=False, timeout=None).found)


def test_explanation_cut_off_gives_a_note(synthetic_kb):
    start, _ = _starting_and_goals(synthetic_kb)
    kitchen = start[: len(start) // 3]
    goal = _no_tree_goal(synthetic_kb, kitchen)
    fresh = list(reversed(kitchen))  # a kitchen not seen yet: nothing is prepared
    cut = retrieve(synthetic_kb, goal, fresh, explain_timeout=1e-4)
    assert not cut.found and cut.reason == "missing"
    assert "cut off" in cut.note
    full = retrieve(synthetic_kb, goal, fresh, explain_timeout=None, timeout=None)
    assert not full.found and full.note == "" and full.missing_alternatives
    # what the kitchen lacks, added, makes a tree
    made = retrieve(synthetic_kb, goal, fresh + list(full.missing_alternatives[0]), timeout=None)
    assert made.found
    # JSON and text carry the note
    assert cut.to_json()["note"] == cut.note
    assert cut.note in plan_text(cut) and "note" not in full.to_json()


def test_explanations_of_a_prepared_kitchen(synthetic_kb):
    start, goals = _starting_and_goals(synthetic_kb)
    items = start[: len(start) // 3]
    kitchen = synthetic_kb.kitchen(items)
    lacking = [
        g
        for g in goals
        if not retrieve(synthetic_kb, g, kitchen, explain=False, timeout=None).found
    ]
    assert len(lacking) > 5
    for goal in lacking[:15]:
        a = retrieve(synthetic_kb, goal, kitchen, explain_timeout=None, timeout=None)
        assert not a.found and a.reason in ("missing", "human_steps") and a.note == ""
        if a.missing_alternatives:
            assert retrieve(
                synthetic_kb, goal, items + list(a.missing_alternatives[0]), timeout=None
            ).found


def test_explain_timeout_checked(examples_kb):
    with pytest.raises(ValueError):
        retrieve(examples_kb, Node("tea"), [], explain_timeout=0)
    with pytest.raises(ValueError):
        retrieve(examples_kb, Node("tea"), [], explain_timeout="soon")


def test_cli_goal_list_one_process(tmp_path, capsys):
    kb = KnowledgeBase([EXAMPLES])
    start, goals = _starting_and_goals(kb)
    kb.close()
    import json

    (tmp_path / "goals.json").write_text(json.dumps([g.to_json() for g in goals]))
    (tmp_path / "kitchen.json").write_text(json.dumps([n.to_json() for n in start]))
    code = main(
        [
            "retrieve",
            "--foon",
            str(EXAMPLES),
            "--goal",
            str(tmp_path / "goals.json"),
            "--kitchen",
            str(tmp_path / "kitchen.json"),
            "--json",
            "--no-cache",
        ]
    )
    out = json.loads(capsys.readouterr().out)["goals"]  # a goal list: one object, its goals
    assert len(out) == len(goals) and code in (0, 2)
    assert any(t["found"] for t in out)


def test_prepared_kitchen_survives_plain_kitchens(examples_kb):
    # plain kitchens of 8 items or more travel to Prolog once and are kept
    # under names of their own (the last 16): prepared kitchens are not
    # among them, however many of either there are
    start, goals = _starting_and_goals(examples_kb)
    goal = next(g for g in goals if retrieve(examples_kb, g, start).found)
    expected = _answer(retrieve(examples_kb, goal, start))
    kitchens = [examples_kb.kitchen(start) for _ in range(30)]
    for i in range(60):
        retrieve(examples_kb, goal, start[i % 3 :] + [Node(f"thing {i}")] * 8)
    assert all(_answer(retrieve(examples_kb, goal, k)) == expected for k in kitchens)
    for k in kitchens:
        k.close()
