"""FOON -> PDDL (foonlogic.pddl, ``foonlogic pddl``) and planners as a method (foonlogic.planning).

The files are parsed with an independent PDDL parser (the ``pddl``
package); the planners' plans are validated by unified-planning inside
:func:`foonlogic.planning.solve_task` and run in the simulator here.
"""

from __future__ import annotations

import json
import math
import sys
import warnings
from pathlib import Path

import pytest

from foonlogic import KnowledgeBase
from foonlogic.cli import main
from foonlogic.execution import SimulatedRobot, execute, plan_kitchen
from foonlogic.objects_io import Unlimited
from foonlogic.pddl import COST_SCALE, pddl_task, write_pddl
from foonlogic.planning import PlannerError, solve_task
from foonlogic.retrieval import plan_text, retrieve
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

pddl = pytest.importorskip("pddl")

PLANNERS = ("fast-downward", "pyperplan")


@pytest.fixture(autouse=True)
def _quiet_pyperplan():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        yield


def parse(task, tmp_path):
    """The task's files, parsed by the ``pddl`` package."""
    paths = write_pddl(task, tmp_path)
    domain = pddl.parse_domain(paths[0])
    problem = pddl.parse_problem(paths[1]) if len(paths) > 1 else None
    return domain, problem


# -- the files ----------------------------------------------------------------------


def test_files_parse_with_an_independent_parser(fix_kb, tmp_path):
    kb = fix_kb("knife")
    domain, problem = parse(pddl_task(kb, SANDWICH, KNIFE_KITCHEN), tmp_path)
    assert {a.name for a in domain.actions} == {
        "u1-cut",
        "u2-spread",
        "u3-assemble",
        "reach-goal-1",
    }
    req = {str(r) for r in domain.requirements}
    assert {":strips", ":typing", ":action-costs"} <= req
    assert {o.name for o in problem.objects} == {"tomato", "knife", "butter", "bread", "plate"}


def test_changed_input_moves_to_its_output_form(fix_kb):
    task = pddl_task(fix_kb("knife"), SANDWICH, KNIFE_KITCHEN)
    forms = {text: name for name, text in task.forms.items()}
    cut = task.domain.split("(:action u1-cut")[1].split("(:action")[0]
    assert f"(not (in-form ?x2 {forms['knife [clean]']}))" in cut
    assert f"(in-form ?x2 {forms['knife [dirty]']})" in cut
    spread = task.domain.split("(:action u2-spread")[1].split("(:action")[0]
    assert forms["knife [clean]"] in spread and forms["knife [dirty]"] not in spread


def test_distinct_things_for_two_bowls(fix_kb, tmp_path):
    _, problem = parse(pddl_task(fix_kb("bowls"), BATTER, [BOWL, BOWL, *BATTER_KITCHEN]), tmp_path)
    bowls = sorted(o.name for o in problem.objects if o.name.startswith("bowl"))
    assert bowls == ["bowl", "bowl-2"]


def test_costs_are_scaled_minus_log_rates(fix_kb, tmp_path):
    kb = fix_kb("restore")
    profile = tmp_path / "p.txt"
    profile.write_text("wash\t0.5\ncut\t0.9\nmix\t1.0\n")
    load_profile(kb, profile)
    task = pddl_task(kb, SALAD, SALAD_KITCHEN, robot="p")
    wash = next(name for name, u in task.actions.items() if name.endswith("wash"))
    block = task.domain.split(f"(:action {wash}")[1].split("(:action")[0]
    assert f"(increase (total-cost) {round(-math.log(0.5) * COST_SCALE)})" in block


def test_only_relevant_units_unless_asked(fix_kb, tmp_path):
    kb = fix_kb("knife")
    goal = n("tomato", "sliced")
    some = pddl_task(kb, goal, KNIFE_KITCHEN)
    every = pddl_task(kb, goal, KNIFE_KITCHEN, relevant_only=False)
    assert set(some.actions) == {"u1-cut"} and len(every.actions) == 3


def test_units_that_cannot_start_are_left_out(fix_kb):
    kb = fix_kb("knife")
    goal = n("tomato", "sliced")
    no_tomato = [x for x in KNIFE_KITCHEN if x.label != "tomato"]
    assert pddl_task(kb, goal, no_tomato).actions == {}
    assert pddl_task(kb, goal, no_tomato, relevant_only=False).actions != {}
    assert set(pddl_task(kb, goal, KNIFE_KITCHEN).actions) == {"u1-cut"}


def test_whole_foon_domain_of_the_sample_corpus(sample_dir, tmp_path):
    kb = KnowledgeBase([sample_dir])
    try:
        task = pddl_task(kb)
        domain, problem = parse(task, tmp_path)
        assert problem is None
        assert len(task.actions) == len(kb)
        assert len(domain.actions) == len(kb)
    finally:
        kb.close()


def test_unlimited_input_stays(fix_kb):
    task = pddl_task(fix_kb("unlimited"), NOODLES, [Unlimited(WATER), *NOODLE_KITCHEN])
    forms = {text: name for name, text in task.forms.items()}
    assert f"(not (in-form ?x1 {forms['water [in faucet]']}))" not in task.domain


# -- the command ----------------------------------------------------------------------


def test_cli_writes_both_files(tmp_path, capsys):
    kitchen = tmp_path / "k.json"
    kitchen.write_text(json.dumps([o.to_json() for o in KNIFE_KITCHEN]))
    out = tmp_path / "out"
    status = main(
        [
            "pddl",
            "--foon",
            str(FIX / "knife.txt"),
            "--goal",
            json.dumps(SANDWICH.to_json()),
            "--kitchen",
            str(kitchen),
            "-o",
            str(out),
        ]
    )
    assert status == 0 and "3 action(s)" in capsys.readouterr().out
    assert pddl.parse_domain(out / "domain.pddl") and pddl.parse_problem(out / "problem.pddl")
    assert main(["pddl", "--foon", str(FIX / "knife.txt"), "-o", str(tmp_path / "dom")]) == 0
    assert (tmp_path / "dom" / "domain.pddl").exists()
    assert not (tmp_path / "dom" / "problem.pddl").exists()


def test_cli_errors(tmp_path, capsys):
    assert (
        main(["pddl", "--foon", str(FIX / "knife.txt"), "--goal", "sandwich", "-o", str(tmp_path)])
        == 1
    )
    assert "--goal and --kitchen go together" in capsys.readouterr().err
    afile = tmp_path / "file"
    afile.write_text("x")
    assert main(["pddl", "--foon", str(FIX / "knife.txt"), "-o", str(afile)]) == 1
    assert "not a folder" in capsys.readouterr().err
    assert afile.read_text() == "x"


# -- planners ----------------------------------------------------------------------------


@pytest.mark.parametrize("planner", PLANNERS)
def test_planner_plans_execute(fix_kb, planner):
    cases = [
        ("knife", SANDWICH, KNIFE_KITCHEN),
        ("restore", SALAD, SALAD_KITCHEN),
        ("unlimited", NOODLES, [Unlimited(WATER), *NOODLE_KITCHEN]),
        ("bowls", BATTER, [BOWL, BOWL, *BATTER_KITCHEN]),
    ]
    for name, goal, kitchen in cases:
        tree = retrieve(fix_kb(name), goal, kitchen, method="planner", planner=planner)
        assert tree.found and tree.method == "planner" and tree.planner == planner, name
        assert tree.to_json()["planner"] == planner
        report = execute(tree, plan_kitchen(tree, kitchen), robot=SimulatedRobot(0))
        assert report.status == "done" and report.goal_made, (name, report.reason)
    salad = retrieve(fix_kb("restore"), SALAD, SALAD_KITCHEN, method="planner", planner=planner)
    assert [s.motion for s in salad.steps].count("wash") == 1
    assert f"planner {planner}" in plan_text(salad)


@pytest.mark.parametrize("planner", PLANNERS)
def test_planner_reports_no_plan(fix_kb, planner):
    tree = retrieve(fix_kb("impossible"), SALAD, SALAD_KITCHEN, method="planner", planner=planner)
    assert not tree.found and tree.reason == "no_plan" and tree.planner == planner
    one_bowl = retrieve(
        fix_kb("bowls"), BATTER, [BOWL, *BATTER_KITCHEN], method="planner", planner=planner
    )
    assert not one_bowl.found


def test_fast_downward_finds_the_most_probable_plan(fix_kb, tmp_path):
    kb = fix_kb("restore")
    profile = tmp_path / "p.txt"
    profile.write_text("wash\t0.5\ncut\t0.9\nmix\t0.8\n")
    load_profile(kb, profile)
    best = retrieve(kb, SALAD, SALAD_KITCHEN, robot="p")
    fd = retrieve(kb, SALAD, SALAD_KITCHEN, robot="p", method="planner")
    assert fd.success_probability == pytest.approx(best.success_probability)
    assert fd.success_probability == pytest.approx(0.9 * 0.5 * 0.9 * 0.8)


@pytest.mark.parametrize("wash", [0.2, 0.9])
def test_fast_downward_agrees_with_optimal_under_the_semantics(fix_kb, tmp_path, wash):
    """The most probable tree conflicts (one knife, two cuts): optimal, counting only trees
    that execute, and Fast Downward, optimal on the costs, find plans of one probability."""
    kb = fix_kb("alternative")
    profile = tmp_path / f"w{wash}.txt"
    profile.write_text(f"cut\t0.9\ntear\t0.5\nmix\t1.0\nwash\t{wash}\n")
    name = load_profile(kb, profile, name=f"fdw{wash}")
    best = retrieve(kb, SALAD, SALAD_KITCHEN, robot=name)
    fd = retrieve(kb, SALAD, SALAD_KITCHEN, robot=name, method="planner")
    assert best.found and fd.found
    assert fd.success_probability == pytest.approx(best.success_probability)
    assert best.success_probability == pytest.approx(max(0.45, 0.81 * wash))


def test_planner_human_steps(fix_kb, tmp_path):
    kb = fix_kb("restore")
    profile = tmp_path / "h.txt"
    profile.write_text("wash\t0.5\ncut\t0.9\nmix\t0.8\n")
    load_profile(kb, profile)
    tree = retrieve(kb, SALAD, SALAD_KITCHEN, robot="h", method="planner", human_steps=1)
    assert tree.human_steps == 1
    assert [s.performer for s in tree.steps if s.motion == "wash"] == ["human"]
    assert tree.success_probability == pytest.approx(0.9 * 0.9 * 0.8)
    too_many = retrieve(kb, SALAD, SALAD_KITCHEN, method="planner", human_steps=4)
    assert not too_many.found and too_many.reason == "human_steps"


def test_unknown_planner(fix_kb):
    task = pddl_task(fix_kb("knife"), SANDWICH, KNIFE_KITCHEN)
    with pytest.raises(PlannerError, match="unknown planner"):
        solve_task(task, "ff")


def test_cli_retrieve_and_execute_with_a_planner(tmp_path, capsys):
    kitchen = tmp_path / "k.json"
    kitchen.write_text(json.dumps([o.to_json() for o in SALAD_KITCHEN]))
    args = [
        "--foon",
        str(FIX / "restore.txt"),
        "--goal",
        json.dumps(SALAD.to_json()),
        "--kitchen",
        str(kitchen),
        "--method",
        "planner",
        "--planner",
        "pyperplan",
    ]
    assert main(["retrieve", *args, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["planner"] == "pyperplan"
    assert (
        main(
            [
                "execute",
                *args,
                "--seed",
                "1",
                "--log",
                str(tmp_path / "run.rrd"),
                "--headless",
                "--json",
            ]
        )
        == 0
    )
    assert json.loads(capsys.readouterr().out)["status"] == "done"


def test_pyperplan_is_bounded_in_time(fix_kb):
    """pyperplan has no limits of its own: it runs in a child process that is stopped."""
    task = pddl_task(fix_kb("knife"), SANDWICH, KNIFE_KITCHEN)
    units, status = solve_task(task, "pyperplan", timeout=0.0)
    assert units is None and status == "TIMEOUT"
    units, status = solve_task(task, "pyperplan", timeout=60)
    assert units is not None and len(units) == 3


def test_pyperplan_child_serves_tasks_until_stopped(fix_kb):
    """One pyperplan child solves task after task; one that runs out of time is replaced."""
    from foonlogic import planning

    task = pddl_task(fix_kb("knife"), SANDWICH, KNIFE_KITCHEN)
    assert solve_task(task, "pyperplan", timeout=60)[0] is not None
    first = planning._PYPERPLAN[0].process
    units, status = solve_task(task, "pyperplan", timeout=60)
    assert units is not None and len(units) == 3
    assert planning._PYPERPLAN[0].process is first and first.is_alive()
    assert solve_task(task, "pyperplan", timeout=0.0) == (None, "TIMEOUT")
    assert not first.is_alive() and not planning._PYPERPLAN
    units, status = solve_task(task, "pyperplan", timeout=60)
    assert units is not None and planning._PYPERPLAN[0].process is not first
