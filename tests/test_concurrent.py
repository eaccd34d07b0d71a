"""Concurrent execution (``foonlogic.execution.execute_parallel``, ``execute --parallel``).

Every run is checked by an independent replay of its recorded attempts
(:func:`check_events`): the attempts in time order on a kitchen of counted
objects, written here from the rules of docs/semantics.md and not from
the code under test; an attempt may start only when every input is
present, never on a performer busy with another one, and it lasts its
duration.  Toy plans need no FOON (the semantics are asked of the
process's empty knowledge base, through the bridge under test).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from foonlogic.cli import main
from foonlogic.dependencies import dependencies, passes_object, state_changes
from foonlogic.execution import (
    HandOverPolicy,
    RetryPolicy,
    SimulatedRobot,
    execute,
    execute_parallel,
)
from foonlogic.kb import EXAMPLES
from foonlogic.model import Step, TaskTree
from foonlogic.objects_io import Unlimited
from foonlogic.recordings import read_recording
from foonlogic.schedule import schedule
from foonlogic.viz.rerun import default_blueprint, file_recording

sys.path.insert(0, str(Path(__file__).resolve().parent))
from toy_plans import Scripted, node  # noqa: E402

WEIGHTED = EXAMPLES / "weighted"


# -- the independent check --------------------------------------------------------


def _changed(step: Step, level: int = 3) -> set:
    """Inputs a step changes (docs/semantics.md): its label is among the outputs, itself is not."""
    outs = {n.key(level) for n in step.outputs}
    labels = {n.label for n in step.outputs}
    return {n.key(level) for n in step.inputs if n.key(level) not in outs and n.label in labels}


def check_events(tree: TaskTree, kitchen, report, duration) -> None:
    """Replay the attempts of ``report`` in time order; fail if one could not have happened."""
    level = tree.level
    count: dict = {}
    for item in kitchen:
        key = (item.as_node() if isinstance(item, Unlimited) else item).key(level)
        count[key] = None if isinstance(item, Unlimited) else (count.get(key) or 0) + 1
    attempts = [a for s in report.steps for a in s.tries]
    assert all(a.start is not None and a.end is not None for a in attempts)
    events = []  # (time, 0: end before 1: start, attempt)
    for a in attempts:
        events += [(a.end, 0, a.step, a), (a.start, 1, a.step, a)]
    busy: dict[str, object] = {}
    for t, kind, _, a in sorted(events, key=lambda e: e[:3]):
        step = tree.steps[a.step - 1]
        gone = _changed(step, level)
        if kind == 1:  # a start
            assert busy.get(a.performer) is None, (
                f"{a.performer} starts step {a.step} at {t} while busy with {busy[a.performer]}"
            )
            busy[a.performer] = a.step
            assert a.end - a.start == pytest.approx(duration(a.step - 1, step, a.performer))
            for key in {n.key(level) for n in step.inputs}:
                assert key not in count or count[key] is None or count[key] > 0, (
                    f"step {a.step} starts at {t} without {key}"
                )
                assert key in count, f"step {a.step} starts at {t} without {key}"
                if key in gone and count[key] is not None:
                    count[key] -= 1
        else:  # an end
            busy[a.performer] = None
            if a.outcome == "done":
                ins = {n.key(level) for n in step.inputs}
                for n in step.outputs:
                    k = n.key(level)
                    if k not in ins:
                        count[k] = None if count.get(k, 0) is None else (count.get(k) or 0) + 1
            else:  # the objects it held are back
                for key in gone:
                    if key not in count or count[key] is not None:
                        count[key] = (count.get(key) or 0) + 1
            for key in [k for k, v in count.items() if v == 0]:
                del count[key]


# -- toy plans --------------------------------------------------------------------


def two_dishes():
    """Two independent dishes and a tray that takes both: 5 steps for robots a, b, c."""
    rice, rice2, rice3 = node("rice", "raw"), node("rice", "washed"), node("rice", "cooked")
    egg, egg2, egg3 = node("egg", "whole"), node("egg", "beaten"), node("egg", "fried")
    tray, full = node("tray", "empty"), node("tray", "full")
    steps = (
        Step(1, "wash", (rice,), (rice2,), 0.9, "a"),
        Step(2, "beat", (egg,), (egg2,), 0.9, "b"),
        Step(3, "boil", (rice2,), (rice3,), 0.9, "a"),
        Step(4, "fry", (egg2,), (egg3,), 0.9, "b"),
        Step(5, "serve", (rice3, egg3, tray), (full,), 0.9, "c"),
    )
    return TaskTree(full, steps), [rice, egg, tray]


DURATIONS = {
    "wash": 4,
    "beat": 3,
    "boil": 10,
    "fry": 6,
    "serve": 2,
    "slice": 5,
    "spread": 3,
    "mix": 2,
}


def duration(i, step, performer):
    return float(DURATIONS[step.motion]) * (1.5 if performer == "c" else 1.0)


def robots(seed=0, **kw):
    return {p: SimulatedRobot(seed + k, performer=p, **kw) for k, p in enumerate("abc")}


def test_parallel_run_is_shorter_than_the_sum_and_follows_the_plan():
    tree, kitchen = two_dishes()
    report = execute_parallel(
        tree, kitchen, executors=robots(rates=lambda s: 1.0), durations=duration
    )
    assert report.status == "done" and report.goal_made
    check_events(tree, kitchen, report, duration)
    t = report.timing
    assert t.makespan == pytest.approx(14.0 + 3.0)  # wash+boil, then serve by c (2 x 1.5)
    assert t.makespan < t.planned.sequential == pytest.approx(4 + 3 + 10 + 6 + 3)
    assert t.replans == ()
    # no failures: every step started and ended when planned
    for s in report.steps:
        slot = t.planned.slots[s.step - 1]
        assert (s.tries[-1].start, s.tries[-1].end, s.performer) == (
            slot.start,
            slot.end,
            slot.performer,
        )
    assert {a.performer for s in report.steps for a in s.tries} == {"a", "b", "c"}
    start = {s.step: s.tries[0].start for s in report.steps}
    assert start[1] == start[2] == 0.0  # two performers at once


@pytest.mark.parametrize("seed", range(6))
def test_seeded_runs_repeat_and_respect_dependencies(seed):
    tree, kitchen = two_dishes()

    def run():
        return execute_parallel(
            tree, kitchen, executors=robots(seed), policy=RetryPolicy(5), durations=duration
        )

    first, again = run(), run()
    assert first == again
    check_events(tree, kitchen, first, duration)
    fails = sum(1 for s in first.steps for a in s.tries if a.outcome == "failed")
    assert first.status == "done"  # 6 failures in a row at rate 0.9 do not happen here
    assert sum(len(r.steps) for r in first.timing.replans) == fails


def test_a_retry_moves_the_step_and_replans_the_rest():
    tree, kitchen = two_dishes()
    ex = robots(rates=lambda s: 1.0)
    ex["a"] = Scripted(["done", "failed", "done"])  # boil fails once
    ex["a"].performer = "a"
    report = execute_parallel(
        tree, kitchen, executors=ex, policy=RetryPolicy(1), durations=duration
    )
    assert report.status == "done"
    check_events(tree, kitchen, report, duration)
    boil = next(s for s in report.steps if s.motion == "boil")
    assert [(a.outcome, a.start, a.end) for a in boil.tries] == [
        ("failed", 4.0, 14.0),
        ("done", 14.0, 24.0),
    ]
    (replan,) = report.timing.replans
    assert replan.time == 14.0 and replan.steps == (3,) and "retried" in replan.reason
    serve = next(s for s in report.steps if s.motion == "serve")
    assert serve.tries[0].start == 24.0  # it waited for the second boil
    assert replan.schedule.slots[4].start == 24.0  # and the re-plan said so
    assert report.timing.makespan == 27.0 > report.timing.planned.makespan


def test_a_hand_over_moves_the_step_to_another_lane_and_replans():
    tree, kitchen = two_dishes()
    ex = robots(rates=lambda s: 1.0)
    ex["b"] = Scripted(["done", "failed"])  # fry fails: c takes it over
    ex["b"].performer = "b"
    report = execute_parallel(
        tree, kitchen, executors=ex, policy=HandOverPolicy(0, "c"), durations=duration
    )
    assert report.status == "done" and report.goal_made
    check_events(tree, kitchen, report, duration)
    fry = next(s for s in report.steps if s.motion == "fry")
    assert (fry.planned_performer, fry.performer) == ("b", "c") and fry.handed_over
    assert [(a.performer, a.start, a.end) for a in fry.tries] == [("b", 3.0, 9.0), ("c", 9.0, 18.0)]
    (replan,) = report.timing.replans
    assert replan.time == 9.0 and "handed from b to c" in replan.reason
    assert replan.schedule.slots[3].performer == "c"
    assert report.decisions[0].action == "handover"


def test_an_abort_lets_running_steps_end_and_starts_nothing_more():
    tree, kitchen = two_dishes()
    ex = robots(rates=lambda s: 1.0)
    ex["b"] = Scripted(["failed"])
    ex["b"].performer = "b"
    report = execute_parallel(
        tree, kitchen, executors=ex, policy=RetryPolicy(0), durations=duration
    )
    assert report.status == "aborted" and not report.goal_made
    check_events(tree, kitchen, report, duration)
    done = {s.motion for s in report.steps if s.outcome == "done"}
    assert done == {"wash"}  # wash (0-4) ended; beat failed at 3
    left = {(s.motion, s.why) for s in report.left}
    assert left >= {("beat", "failed"), ("serve", "not reached")}


# -- the state semantics ------------------------------------------------------------

CLEAN, DIRTY = node("knife", "clean"), node("knife", "dirty")
TOMATO, SLICED = node("tomato", "whole"), node("tomato", "sliced")
ONION, CHOPPED = node("onion", "whole"), node("onion", "sliced")
BREAD, BUTTERED = node("bread", "plain"), node("bread", "buttered")
SALAD = node("salad", "mixed")


def knife_plan():
    """Slice the tomato (a), wash the knife (b), slice the onion (c), mix (a)."""
    steps = (
        Step(1, "slice", (TOMATO, CLEAN), (SLICED, DIRTY), 1.0, "a"),
        Step(2, "wash", (DIRTY,), (CLEAN,), 1.0, "b"),
        Step(3, "slice", (ONION, CLEAN), (CHOPPED, DIRTY), 1.0, "c"),
        Step(4, "mix", (SLICED, CHOPPED), (SALAD,), 1.0, "a"),
    )
    return TaskTree(SALAD, steps)


def test_a_changed_knife_makes_the_next_slice_wait_for_the_wash():
    tree = knife_plan()
    kitchen = [TOMATO, ONION, CLEAN]
    deps = dependencies(tree.steps, kitchen)
    assert (1, 2) in deps and (0, 1) in deps  # slice onion waits for the wash
    assert (1, 2) not in passes_object(tree.steps, kitchen)  # the grow-only rule misses it
    report = execute_parallel(
        tree,
        kitchen,
        executors=robots(rates=lambda s: 1.0),
        durations=lambda i, s, p: float(DURATIONS.get(s.motion, 4)),
    )
    assert report.status == "done"
    check_events(tree, kitchen, report, lambda i, s, p: float(DURATIONS.get(s.motion, 4)))
    start = {s.step: s.tries[0].start for s in report.steps}
    assert start[3] == 5.0 + 4.0  # slice (5 s), then wash (4 s)
    # with two knives the onion is sliced at once, beside the tomato
    two = execute_parallel(
        tree,
        [*kitchen, CLEAN],
        executors=robots(rates=lambda s: 1.0),
        durations=lambda i, s, p: float(DURATIONS.get(s.motion, 4)),
    )
    check_events(tree, [*kitchen, CLEAN], two, lambda i, s, p: float(DURATIONS.get(s.motion, 4)))
    assert {s.step: s.tries[0].start for s in two.steps}[3] == 0.0
    assert two.timing.makespan < report.timing.makespan


def test_a_step_that_changes_an_object_waits_for_those_that_need_it_as_it_was():
    spread = Step(1, "spread", (BREAD, CLEAN), (BUTTERED,), 1.0, "a")  # keeps the knife
    slice_ = Step(2, "slice", (TOMATO, CLEAN), (SLICED, DIRTY), 1.0, "b")  # dirties it
    tree = TaskTree(SLICED, (spread, slice_))
    kitchen = [BREAD, TOMATO, CLEAN]
    assert state_changes(tree.steps, kitchen) == {(0, 1)}
    report = execute_parallel(tree, kitchen, executors=robots(), durations=DURATIONS)
    assert report.status == "done"
    starts = {s.step: s.tries[0].start for s in report.steps}
    assert starts[2] == 3.0  # after the spreading
    # an unlimited knife ties nothing
    assert state_changes(tree.steps, [BREAD, TOMATO, Unlimited(CLEAN)]) == set()
    free = execute_parallel(
        tree, [BREAD, TOMATO, Unlimited(CLEAN)], executors=robots(), durations=DURATIONS
    )
    assert {s.step: s.tries[0].start for s in free.steps} == {1: 0.0, 2: 0.0}


def test_the_scheduler_uses_the_state_rule_by_default():
    tree = knife_plan()
    s = schedule(tree, kitchen=[TOMATO, ONION, CLEAN], durations=DURATIONS)
    assert s.slots[2].start >= s.slots[1].end
    loose = schedule(
        tree, kitchen=[TOMATO, ONION, CLEAN], durations=DURATIONS, rules=[passes_object]
    )
    assert loose.slots[2].start == 0.0


@pytest.mark.parametrize("level", [1, 2, 3])
def test_the_state_rule_reads_the_semantics_as_step_effects_does(kb, level):
    from foonlogic.dependencies import _effect_keys
    from foonlogic.semantics import step_effects

    steps = [Step(u.id, u.motion, u.inputs, u.outputs, 1.0) for u in kb.units(3)]
    assert len(steps) > 10
    slow = step_effects([(s.inputs, s.outputs) for s in steps], level=level)
    assert _effect_keys(steps, level, None) == [
        (
            [n.key(level) for n in e.needs],
            {a.key(level) for a, _ in e.changes},
            [n.key(level) for n in e.adds],
        )
        for e in slow
    ]
    assert any(e.changes for e in slow) == (level > 1)  # level 1: labels only, none change


def test_replanning_keeps_fixed_steps_and_starts_nothing_before_now():
    tree, kitchen = two_dishes()
    fixed = {1: ("a", 0.0, 4.0), 2: ("b", 0.0, 3.0), 3: ("a", 4.0, 14.0)}
    s = schedule(tree, kitchen=kitchen, durations=duration, fixed=fixed, now=9.0)
    assert [(x.start, x.end) for x in s.slots[:3]] == [(0.0, 4.0), (0.0, 3.0), (4.0, 14.0)]
    assert s.slots[3].start == 9.0 and s.slots[4].start == 15.0
    assert s.optimal and s.makespan == 18.0
    with pytest.raises(ValueError, match="fixed step 9"):
        schedule(tree, kitchen=kitchen, fixed={9: ("a", 0.0, 1.0)})


def test_the_sequential_runner_is_unchanged_by_a_parallel_plan():
    tree, kitchen = two_dishes()
    seq = execute(tree, kitchen, executors=robots(rates=lambda s: 1.0))
    assert seq.timing is None and [s.step for s in seq.steps] == [1, 2, 3, 4, 5]
    assert all(a.start is None for s in seq.steps for a in s.tries)
    assert "timing" not in seq.to_json()


# -- recordings ------------------------------------------------------------------


def test_a_recording_has_one_lane_per_performer_and_reads_back(tmp_path):
    tree, kitchen = two_dishes()
    ex = robots(rates=lambda s: 1.0)
    ex["b"] = Scripted(["done", "failed"])
    ex["b"].performer = "b"
    path = tmp_path / "run.rrd"
    with file_recording(path, blueprint=default_blueprint(["a", "b", "c"])) as rec:
        report = execute_parallel(
            tree,
            kitchen,
            executors=ex,
            policy=HandOverPolicy(0, "c"),
            durations=duration,
            recording=rec,
            performers=["a", "b", "c"],
        )
    back = read_recording(path)
    assert back.report == report
    assert back.report.timing == report.timing and len(back.report.timing.replans) == 1
    assert back.properties["parallel"] is True
    assert [lane.performer for lane in back.lanes] == ["a", "b", "c"]
    for lane in back.lanes:
        mine = [a for s in report.steps for a in s.tries if a.performer == lane.performer]
        assert sorted(
            (e.step, e.attempt, e.outcome, e.start, e.end) for e in lane.entries
        ) == sorted((a.step, a.attempt, a.outcome, a.start, a.end) for a in mine)
        assert lane.planned == report.timing.planned.lane(lane.performer)
        for e in lane.entries:  # the plan in force when it started
            slot = report.timing.planned_slot(e.step, e.start)
            assert (e.planned_start, e.planned_end) == (slot.start, slot.end)
    assert back.timeline == "clock"
    assert {(k, n) for k, n, _ in back.views} >= {
        ("TimeSeries", "lane: a"),
        ("TimeSeries", "lane: c"),
    }
    data = back.to_json()["timing"]
    assert data["makespan"] == report.timing.makespan
    assert set(data["lanes"]) == {"a", "b", "c"}
    assert any("re-planned at 9 s" in line for line in back.log)


def test_a_recording_of_a_run_step_by_step_has_no_lanes(tmp_path):
    tree, kitchen = two_dishes()
    path = tmp_path / "seq.rrd"
    with file_recording(path) as rec:
        execute(tree, kitchen, executors=robots(rates=lambda s: 1.0), recording=rec)
    back = read_recording(path)
    assert back.lanes == () and back.report.timing is None and back.timeline == "step"


# -- the command line ----------------------------------------------------------------


def _tea(*args):
    return [
        "--foon",
        str(WEIGHTED),
        "--goal",
        str(WEIGHTED / "tea_goal.json"),
        "--kitchen",
        str(WEIGHTED / "tea_kitchen.json"),
        *args,
    ]


def test_cli_execute_parallel_with_a_team(tmp_path, capsys):
    a = tmp_path / "arm.tsv"
    a.write_text("motion\trate\tduration\n*\t0.9\t5\n")
    b = tmp_path / "cart.tsv"
    b.write_text("motion\trate\tduration\n*\t0.8\t4\npour\t0.95\t4\n")
    log = tmp_path / "run.rrd"
    code = main(
        [
            "execute",
            *_tea(
                "--robot",
                str(a),
                "--robot",
                str(b),
                "--human-steps",
                "2",
                "--parallel",
                "--seed",
                "3",
                "--log",
                str(log),
                "--retries",
                "3",
                "--on-failure",
                "retry",
                "--json",
            ),
        ]
    )
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    assert data["status"] == "done"
    t = data["timing"]
    assert t["makespan"] >= t["planned_makespan"] - 1e-9
    assert set(t["performers"]) >= {"arm", "cart", "human"}
    assert t["planned"]["makespan"] < t["one_after_another"]  # steps ran in parallel
    back = read_recording(log)
    assert back.report.to_json()["timing"] == t
    assert {lane.performer for lane in back.lanes} == set(t["performers"])
    assert main(["log", "summary", str(log)]) == 0
    out = capsys.readouterr().out
    assert "clock: makespan" in out and "planned (s)" in out


def test_cli_parallel_help_and_sequential_default(capsys):
    with pytest.raises(SystemExit):
        main(["execute", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert "--parallel" in out and "re-plans the rest" in out
