"""Task-tree retrieval through Python (foonlogic.retrieval), on both bridges.

The exactness tests compare the Prolog search with an exhaustive
enumeration written here, independently of kb/retrieval/: every subset
of the units of a small random FOON is replayed against the kitchen, the
minimal valid ones are the task trees, and the M-human-step rule is
applied to each.  Every tree the library returns is replayed too.  These
compare the search with the kitchen that only grows (``executable=False``);
tests/test_retrieval_states.py does the same under the execution semantics.
"""

from __future__ import annotations

import json
import math
import os
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from foonlogic.cli import main
from foonlogic.errors import FoonSyntaxError, QueryLimitError, UnknownLabelError
from foonlogic.kb import EXAMPLES, KnowledgeBase
from foonlogic.model import Node, State, TaskTree
from foonlogic.objects_io import CourseObject, ObjectsError, parse_objects, read_goals, read_objects
from foonlogic.retrieval import (
    choose_human_steps,
    describe_missing,
    goal_nodes,
    missing_items,
    retrieve,
    success_table,
    task_trees,
)
from foonlogic.weights import load_profile, profiles, unit_rate

sys.path.insert(0, str(Path(__file__).resolve().parent))
from random_foons import all_trees, node, write_foon  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
WEIGHTED = EXAMPLES / "weighted"
FIXTURES = ROOT / "tests" / "fixtures" / "retrieval"


# -- fixtures -----------------------------------------------------------------


@pytest.fixture(scope="module")
def weighted_kb():
    kb = KnowledgeBase([WEIGHTED])
    yield kb
    kb.close()


@pytest.fixture(scope="module")
def examples_kb():
    kb = KnowledgeBase([EXAMPLES])
    load_profile(kb, "nao")
    yield kb
    kb.close()


@pytest.fixture
def fresh_kb():
    kb = KnowledgeBase()
    yield kb
    kb.close()


def mash():
    return (
        read_objects(WEIGHTED / "mashed_potato_goal.json")[0],
        read_objects(WEIGHTED / "mashed_potato_kitchen.json"),
    )


def tea():
    return read_objects(WEIGHTED / "tea_goal.json")[0], read_objects(WEIGHTED / "tea_kitchen.json")


OJ_KITCHEN = [
    Node("orange", (State("whole"),)),
    Node("colander", (State("empty"),)),
    Node("faucet", (State("off"),)),
    Node("cutting board", (State("empty"), State("on", "surface"))),
    Node("knife", (State("clean"),)),
    Node("squeezer", (State("clean"), State("on", "surface"))),
    Node("drinking glass", (State("empty"),)),
]
OJ = Node("orange juice", (State("in", "cup"),))
HALVED = Node("orange", (State("halved"), State("on", "cutting board")))


# -- the independent checker ----------------------------------------------------


def replay(tree: TaskTree, kitchen, level: int = 3) -> bool:
    """The tree's steps run in order from the kitchen and make its goal."""
    have = {n.key(level) for n in kitchen}
    for step in tree.steps:
        if any(n.key(level) not in have for n in step.inputs):
            return False
        have.update(n.key(level) for n in step.outputs)
    return tree.goal.key(level) in have


class Exhaustive:
    """Every task tree of a FOON by brute force over subsets of its units, and the best per M."""

    def __init__(self, units, kitchen, goal, rates, human=None):
        self.units = {u.id: u for u in units}
        self.kitchen = list(kitchen)
        self.goal = goal
        self.rates = rates
        self.human = human or {}

    def trees(self) -> set[frozenset]:
        return all_trees(self.units, self.kitchen, self.goal)

    def prob(self, tree: frozenset, m: int) -> float | None:
        if not tree:
            return 1.0 if m == 0 else None
        if m >= len(tree):
            return None
        order = sorted(tree, key=lambda u: (self.rates[u], -self.human.get(u, 1.0), u))
        human = set(order[:m])
        p = 1.0
        for u in sorted(tree):
            p *= self.human.get(u, 1.0) if u in human else self.rates[u]
        return p

    def best(self, m: int) -> float | None:
        ps = [p for t in self.trees() if (p := self.prob(t, m)) is not None]
        return max(ps) if ps else None


# -- the dissertation's numbers -------------------------------------------------------


def test_fig7_3_table(weighted_kb):
    goal, kitchen = mash()
    table = success_table(weighted_kb, goal, kitchen)
    assert [t.human_steps for t in table] == [0, 1, 2]
    assert [t.success_probability for t in table] == pytest.approx([0.285, 0.8075, 0.95])
    motions = [[s.motion for s in t.steps] for t in table]
    assert motions[0] == ["wash", "peel", "mash"]
    assert motions[1] == ["wash", "boil", "mash"]  # the preferred tree changes
    assert [s.performer for s in table[1].steps] == ["robot", "robot", "human"]
    assert table[1].steps[2].robot_rate == pytest.approx(0.01)
    assert table[1].steps[2].success_rate == 1.0


def test_fig7_3_both_trees_and_choice(weighted_kb):
    goal, kitchen = mash()
    trees = list(task_trees(weighted_kb, goal, kitchen))
    assert sorted(t.success_probability for t in trees) == pytest.approx([0.008075, 0.285])
    assert sorted(
        t.success_probability for t in task_trees(weighted_kb, goal, kitchen, human_steps=1)
    ) == pytest.approx([0.7125, 0.8075])
    table = success_table(weighted_kb, goal, kitchen)
    assert choose_human_steps(table) == 1
    assert retrieve(weighted_kb, goal, kitchen, human_steps="auto").human_steps == 1


def test_tea_figs_7_1_and_7_2(weighted_kb):
    goal, kitchen = tea()
    alone = retrieve(weighted_kb, goal, kitchen)
    assert len(alone.steps) == 8
    assert alone.success_probability == pytest.approx(6.859e-9)
    helped = retrieve(weighted_kb, goal, kitchen, human_steps=4)
    assert helped.success_probability == pytest.approx(0.6859)
    assert sorted(s.robot_rate for s in helped.steps if s.performer == "human") == [0.01] * 4
    assert retrieve(weighted_kb, goal, kitchen, human_steps="auto").human_steps == 4
    assert all(replay(t, kitchen) for t in (alone, helped))


def test_stove_or_electric_kettle(weighted_kb):
    goal, kitchen = tea()
    no_heat = [k for k in kitchen if k.label != "stove"]
    tree = retrieve(weighted_kb, goal, no_heat)
    assert not tree.found and tree.reason == "missing"
    assert {alt[0].label for alt in tree.missing_alternatives} == {"stove", "electric kettle"}
    assert describe_missing(tree) == (
        "the robot would need: an electric kettle [empty] or a stove [off]"
    )
    assert missing_items(weighted_kb, goal, no_heat) == list(tree.missing_alternatives)
    with_kettle = no_heat + [Node("electric kettle", (State("empty"),))]
    made = retrieve(weighted_kb, goal, with_kettle)
    assert made.found and replay(made, with_kettle)
    assert "turn on" in [s.motion for s in made.steps]


def test_too_many_human_steps(weighted_kb):
    goal, kitchen = mash()
    tree = retrieve(weighted_kb, goal, kitchen, human_steps=3)
    assert not tree.found and tree.reason == "human_steps" and tree.missing == ()
    assert "more than 3 steps" in describe_missing(tree)


# -- methods, levels, forms ------------------------------------------------------


def test_orange_halved_figs_5_1_and_5_2(examples_kb):
    for method in ("optimal", "greedy"):
        tree = retrieve(examples_kb, HALVED, OJ_KITCHEN, method=method)
        assert [s.motion for s in tree.steps] == [
            "turn on",
            "pick-and-place",
            "wash",
            "pick-and-place",
            "cut",
        ]
        assert tree.goal == HALVED and tree.success_probability == 1.0
        assert replay(tree, OJ_KITCHEN)


def test_goal_in_kitchen(examples_kb):
    tree = retrieve(examples_kb, HALVED, OJ_KITCHEN + [HALVED])
    assert tree.found and tree.steps == () and tree.success_probability == 1.0
    assert [t.steps for t in task_trees(examples_kb, HALVED, [HALVED])] == [()]


def test_nao_profile_auto(examples_kb):
    table = success_table(examples_kb, OJ, OJ_KITCHEN, robot="nao")
    probs = [t.success_probability for t in table]
    assert probs == sorted(probs) and len(table) == 7
    m = choose_human_steps(table)
    assert 0 < m < 6
    tree = retrieve(examples_kb, OJ, OJ_KITCHEN, robot="nao", human_steps="auto")
    assert tree.human_steps == m and replay(tree, OJ_KITCHEN)
    humans = {s.motion for s in tree.steps if s.performer == "human"}
    assert {"cut", "turn on"} <= humans  # NAO's 1% motions go first
    pour = next(s for s in tree.steps if s.motion == "pour")
    assert pour.robot_rate == pytest.approx(0.85)  # the squeezer override


def test_level_two_ignores_ingredients(fresh_kb):
    fresh_kb.load(FIXTURES / "levels.txt")
    goal = Node("egg mixture", (State("whisked"), State("in", "bowl")))
    kitchen = [
        Node("bowl", (State("contains"),), ("egg", "milk")),
        Node("salt", (State("granulated"),)),
        Node("whisk", (State("clean"),)),
    ]
    assert not retrieve(fresh_kb, goal, kitchen).found
    two = retrieve(fresh_kb, goal, kitchen, level=2)
    assert [s.motion for s in two.steps] == ["whisk"] and replay(two, kitchen, level=2)
    one = retrieve(fresh_kb, Node("egg mixture"), [Node("bowl"), Node("whisk")], level=1)
    assert [s.motion for s in one.steps] == ["whisk"]


def test_course_form_kitchen(examples_kb, tmp_path):
    course = [
        {"label": "orange", "states": ["whole"], "ingredients": [], "container": None},
        {"label": "colander", "states": ["empty"], "ingredients": [], "container": None},
        {"label": "faucet", "states": ["off"], "ingredients": [], "container": None},
        {"label": "cutting board", "states": ["empty"], "ingredients": [], "container": "surface"},
        {"label": "Knife", "states": ["clean"], "ingredients": [], "container": None},
    ]
    path = tmp_path / "kitchen.json"
    path.write_text(json.dumps(course))
    kitchen = read_objects(path)
    assert all(isinstance(k, CourseObject) for k in kitchen)
    goal = CourseObject("orange", ("halved",), (), "cutting board")
    tree = retrieve(examples_kb, goal, kitchen)
    assert tree.goal == HALVED
    assert tree.units == retrieve(examples_kb, HALVED, OJ_KITCHEN).units


def test_labels_with_quotes(fresh_kb):
    fresh_kb.load(FIXTURES / "quotes.txt")
    bowl = 'bowl\'s "best" ).'
    goal = Node(bowl, (State("contains"),), ("egg",))
    tree = retrieve(fresh_kb, goal, [Node(bowl, (State("empty"),)), Node("egg", (State("whole"),))])
    assert [s.motion for s in tree.steps] == ["crack"] and tree.goal.label == bowl


def test_shared_unit_counts_once(fresh_kb):
    fresh_kb.load(FIXTURES / "shared.txt")
    kitchen = [Node(x, (State("raw"),)) for x in "xyz"]
    tree = retrieve(fresh_kb, Node("dish", (State("done"),)), kitchen)
    assert [s.motion for s in tree.steps] == ["prep both", "combine"]
    assert tree.success_probability == pytest.approx(0.6)
    assert len(list(task_trees(fresh_kb, Node("dish", (State("done"),)), kitchen))) == 2


def test_unknown_goal_names_nearest(examples_kb):
    with pytest.raises(UnknownLabelError, match="orange jiuce.*orange juice") as info:
        retrieve(examples_kb, Node("orange jiuce"), OJ_KITCHEN)
    assert info.value.kind == "goal" and "orange juice" in info.value.nearest
    with pytest.raises(UnknownLabelError, match=r"orange \[sliced\].*orange \[halved"):
        list(task_trees(examples_kb, Node("orange", (State("sliced"),)), OJ_KITCHEN))
    with pytest.raises(UnknownLabelError):
        goal_nodes(examples_kb, Node("cake"))


def test_unknown_goal_prefers_labels_sharing_a_word(examples_kb):
    # By edit distance alone "juice" is nearer to short labels ("knife");
    # a user who types "juice" means a kind of juice.
    with pytest.raises(UnknownLabelError) as info:
        retrieve(examples_kb, Node("juice"), OJ_KITCHEN)
    assert info.value.nearest[0] == "orange juice"


def test_unknown_profile(examples_kb):
    with pytest.raises(UnknownLabelError, match="robot profile 'r2d2'.*nao"):
        retrieve(examples_kb, HALVED, OJ_KITCHEN, robot="r2d2")


def test_time_limit(fresh_kb):
    fresh_kb.load(FIXTURES / "binary.txt")
    goal, kitchen = Node("part 12", (State("ready"),)), [Node("part 0", (State("ready"),))]
    assert len(list(task_trees(fresh_kb, goal, kitchen, limit=20))) == 20
    with pytest.raises(QueryLimitError, match="time limit"):
        list(task_trees(fresh_kb, goal, kitchen, timeout=1e-6))


def test_bad_arguments(examples_kb):
    with pytest.raises(ValueError, match="method"):
        retrieve(examples_kb, HALVED, OJ_KITCHEN, method="all")
    with pytest.raises(ValueError, match="human_steps"):
        retrieve(examples_kb, HALVED, OJ_KITCHEN, human_steps=-1)
    with pytest.raises(ValueError, match="level"):
        retrieve(examples_kb, HALVED, OJ_KITCHEN, level=4)
    with pytest.raises(ValueError, match="empty"):
        choose_human_steps([])


def test_json_shape(examples_kb):
    d = retrieve(examples_kb, OJ, OJ_KITCHEN, robot="nao", human_steps=2).to_json()
    assert set(d) == {
        "found",
        "goal",
        "steps",
        "units",
        "success_probability",
        "human_steps",
        "missing",
        "order",
        "restoring_units",
    }  # the post-pass's two keys
    assert d["order"] in ("as_found", "reordered") and d["restoring_units"] == []
    plain = retrieve(examples_kb, OJ, OJ_KITCHEN, robot="nao", executable=False).to_json()
    assert set(plain) == {
        "found",
        "goal",
        "steps",
        "units",
        "success_probability",
        "human_steps",
        "missing",
    }
    assert set(d["steps"][0]) == {
        "unit",
        "motion",
        "inputs",
        "outputs",
        "success_rate",
        "performer",
    }
    assert sum(u["performer"] == "human" for u in d["steps"]) == d["human_steps"] == 2
    assert math.prod(u["success_rate"] for u in d["steps"]) == pytest.approx(
        d["success_probability"]
    )
    # "units", the old name of "steps" (without the unit ids), is kept for one release
    assert d["units"] == [{k: v for k, v in u.items() if k != "unit"} for u in d["steps"]]


def test_choose_human_steps_rule():
    def table(*ps):
        return [TaskTree(Node("g"), success_probability=p) for p in ps]

    assert choose_human_steps(table(0.6, 0.65, 0.9)) == 0  # 0.15 a step: not worth it
    assert choose_human_steps(table(0.6, 0.65, 0.9), epsilon=0.1) == 2  # not fooled by 0.65
    assert choose_human_steps(table(0.6, 0.61, 0.62)) == 0
    assert choose_human_steps(table(0.1, 0.2, 0.3)) == 2  # never likely: the best
    assert choose_human_steps(table(0.1, 0.9, 0.95), max_steps=0) == 0
    assert choose_human_steps(table(0.55, 0.9), target=0.8) == 1


# -- exactness on random FOONs ------------------------------------------------------

RATES = [0.01, 0.3, 0.5, 0.8, 0.95, 1.0]
NODES = [(label, state) for label in "abcde" for state in ("s0", "s1")]


@st.composite
def random_problem(draw, max_units=8, max_nodes=7):
    nodes = draw(st.lists(st.sampled_from(NODES), min_size=3, max_size=max_nodes, unique=True))
    n_units = draw(st.integers(1, max_units))
    units = []
    for i in range(n_units):
        ins = draw(st.lists(st.sampled_from(nodes), min_size=1, max_size=3, unique=True))
        outs = draw(st.lists(st.sampled_from(nodes), min_size=1, max_size=2, unique=True))
        units.append(
            (f"m{i}", ins, outs, draw(st.sampled_from(RATES)), draw(st.sampled_from(RATES[1:])))
        )
    kitchen = draw(st.lists(st.sampled_from(nodes), max_size=4, unique=True))
    outputs = sorted({o for _, _, outs, _, _ in units for o in outs})
    goal = draw(st.sampled_from(outputs))
    return units, kitchen, goal


EXAMPLES_N = int(os.environ.get("FOONLOGIC_HYPOTHESIS_EXAMPLES", "80"))


@settings(max_examples=EXAMPLES_N, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(problem=random_problem(), with_human=st.booleans())
def test_exact_on_random_foons(random_kb, problem, with_human):
    check_exact(random_kb, problem, with_human)


@settings(
    max_examples=max(EXAMPLES_N // 4, 10),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(problem=random_problem(max_units=12, max_nodes=8), with_human=st.booleans())
def test_exact_on_larger_random_foons(random_kb, problem, with_human):
    check_exact(random_kb, problem, with_human)


def check_exact(random_kb, problem, with_human):
    kb, folder = random_kb
    units_spec, kitchen_pairs, goal_pair = problem
    kb.clear()
    path = folder / "foon.txt"
    write_foon(units_spec, path)
    kb.load(path)
    human_rates = {}
    human = None
    if with_human:
        (folder / "h.tsv").write_text("".join(f"{m}\t{h}\n" for m, _, _, _, h in units_spec))
        human = load_profile(kb, folder / "h.tsv", name="h")
    units = kb.units(3)
    rates = {u.id: (u.success_rate if u.success_rate is not None else 1.0) for u in units}
    if with_human:
        by_motion = {m: h for m, _, _, _, h in units_spec}
        human_rates = {u.id: by_motion[u.motion] for u in units}
    kitchen = [node(p) for p in kitchen_pairs]
    goal = node(goal_pair)
    ex = Exhaustive(units, kitchen, goal, rates, human_rates)
    expected = ex.trees()

    got = list(task_trees(kb, goal, kitchen, human=human, timeout=None, executable=False))
    assert {frozenset(t.units) for t in got} == expected
    assert len(got) == len(expected)  # each tree once
    assert all(replay(t, kitchen) for t in got)

    for m in range(4):
        best = ex.best(m)
        tree = retrieve(
            kb, goal, kitchen, human_steps=m, human=human, timeout=None, executable=False
        )
        if best is None:
            assert not tree.found
            continue
        assert tree.found and replay(tree, kitchen)
        assert frozenset(tree.units) in expected
        assert tree.success_probability == pytest.approx(best, rel=1e-9, abs=1e-15)
        assert tree.success_probability == pytest.approx(
            ex.prob(frozenset(tree.units), m), rel=1e-9, abs=1e-15
        )
        assert sum(s.performer == "human" for s in tree.steps) == m

    greedy = retrieve(
        kb, goal, kitchen, method="greedy", human=human, timeout=None, executable=False
    )
    assert greedy.found == bool(expected)
    if expected:
        assert replay(greedy, kitchen) and frozenset(greedy.units) in expected

    table = success_table(kb, goal, kitchen, human=human, timeout=None, executable=False)
    longest = max((len(t) for t in expected), default=0)
    assert len(table) == (max(longest, 1) if expected else 0)
    for m, t in enumerate(table):
        assert t.human_steps == m
        assert t.success_probability == pytest.approx(ex.best(m), rel=1e-9, abs=1e-15)


# -- objects_io --------------------------------------------------------------------


def test_object_blocks_both_dialects():
    objs = parse_objects(
        "O12\torange\t1\nS3\twhole\nS65\tin\t[colander]\n//\n"
        "# a comment\nO\tbowl\nS\tcontains\t{egg, salt}\n"
    )
    assert objs == [
        Node("orange", (State("whole"), State("in", "colander"))),
        Node("bowl", (State("contains"),), ("egg", "salt")),
    ]


def test_object_block_errors():
    with pytest.raises(FoonSyntaxError, match="must follow an object") as info:
        parse_objects("S\twhole\n", "k.txt")
    assert info.value.line == 1 and info.value.path == "k.txt"
    with pytest.raises(FoonSyntaxError, match="not motions"):
        parse_objects("O\tegg\nM\tcrack\n")
    with pytest.raises(FoonSyntaxError, match="not valid JSON") as info:
        parse_objects('[{"label": "egg",\n ]')
    assert info.value.line == 2
    with pytest.raises(ObjectsError, match="item 1: label: missing"):
        parse_objects('[{"states": []}]')


def test_read_goals_list_or_one(tmp_path):
    one = tmp_path / "one.json"
    one.write_text('{"label": "tea", "states": ["sweetened"], "ingredients": []}')
    many = tmp_path / "many.json"
    many.write_text('[{"label": "tea", "states": [], "ingredients": []}]')
    assert read_goals(one)[1] is False and read_goals(many)[1] is True
    with pytest.raises(ObjectsError, match="no such file"):
        read_objects(tmp_path / "absent.json")


# -- profiles ---------------------------------------------------------------------


def test_profiles(fresh_kb, tmp_path):
    fresh_kb.load(FIXTURES / "greedy.txt")
    assert load_profile(fresh_kb, "nao") == "nao"
    fast = tmp_path / "fast.tsv"
    fast.write_text("grill\t0.99\ntoast\tbread\t0.2\n*\t0.6\n")
    assert load_profile(fresh_kb, fast) == "fast"
    assert [p.name for p in profiles(fresh_kb)] == ["nao", "fast"]
    grill = next(u.id for u in fresh_kb.units() if u.motion == "grill")
    toast = next(u.id for u in fresh_kb.units() if u.motion == "toast")
    assert unit_rate(fresh_kb, grill) == (0.5, 1.0)  # the FOON's weighted line
    assert unit_rate(fresh_kb, grill, robot="fast") == (0.99, 1.0)
    assert unit_rate(fresh_kb, toast, robot="fast", human="fast") == (0.2, 0.2)
    assert unit_rate(fresh_kb, grill, robot="nao") == (0.5, 1.0)  # NAO: FOON weight first
    kitchen = [
        Node("bread", (State("sliced"),)),
        Node("grill", (State("on"),)),
        Node("toaster", (State("on"),)),
    ]
    toasted = Node("bread", (State("toasted"),))
    assert [s.motion for s in retrieve(fresh_kb, toasted, kitchen).steps] == ["toast"]
    assert [s.motion for s in retrieve(fresh_kb, toasted, kitchen, robot="fast").steps] == ["grill"]
    bad = tmp_path / "bad.tsv"
    bad.write_text("grill\t0.9\ntoast\tfast\n")
    with pytest.raises(FoonSyntaxError, match="success rate") as info:
        load_profile(fresh_kb, bad)
    assert info.value.line == 2 and info.value.text == "toast\tfast"


# -- the command line ---------------------------------------------------------------


@dataclass
class Run:
    returncode: int
    stdout: str
    stderr: str


@pytest.fixture
def cli(capsys):
    def run(*args) -> Run:
        try:
            code = main(list(map(str, args)))
        except SystemExit as exc:  # argparse: --help, bad options
            code = int(exc.code or 0)
        out, err = capsys.readouterr()
        return Run(code, out, err)

    return run


def test_cli_retrieve_json_list(cli, tmp_path):
    goals = tmp_path / "goals.json"
    goals.write_text(
        json.dumps(
            [
                json.loads((WEIGHTED / "tea_goal.json").read_text()),
                json.loads((WEIGHTED / "mashed_potato_goal.json").read_text()),
            ]
        )
    )
    kitchen = tmp_path / "kitchen.json"
    kitchen.write_text(
        json.dumps(
            json.loads((WEIGHTED / "tea_kitchen.json").read_text())
            + json.loads((WEIGHTED / "mashed_potato_kitchen.json").read_text())
        )
    )
    run = cli(
        "retrieve",
        "--foon",
        WEIGHTED,
        "--goal",
        goals,
        "--kitchen",
        kitchen,
        "--human-steps",
        "auto",
        "--json",
    )
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)["goals"]
    assert [r["goal"]["label"] for r in out] == ["tea", "potato"]
    assert [r["human_steps"] for r in out] == [4, 1]
    assert out[0]["success_probability"] == pytest.approx(0.6859)


def test_cli_unknown_goal(cli, tmp_path):
    run = cli(
        "retrieve",
        "--foon",
        WEIGHTED,
        "--goal",
        '{"label": "mashed potatos", "states": [], "ingredients": []}',
        "--kitchen",
        WEIGHTED / "tea_kitchen.json",
    )
    assert run.returncode == 1 and run.stdout == ""
    assert "unknown goal 'mashed potatos'" in run.stderr and "potato" in run.stderr
    assert "Traceback" not in run.stderr


def test_cli_no_tree_and_readable(cli, tmp_path):
    kitchen = tmp_path / "k.txt"
    kitchen.write_text("O\twater\nS\tin\t[bottle]\nO\tkettle\nS\tempty\n")
    run = cli(
        "retrieve", "--foon", WEIGHTED, "--goal", WEIGHTED / "tea_goal.json", "--kitchen", kitchen
    )
    assert run.returncode == 2
    assert "no task tree for tea" in run.stdout and "would need" in run.stdout
    run = cli(
        "retrieve",
        "--foon",
        WEIGHTED,
        "--goal",
        WEIGHTED / "mashed_potato_goal.json",
        "--kitchen",
        WEIGHTED / "mashed_potato_kitchen.json",
        "--method",
        "all",
    )
    assert run.returncode == 0 and "2 task tree(s)" in run.stdout


def test_cli_plan_and_plot(cli, tmp_path):
    png = tmp_path / "table.png"
    run = cli(
        "plan",
        "--foon",
        WEIGHTED,
        "--goal",
        WEIGHTED / "mashed_potato_goal.json",
        "--kitchen",
        WEIGHTED / "mashed_potato_kitchen.json",
        "--plot",
        png,
    )
    assert run.returncode == 0, run.stderr
    assert "28.5%" in run.stdout and "80.75%" in run.stdout and "<- chosen" in run.stdout
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    run = cli(
        "plan",
        "--foon",
        WEIGHTED,
        "--goal",
        WEIGHTED / "tea_goal.json",
        "--kitchen",
        WEIGHTED / "tea_kitchen.json",
        "--human-steps",
        "auto",
        "--json",
    )
    out = json.loads(run.stdout)
    assert out["chosen"] == 4 and len(out["table"]) == 8
    assert out["table"][0]["success_probability"] == pytest.approx(6.859e-9)
    assert out["plan"]["success_probability"] == pytest.approx(0.6859)
    run = cli(
        "plan",
        "--foon",
        WEIGHTED,
        "--goal",
        WEIGHTED / "tea_goal.json",
        "--kitchen",
        WEIGHTED / "tea_kitchen.json",
        "--human-steps",
        "2",
        "--json",
    )
    assert json.loads(run.stdout)["chosen"] == 2
    run = cli(
        "plan",
        "--foon",
        WEIGHTED,
        "--goal",
        WEIGHTED / "tea_goal.json",
        "--kitchen",
        WEIGHTED / "tea_kitchen.json",
        "--human-steps",
        "8",
    )
    assert run.returncode == 1 and "at most 8 steps" in run.stderr


def test_cli_help_everywhere(cli):
    for cmd in ("retrieve", "plan"):
        run = cli(cmd, "--help")
        assert run.returncode == 0 and "--goal" in run.stdout and "--kitchen" in run.stdout
