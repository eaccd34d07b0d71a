"""Parallel schedules (``foonlogic.schedule``, ``foonlogic schedule``).

Every schedule is checked by an independent simulation (a clock, a
kitchen that grows as steps end, performers busy or idle); small cases
are compared with an independent exhaustive enumeration (every
assignment, every performer's order of its steps, the earliest schedule
of each by longest paths).
"""

from __future__ import annotations

import itertools
import json
import random

import pytest

from foonlogic import KnowledgeBase
from foonlogic.cli import main
from foonlogic.kb import EXAMPLES
from foonlogic.model import Node, State, Step, TaskTree
from foonlogic.objects_io import Unlimited, read_goals, read_objects
from foonlogic.retrieval import retrieve
from foonlogic.schedule import (
    DEFAULT_DURATION,
    dependencies,
    passes_object,
    plan_durations,
    plot_schedule,
    schedule,
)
from foonlogic.weights import load_profile

WEIGHTED = EXAMPLES / "weighted"


def random_tree(
    rng: random.Random, n: int, performers=("robot", "human"), width: int = 3
) -> tuple[TaskTree, list[Node]]:
    """A random executable plan: step i makes object i from earlier objects or kitchen items."""
    kitchen = [Node(f"item {k}") for k in range(width)]
    made: list[Node] = []
    steps = []
    for i in range(n):
        pool = kitchen + made
        ins = tuple(rng.sample(pool, rng.randint(1, min(3, len(pool)))))
        out = Node(f"thing {i}", (State("made"),))
        steps.append(
            Step(
                i + 1,
                rng.choice(["pour", "cut", "stir", "mix"]),
                ins,
                (out,),
                1.0,
                rng.choice(performers),
            )
        )
        made.append(out)
    return TaskTree(made[-1], tuple(steps)), kitchen


def simulate(tree: TaskTree, kitchen, sched, duration, eligible=None) -> None:
    """Replay ``sched`` on a clock; fail if it could not have happened.

    Independent of the scheduler: events in time order, a step may start
    only when every input is in the kitchen (which holds the start items
    and the outputs of steps already ended) and its performer is idle;
    each step lasts its duration for its performer.
    """
    have = {n.key(tree.level) for n in kitchen}
    busy_until: dict[str, float] = {}
    events = sorted(sched.slots, key=lambda s: (s.start, s.step))
    ended: list = []
    assert sorted(s.step for s in sched.slots) == list(range(1, len(tree.steps) + 1))
    for slot in events:
        step = tree.steps[slot.step - 1]
        assert slot.unit == step.unit and slot.motion == step.motion
        if eligible is not None:
            assert slot.performer in eligible(slot.step)
        assert slot.end - slot.start == pytest.approx(duration(slot.step - 1, step, slot.performer))
        for other in sorted(ended, key=lambda s: s.end):
            if other.end <= slot.start + 1e-9:
                have.update(n.key(tree.level) for n in tree.steps[other.step - 1].outputs)
        missing = [str(n) for n in step.inputs if n.key(tree.level) not in have]
        assert not missing, f"step {slot.step} starts at {slot.start} without {missing}"
        assert busy_until.get(slot.performer, 0.0) <= slot.start + 1e-9, (
            f"{slot.performer} is busy at {slot.start} (step {slot.step})"
        )
        busy_until[slot.performer] = slot.end
        ended.append(slot)
    assert sched.makespan == pytest.approx(max((s.end for s in sched.slots), default=0.0))
    assert sched.makespan >= sched.lower_bound - 1e-9 >= sched.critical_path - 1e-9


def brute_force_makespan(n, deps, eligible, dur) -> float:
    """The optimum by enumeration: every assignment, every order on each performer."""
    best = float("inf")
    for assignment in itertools.product(*eligible):
        by_perf: dict[str, list[int]] = {}
        for i, p in enumerate(assignment):
            by_perf.setdefault(p, []).append(i)
        for orders in itertools.product(*(itertools.permutations(ts) for ts in by_perf.values())):
            edges = set(deps)
            for order in orders:
                edges.update(zip(order, order[1:], strict=False))
            # longest path (earliest starts) if acyclic, by repeated relaxation
            start = [0.0] * n
            for _ in range(n + 1):
                changed = False
                for i, j in edges:
                    t = start[i] + dur[i][assignment[i]]
                    if t > start[j] + 1e-12:
                        start[j], changed = t, True
                if not changed:
                    break
            else:
                continue  # a cycle: not a schedule
            if changed:
                continue
            best = min(best, max(start[i] + dur[i][assignment[i]] for i in range(n)))
    return best


@pytest.mark.parametrize("seed", range(40))
def test_small_schedules_are_optimal_by_exhaustive_check(seed):
    rng = random.Random(seed)
    n = rng.randint(1, 6)
    names = ["r1", "r2", "h"][: rng.randint(1, 3)]
    tree, kitchen = random_tree(rng, n, names)
    eligible = {i + 1: tuple(rng.sample(names, rng.randint(1, len(names)))) for i in range(n)}
    table = {(i, p): float(rng.randint(1, 9)) for i in range(n) for p in names}
    duration = lambda i, step, p: table[(i, p)]  # noqa: E731
    s = schedule(tree, kitchen=kitchen, durations=duration, performers=eligible)
    simulate(tree, kitchen, s, duration, lambda k: eligible[k])
    deps = [(i - 1, j - 1) for i, j in s.dependencies]
    dur = [{p: table[(i, p)] for p in eligible[i + 1]} for i in range(n)]
    assert s.optimal
    assert s.makespan == pytest.approx(
        brute_force_makespan(n, deps, [eligible[i + 1] for i in range(n)], dur)
    )


@pytest.mark.parametrize("seed", range(10))
def test_large_schedules_are_valid_and_within_the_sum(seed):
    rng = random.Random(100 + seed)
    tree, kitchen = random_tree(rng, rng.randint(30, 120), ("r1", "r2", "r3", "h"), width=6)
    table = {i: float(rng.randint(1, 20)) for i in range(len(tree.steps))}
    duration = lambda i, step, p: table[i]  # noqa: E731
    s = schedule(tree, kitchen=kitchen, durations=duration)
    assert s.method == "list" or s.optimal
    simulate(tree, kitchen, s, duration)
    assert s.makespan <= s.sequential == pytest.approx(sum(table.values()))


@pytest.mark.parametrize("seed", range(10))
def test_makespan_is_the_critical_path_when_performers_are_plenty(seed):
    rng = random.Random(200 + seed)
    tree, kitchen = random_tree(rng, rng.randint(5, 80), width=4)
    pool = [f"robot {k}" for k in range(len(tree.steps))]
    table = {i: float(rng.randint(1, 30)) for i in range(len(tree.steps))}
    duration = lambda i, step, p: table[i]  # noqa: E731
    s = schedule(tree, kitchen=kitchen, durations=duration, performers=pool)
    simulate(tree, kitchen, s, duration)
    assert s.makespan == pytest.approx(s.critical_path)
    assert s.optimal


def test_dependencies_are_objects_passing_and_the_hook_adds_rules():
    a, b, c, d = (Node(x) for x in "abcd")
    steps = [
        Step(1, "cut", (a,), (b,), 1.0),
        Step(2, "pour", (a,), (c,), 1.0, "human"),
        Step(3, "mix", (b, c), (d,), 1.0),
    ]
    assert dependencies(steps, [a]) == {(0, 2), (1, 2)}
    # an object the kitchen holds already passes from no step
    assert dependencies(steps, [a, b]) == {(1, 2)}
    # an item that never runs out (plan_kitchen gives them so) is held like any other
    assert dependencies(steps, [a, Unlimited(b)]) == {(1, 2)}
    assert schedule(TaskTree(d, tuple(steps)), kitchen=[Unlimited(a)], durations=5).makespan == 10.0
    tree = TaskTree(d, tuple(steps))
    free = schedule(tree, kitchen=[a], durations=5)
    assert (free.slots[0].start, free.slots[1].start) == (0.0, 0.0)

    def knife_rule(steps, kitchen, level):  # e.g. the state-change rule
        return {(0, 1)}

    ruled = schedule(tree, kitchen=[a], durations=5, rules=[passes_object, knife_rule])
    assert ruled.slots[1].start == pytest.approx(ruled.slots[0].end)
    assert (1, 2) in ruled.dependencies and ruled.makespan == 15.0
    with pytest.raises(ValueError, match="i < j"):
        schedule(tree, kitchen=[a], rules=[lambda s, k, lv: {(2, 0)}])


def test_bad_durations_and_empty_plans():
    a, b = Node("a"), Node("b")
    tree = TaskTree(b, (Step(1, "cut", (a,), (b,), 1.0),))
    with pytest.raises(ValueError, match="duration"):
        schedule(tree, kitchen=[a], durations=lambda i, s, p: -1)
    empty = schedule(TaskTree(a), kitchen=[a])
    assert (empty.makespan, empty.critical_path, empty.slots) == (0.0, 0.0, ())
    assert schedule(tree, kitchen=[a]).makespan == DEFAULT_DURATION


@pytest.fixture
def tea():
    kb = KnowledgeBase([WEIGHTED])
    goal = read_goals(WEIGHTED / "tea_goal.json")[0][0]
    kitchen = read_objects(WEIGHTED / "tea_kitchen.json")
    yield kb, goal, kitchen
    kb.close()


def test_tea_with_a_human_runs_in_parallel_and_durations_come_from_profiles(tea, tmp_path):
    kb, goal, kitchen = tea
    (tmp_path / "fast.tsv").write_text(
        "motion\trate\tduration\npour\t0.9\t4\npour\tkettle\t0.01\t9\n*\t0.5\t6\n"
    )
    robot = load_profile(kb, tmp_path / "fast.tsv")
    tree = retrieve(kb, goal, kitchen, robot="nao" if False else robot, human_steps=4)
    durations = plan_durations(kb, tree, {"robot": robot, "human": None}, default=7)
    for i, step in enumerate(tree.steps):
        d = durations(i, step, "robot")
        labels = {n.label for n in (*step.inputs, *step.outputs)}
        want = (
            9 if step.motion == "pour" and "kettle" in labels else 4 if step.motion == "pour" else 6
        )
        assert d == want
        assert durations(i, step, "human") == 7  # the tea FOON has no times
    from foonlogic.execution import plan_kitchen

    k = plan_kitchen(tree, kitchen)
    s = schedule(tree, kitchen=k, durations=durations)
    simulate(tree, k, s, durations)
    assert s.makespan < s.sequential
    assert {x.performer for x in s.slots} == {"robot", "human"}
    assert s.optimal and s.makespan == pytest.approx(s.lower_bound)


def test_foon_times_give_durations(sample_dir):
    kb = KnowledgeBase([sample_dir])
    try:
        timed = [u for u in kb.units() if u.time and ":" in u.time[0] and ":" in u.time[1]]
        u = timed[0]
        to_s = lambda t: sum(int(x) * 60**k for k, x in enumerate(reversed(t.split(":"))))  # noqa: E731
        tree = TaskTree(u.outputs[0], (Step(u.id, u.motion, u.inputs, u.outputs, 1.0),))
        d = plan_durations(kb, tree)(0, tree.steps[0], "robot")
        want = to_s(u.time[1]) - to_s(u.time[0])
        assert d == (want if want > 0 else DEFAULT_DURATION)
    finally:
        kb.close()


def test_cli_schedule_prints_json_and_plots(tmp_path, capsys):
    out = tmp_path / "gantt.png"
    code = main(
        [
            "schedule",
            "--foon",
            str(WEIGHTED),
            "--goal",
            str(WEIGHTED / "tea_goal.json"),
            "--kitchen",
            str(WEIGHTED / "tea_kitchen.json"),
            "--robot",
            "nao",
            "--human-steps",
            "4",
            "--plot",
            str(out),
            "--json",
        ]
    )
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    sched = data["schedule"]
    assert len(sched["steps"]) == len(data["plan"]["steps"]) == 8
    assert sched["makespan"] < sched["sequential"]
    assert sched["critical_path"] <= sched["makespan"]
    assert {s["performer"] for s in sched["steps"]} == {"robot", "human"}
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    code = main(
        [
            "schedule",
            "--foon",
            str(WEIGHTED),
            "--goal",
            str(WEIGHTED / "tea_goal.json"),
            "--kitchen",
            str(WEIGHTED / "tea_kitchen.json"),
            "--robot",
            "nao",
        ]
    )
    text = capsys.readouterr().out
    assert code == 0 and "makespan" in text and "critical path" in text
    code = main(
        [
            "schedule",
            "--foon",
            str(WEIGHTED),
            "--goal",
            str(WEIGHTED / "tea_goal.json"),
            "--kitchen",
            "[]",
        ]
    )
    assert code == 2


def test_plot_refuses_a_folder(tmp_path):
    a, b = Node("a"), Node("b")
    s = schedule(TaskTree(b, (Step(1, "cut", (a,), (b,), 1.0),)), kitchen=[a])
    from foonlogic.output import OutputError

    with pytest.raises(OutputError, match="it is a folder"):  # the rules of foonlogic.output
        plot_schedule(s, tmp_path)
    plot_schedule(s, tmp_path / "x.png")
    assert (tmp_path / "x.png").stat().st_size > 0
