"""Teams of performers (``foonlogic.team``, ``kb/execution/team.pl``, ``--team``, ``--robot``s).

The team optimum is checked against an independent enumeration: every
task tree of a small random FOON by brute force over subsets of its
units, and every assignment of its units to the performers that meets
the limits.
"""

from __future__ import annotations

import itertools
import json
import math
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from foonlogic import KnowledgeBase
from foonlogic.cli import main
from foonlogic.errors import FoonSyntaxError
from foonlogic.kb import EXAMPLES
from foonlogic.model import Node, State
from foonlogic.objects_io import read_goals, read_objects
from foonlogic.recordings import read_recording
from foonlogic.retrieval import retrieve, task_trees
from foonlogic.team import Performer, Team, TeamError, read_team, simple_team, team_retrieve
from foonlogic.weights import load_profile, unit_rate

sys.path.insert(0, str(Path(__file__).resolve().parent))
from random_foons import all_trees, node, write_foon  # noqa: E402

WEIGHTED = EXAMPLES / "weighted"


def _profile(tmp_path: Path, name: str, rates: dict) -> str:
    path = tmp_path / f"{name}.tsv"
    path.write_text("".join(f"{m}\t{r}\n" for m, r in rates.items()))
    return str(path)


def _rates(kb, team: Team, unit: int) -> dict[str, float]:
    """Each performer's rate for ``unit``, from its profile loaded under a test name."""
    out = {}
    for p in team.performers:
        name = load_profile(kb, p.profile, name=f"check:{p.name}") if p.profile else None
        robot, human = unit_rate(
            kb,
            unit,
            robot=name if p.kind == "robot" else None,
            human=name if p.kind == "human" else None,
        )
        out[p.name] = robot if p.kind == "robot" else human
    return out


def best_assignment(units, rates, team: Team) -> float:
    """The best product over assignments that meet the limits (brute force)."""
    n = len(units)
    has_robot = any(p.kind == "robot" for p in team.performers)
    best = -1.0
    for combo in itertools.product(team.performers, repeat=n):
        ok = True
        for p in team.performers:
            if p.max_steps is None:
                continue
            cap = p.max_steps
            if p.kind == "human" and has_robot:
                cap = min(cap, max(n - 1, 0))
            if sum(1 for q in combo if q is p) > cap:
                ok = False
        if ok:
            best = max(best, math.prod(rates[u][q.name] for u, q in zip(units, combo, strict=True)))
    return best


def check_plan(kb, plan, team, goal, kitchen, expected: float) -> None:
    """The plan is a tree within the limits, of its assignment's probability, ``expected``."""
    assert plan.found
    assert plan.tree.success_probability == pytest.approx(expected, rel=1e-9, abs=1e-12)
    counts = {}
    p = 1.0
    for step, rates in zip(plan.tree.steps, plan.rates, strict=True):
        counts[step.performer] = counts.get(step.performer, 0) + 1
        assert step.success_rate == pytest.approx(rates[step.performer])
        p *= rates[step.performer]
    assert p == pytest.approx(plan.tree.success_probability)
    for q in team.performers:
        if q.max_steps is not None:
            assert counts.get(q.name, 0) <= q.max_steps


# -- the dissertation's examples -------------------------------------------------------


@pytest.fixture
def weighted_kb():
    kb = KnowledgeBase([WEIGHTED])
    yield kb
    kb.close()


def _complementary(tmp_path, motions):
    """Two robots: A good at every other motion, B at the rest."""
    a = {m: (0.95 if i % 2 == 0 else 0.2) for i, m in enumerate(motions)}
    b = {m: (0.3 if i % 2 == 0 else 0.9) for i, m in enumerate(motions)}
    return _profile(tmp_path, "robot_a", a), _profile(tmp_path, "robot_b", b)


@pytest.mark.parametrize("example", ["tea", "mashed_potato"])
def test_two_complementary_robots_each_step_to_the_better_one(weighted_kb, tmp_path, example):
    kb = weighted_kb
    goal = read_goals(WEIGHTED / f"{example}_goal.json")[0][0]
    kitchen = read_objects(WEIGHTED / f"{example}_kitchen.json")
    motions = sorted({u.motion for u in kb.units()})
    a, b = _complementary(tmp_path, motions)
    team = Team((Performer("A", profile=a), Performer("B", profile=b)))
    plan = team_retrieve(kb, goal, kitchen, team)
    assert plan.method == "best"
    assert {s.performer for s in plan.tree.steps} == {"A", "B"}
    product = 1.0
    for step, rates in zip(plan.tree.steps, plan.rates, strict=True):
        independent = _rates(kb, team, step.unit)
        assert rates == pytest.approx(independent)
        assert step.performer == max(independent, key=lambda n: (independent[n], n == "A"))
        product *= max(independent.values())
    assert plan.tree.success_probability == pytest.approx(product)
    # the optimum over every tree: no tree's product of per-step maxima is higher
    best = max(
        math.prod(max(_rates(kb, team, s.unit).values()) for s in t.steps)
        for t in task_trees(kb, goal, kitchen)
    )
    assert plan.tree.success_probability == pytest.approx(best)
    # and it beats each robot alone
    for name in (a, b):
        alone = retrieve(kb, goal, kitchen, robot=load_profile(kb, name))
        assert plan.tree.success_probability >= alone.success_probability


def test_a_human_budget_over_several_robots_is_the_m_human_rule(weighted_kb, tmp_path):
    kb = weighted_kb
    goal = read_goals(WEIGHTED / "tea_goal.json")[0][0]
    kitchen = read_objects(WEIGHTED / "tea_kitchen.json")
    motions = sorted({u.motion for u in kb.units()})
    a, b = _complementary(tmp_path, motions)
    trees = list(task_trees(kb, goal, kitchen))
    for m in range(0, 5):
        team = simple_team([a, b], human=None, human_steps=m)
        assert team.performers[-1] == Performer("human", "human", None, m)
        plan = team_retrieve(kb, goal, kitchen, team)
        assert plan.method == "budget"
        expected = max(
            best_assignment(
                [s.unit for s in t.steps], {s.unit: _rates(kb, team, s.unit) for s in t.steps}, team
            )
            for t in trees
        )
        check_plan(kb, plan, team, goal, kitchen, expected)
        assert sum(1 for s in plan.tree.steps if s.performer == "human") == min(
            m, len(plan.tree.steps) - 1
        )
    # the same as retrieval's rule with the robots' best rates: M=4 on the tea of Fig. 7.2
    nao_alone = retrieve(kb, goal, kitchen, robot=load_profile(kb, "nao"), human_steps=4)
    team = simple_team(["nao"], human_steps=4)
    both = team_retrieve(kb, goal, kitchen, Team(team.performers))
    assert both.tree.success_probability == pytest.approx(nao_alone.success_probability)


def test_limits_on_robots_and_infeasible_limits(weighted_kb, tmp_path):
    kb = weighted_kb
    goal = Node("potato", (State("mashed"),))
    kitchen = read_objects(WEIGHTED / "mashed_potato_kitchen.json")
    a = _profile(tmp_path, "a", {"wash": 0.9, "peel": 0.2, "mash": 0.3, "boil": 0.9})
    b = _profile(tmp_path, "b", {"wash": 0.5, "peel": 0.9, "mash": 0.95, "boil": 0.1})
    team = Team((Performer("a", profile=a, max_steps=2), Performer("b", profile=b, max_steps=1)))
    plan = team_retrieve(kb, goal, kitchen, team)
    assert plan.method == "enumeration"
    trees = list(task_trees(kb, goal, kitchen))
    expected = max(
        best_assignment(
            [s.unit for s in t.steps], {s.unit: _rates(kb, team, s.unit) for s in t.steps}, team
        )
        for t in trees
    )
    check_plan(kb, plan, team, goal, kitchen, expected)
    tight = Team((Performer("a", profile=a, max_steps=1), Performer("b", profile=b, max_steps=1)))
    none = team_retrieve(kb, goal, kitchen, tight)
    assert not none.found and none.reason == "limits"
    missing = team_retrieve(kb, goal, [], team)
    assert not missing.found and missing.tree.missing_alternatives


# -- exactness on random FOONs ----------------------------------------------------------

NODES = [(label, state) for label in "abcd" for state in ("s0", "s1")]
RATES = [0.05, 0.3, 0.5, 0.8, 0.95, 1.0]


@st.composite
def random_team_problem(draw):
    nodes = draw(st.lists(st.sampled_from(NODES), min_size=3, max_size=6, unique=True))
    n_units = draw(st.integers(1, 6))
    units = []
    for i in range(n_units):
        ins = draw(st.lists(st.sampled_from(nodes), min_size=1, max_size=2, unique=True))
        outs = draw(st.lists(st.sampled_from(nodes), min_size=1, max_size=2, unique=True))
        units.append((f"m{i}", ins, outs))
    kitchen = draw(st.lists(st.sampled_from(nodes), max_size=3, unique=True))
    goal = draw(st.sampled_from(sorted({o for _, _, outs in units for o in outs})))
    n_perf = draw(st.integers(1, 3))
    perf = []
    for j in range(n_perf):
        kind = "human" if j == n_perf - 1 and draw(st.booleans()) else "robot"
        rates = {f"m{i}": draw(st.sampled_from(RATES)) for i in range(n_units)}
        if kind == "human" and draw(st.booleans()):
            rates = None  # a human without profile: 1.0
        limit = draw(st.one_of(st.none(), st.integers(0, 3)))
        perf.append((f"p{j}", kind, rates, limit))
    return units, kitchen, goal, perf


@settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(problem=random_team_problem())
def test_team_optimum_equals_enumeration_on_random_foons(random_kb, problem):
    kb, folder = random_kb
    units_spec, kitchen_pairs, goal_pair, perf = problem
    kb.clear()
    write_foon(units_spec, folder / "foon.txt")
    kb.load(folder / "foon.txt")
    performers = []
    for name, kind, rates, limit in perf:
        profile = _profile(folder, name, rates) if rates is not None else None
        performers.append(Performer(name, kind, profile, limit))
    team = Team(tuple(performers))
    kitchen = [node(p) for p in kitchen_pairs]
    goal = node(goal_pair)
    units = {u.id: u for u in kb.units(3)}
    by_name = {name: r for name, _, r, _ in perf}
    rates = {
        u: {p.name: (by_name[p.name] or {}).get(units[u].motion, 1.0) for p in performers}
        for u in units
    }
    trees = all_trees(units, kitchen, goal)
    values = [best_assignment(sorted(t), rates, team) for t in trees]
    feasible = [v for v in values if v >= 0]
    plan = team_retrieve(kb, goal, kitchen, team, timeout=None)
    if not trees:
        assert not plan.found and plan.reason == "missing"
    elif not feasible:
        assert not plan.found and plan.reason == "limits"
    else:
        assert plan.found, plan
        assert frozenset(plan.tree.units) in trees
        for step, r in zip(plan.tree.steps, plan.rates, strict=True):
            assert r == pytest.approx(rates[step.unit])
        check_plan(kb, plan, team, goal, kitchen, max(feasible))


# -- team files and the command line --------------------------------------------------


def test_team_files_toml_and_json(tmp_path):
    (tmp_path / "arm.tsv").write_text("pour\t0.9\n")
    (tmp_path / "t.toml").write_text(
        '[[performer]]\nname = "arm"\nprofile = "arm.tsv"\n'
        '[[performer]]\nname = "nao"\nprofile = "nao"\n'
        '[[performer]]\nname = "alice"\nkind = "human"\nmax_steps = 2\n'
    )
    team = read_team(tmp_path / "t.toml")
    assert team.names == ("arm", "nao", "alice")
    assert team.performers[0].profile == str(tmp_path / "arm.tsv")
    assert team.performers[1].profile == "nao"
    assert team.performers[2] == Performer("alice", "human", None, 2)
    (tmp_path / "t.json").write_text(json.dumps(team.to_json()))
    assert read_team(tmp_path / "t.json") == team
    (tmp_path / "bad.toml").write_text('[[performer]]\nname = "x"\nmax_steps = "two"\n')
    with pytest.raises(TeamError, match="max_steps"):
        read_team(tmp_path / "bad.toml")
    (tmp_path / "dup.json").write_text('{"performers": [{"name": "x"}, {"name": "x"}]}')
    with pytest.raises(TeamError, match="differ"):
        read_team(tmp_path / "dup.json")
    (tmp_path / "typo.toml").write_text('[[performer]]\nnmae = "x"\n')
    with pytest.raises(TeamError, match="unknown key"):
        read_team(tmp_path / "typo.toml")
    (tmp_path / "broken.toml").write_text('[[performer]]\nname = "x\n')
    with pytest.raises(FoonSyntaxError) as err:
        read_team(tmp_path / "broken.toml")
    assert err.value.line == 2
    with pytest.raises(TeamError, match="kind"):
        Performer("x", "cyborg")


def _cli(*args):
    return [
        "--foon",
        str(WEIGHTED),
        "--goal",
        str(WEIGHTED / "tea_goal.json"),
        "--kitchen",
        str(WEIGHTED / "tea_kitchen.json"),
        *args,
    ]


def test_cli_retrieve_and_plan_with_a_team(tmp_path, capsys):
    motions = ["pick-and-place", "pour", "turn on", "steep", "stir"]
    a, b = _complementary(tmp_path, motions)
    assert main(["retrieve", *_cli("--robot", a, "--robot", b, "--json")]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["method"] == "team" and data["team_method"] == "best"
    assert {s["performer"] for s in data["steps"]} <= {"robot_a", "robot_b"}
    assert all(s["rates"][s["performer"]] == max(s["rates"].values()) for s in data["steps"])
    team = tmp_path / "team.toml"
    team.write_text(
        f'[[performer]]\nname = "a"\nprofile = "{a}"\n'
        f'[[performer]]\nname = "b"\nprofile = "{b}"\n'
        '[[performer]]\nname = "helper"\nkind = "human"\nmax_steps = 3\n'
    )
    assert main(["retrieve", *_cli("--team", str(team))]) == 0
    out = capsys.readouterr().out
    assert "helper (human, rate 1.0, at most 3 step(s))" in out and "[helper" in out
    assert (
        main(["plan", *_cli("--team", str(team), "--json", "--plot", str(tmp_path / "t.png"))]) == 0
    )
    data = json.loads(capsys.readouterr().out)
    probs = [r["success_probability"] for r in data["table"]]
    assert len(probs) == 4 and probs == sorted(probs)  # budgets 0..3, never worse
    assert (tmp_path / "t.png").stat().st_size > 0
    assert main(["retrieve", *_cli("--team", str(team), "--robot", "nao")]) == 1
    assert "not with --robot" in capsys.readouterr().err


def test_cli_execute_and_schedule_with_a_team(tmp_path, capsys):
    motions = ["pick-and-place", "pour", "turn on", "steep", "stir"]
    a, b = _complementary(tmp_path, motions)
    log = tmp_path / "run.rrd"
    code = main(
        [
            "execute",
            *_cli(
                "--robot",
                a,
                "--robot",
                b,
                "--human-steps",
                "2",
                "--seed",
                "4",
                "--log",
                str(log),
                "--on-failure",
                "human",
                "--json",
            ),
        ]
    )
    assert code in (0, 3)
    report = json.loads(capsys.readouterr().out)
    back = read_recording(log)
    planned = {s.performer for s in back.tree.steps}
    assert planned <= {"robot_a", "robot_b", "human"} and len(planned) >= 2
    assert sum(1 for s in back.tree.steps if s.performer == "human") == 2
    assert {a.performer for a in back.attempts} <= planned
    assert [s["planned_performer"] for s in report["steps"]] == [
        back.tree.steps[s["step"] - 1].performer for s in report["steps"]
    ]
    assert json.loads(back.properties["team"])[0]["name"] == "robot_a"
    assert (
        main(["schedule", *_cli("--robot", a, "--robot", b, "--human-steps", "2", "--json")]) == 0
    )
    data = json.loads(capsys.readouterr().out)
    lanes = {s["performer"] for s in data["schedule"]["steps"]}
    assert lanes == {s["performer"] for s in data["plan"]["steps"]}
    assert data["schedule"]["makespan"] <= data["schedule"]["sequential"]
