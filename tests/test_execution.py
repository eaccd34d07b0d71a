"""Executing task trees: executors, failure policies, the kitchen and the runner.

Toy trees built here (no Prolog needed), in the spirit of pyperplan's
dummy tasks; they run the same under both bridges.
"""

from __future__ import annotations

import io
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from foonlogic.execution import (
    AbortPolicy,
    ExecutionError,
    HandOverPolicy,
    Instruction,
    InteractionClosed,
    InteractiveHuman,
    Kitchen,
    RetryPolicy,
    ScriptedHuman,
    SimulatedRobot,
    execute,
    human_rate,
    leaf_inputs,
    make_policy,
    plan_kitchen,
)
from foonlogic.model import Node, State, Step, TaskTree
from foonlogic.objects_io import CourseObject

sys.path.insert(0, str(Path(__file__).resolve().parent))
from toy_plans import (  # noqa: E402
    GLASS,
    GLASS_FULL,
    HALVED,
    JUICE_IN,
    KITCHEN,
    KNIFE,
    SQUEEZER,
    SUGAR,
    SWEET,
    WHOLE,
    Scripted,
    juice_tree,
    node,
    summary,
)

# -- executors ----------------------------------------------------------------


def test_simulated_robot_same_seed_same_outcomes():
    step = Step(1, "pour", (WHOLE,), (HALVED,), 0.5)
    ins = Instruction(step, 1, 1, "robot", 1)
    robot1, robot2 = SimulatedRobot(42), SimulatedRobot(42)
    a = [robot1.perform(ins) for _ in range(50)]
    b = [robot2.perform(ins) for _ in range(50)]
    assert a == b
    assert 10 < a.count("done") < 40  # a fair coin, not a constant


def test_simulated_robot_follows_the_rate():
    step = Step(1, "pour", (WHOLE,), (HALVED,), 0.8)
    robot = SimulatedRobot(np.random.default_rng(3))
    outcomes = [robot.perform(Instruction(step, 1, 1, "robot", 1)) for _ in range(2000)]
    assert outcomes.count("done") / 2000 == pytest.approx(0.8, abs=0.04)
    never = Step(1, "pour", (WHOLE,), (HALVED,), 0.0)
    assert {robot.perform(Instruction(never, 1, 1, "robot", 1)) for _ in range(50)} == {"failed"}


def test_scripted_human_script_then_rate():
    step = Step(1, "pour", (WHOLE,), (HALVED,), 0.1)
    human = ScriptedHuman(outcomes=["failed", "skipped"])
    ins = Instruction(step, 1, 1, "human", 1)
    assert [human.perform(ins) for _ in range(4)] == ["failed", "skipped", "done", "done"]
    clumsy = ScriptedHuman(0.0)
    assert clumsy.perform(ins) == "failed"
    with pytest.raises(ValueError, match="between 0 and 1"):
        ScriptedHuman(1.5)
    with pytest.raises(ValueError, match="outcome"):
        ScriptedHuman(outcomes=["maybe"])


def test_instruction_names_motion_and_objects_before_and_after():
    step = Step(12, "squeeze", (HALVED, SQUEEZER), (JUICE_IN,), 0.5, "human", active=(HALVED,))
    ins = Instruction(step, 2, 4, "human", 2)
    assert ins.active == ("orange",)
    text = ins.text()
    assert "step 2 of 4: squeeze (attempt 2)" in text
    before, after = text.split("after:")
    assert "orange [halved]  (moves)" in before and "squeezer [empty]" in before
    assert "squeezer [contains] {orange juice}" in after


# -- interactive human --------------------------------------------------------


def _ask(answers: str):
    step = Step(12, "squeeze", (HALVED, SQUEEZER), (JUICE_IN,), 0.5, "human")
    out = io.StringIO()
    human = InteractiveHuman(io.StringIO(answers), out)
    return human, Instruction(step, 2, 4, "human", 1), out


@pytest.mark.parametrize(
    "answers, outcome",
    [
        ("done\n", "done"),
        ("  F \n", "failed"),
        ("skip\n", "skipped"),
        ("S\n", "skipped"),
    ],
)
def test_interactive_human_answers(answers, outcome):
    human, ins, out = _ask(answers)
    assert human.perform(ins) == outcome
    assert "Please do step 2 of 4: squeeze" in out.getvalue()
    assert out.getvalue().count(InteractiveHuman.prompt) == 1


def test_interactive_human_asks_again_after_invalid_answers():
    human, ins, out = _ask("maybe\nfinished\ndone\n")
    assert human.perform(ins) == "done"
    text = out.getvalue()
    assert text.count(InteractiveHuman.prompt) == 3
    assert "please answer done, failed or skip (not 'maybe')" in text
    assert "(not 'finished')" in text


def test_interactive_human_not_at_a_terminal_gets_three_tries():
    human, ins, out = _ask("maybe\n\nfinished\ndone\n")  # done comes too late
    with pytest.raises(
        InteractionClosed,
        match=r"step 2 \(squeeze\) after 3 tries \(the input "
        r"is not a terminal\)",
    ):
        human.perform(ins)
    assert out.getvalue().count(InteractiveHuman.prompt) == 3


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_interactive_human_at_a_terminal_gets_more_tries():
    _, ins, _ = _ask("")
    human = InteractiveHuman(_Terminal("maybe\n\nfinished\ndone\n"), io.StringIO())
    assert human.perform(ins) == "done"
    endless = InteractiveHuman(_Terminal("what\n" * 50), io.StringIO())
    with pytest.raises(InteractionClosed, match=f"after {InteractiveHuman.TERMINAL_TRIES} tries:"):
        endless.perform(ins)


def test_interactive_human_reads_a_long_line_in_bounded_pieces():
    human, ins, out = _ask("x" * 10_000_000)  # no line end at all
    with pytest.raises(InteractionClosed, match="after 3 tries"):
        human.perform(ins)
    assert len(out.getvalue()) < 5_000  # each refusal quotes a little


def test_interactive_human_end_of_input():
    human, ins, _ = _ask("what\n")
    with pytest.raises(InteractionClosed, match="step 2 .*input closed"):
        human.perform(ins)


def test_interactive_run_through_its_prompt():
    tree = juice_tree(rates=(1.0, 1.0, 1.0, 1.0))
    out = io.StringIO()
    human = InteractiveHuman(io.StringIO("no idea\nfailed\ndone\n"), out)
    report = execute(
        tree, KITCHEN, robot=SimulatedRobot(0), human=human, policy=make_policy("human", retries=1)
    )
    assert report.status == "done"
    squeeze = report.steps[1]
    assert (squeeze.performer, squeeze.attempts, squeeze.outcome) == ("human", 2, "done")
    assert [d.action for d in report.decisions] == ["retry"]
    assert out.getvalue().count("Please do step 2 of 4: squeeze") == 2


# -- kitchen --------------------------------------------------------------------


def test_kitchen_replaces_changed_inputs_and_keeps_tools():
    k = Kitchen(KITCHEN)
    added, removed = k.apply(Step(11, "cut", (WHOLE, KNIFE), (HALVED, KNIFE), 1.0))
    assert added == (HALVED,) and removed == (WHOLE,)
    assert k.has(HALVED) and k.has(KNIFE) and not k.has(WHOLE)


def test_kitchen_compares_at_the_tree_level():
    k = Kitchen([node("orange", "whole")], level=1)
    assert k.has(node("orange", "halved"))
    assert not Kitchen([node("orange", "whole")], level=2).has(node("orange", "halved"))


# -- the runner -----------------------------------------------------------------


def test_all_done_updates_the_kitchen_and_makes_the_goal():
    report = execute(juice_tree(rates=(1, 1, 1, 1)), KITCHEN, robot=SimulatedRobot(0))
    assert report.status == "done" and report.reason == "" and report.goal_made
    assert summary(report) == [
        (1, "cut", "robot", 1, "done"),
        (2, "squeeze", "human", 1, "done"),
        (3, "pour", "robot", 1, "done"),
        (4, "mix", "robot", 1, "done"),
    ]
    # the squeezer is emptied again by pouring: it comes back, as made by step 3
    assert report.made == (HALVED, JUICE_IN, SQUEEZER, GLASS_FULL, SWEET)
    assert report.left == ()
    assert report.performed_by == {"robot": 3, "human": 1}


@pytest.mark.parametrize("seed", [0, 1, 7, 2024])
def test_same_seed_same_run(seed):
    def run():
        return execute(
            juice_tree(),
            KITCHEN,
            robot=SimulatedRobot(seed),
            policy=make_policy("retry", retries=4),
        ).to_json()

    assert run() == run()


def test_seed_matters():
    runs = {
        tuple(
            map(
                tuple,
                (
                    s.values()
                    for s in execute(
                        juice_tree(),
                        KITCHEN,
                        robot=SimulatedRobot(seed),
                        policy=make_policy("retry", 6),
                    ).to_json()["steps"]
                ),
            )
        )
        for seed in range(12)
    }
    assert len(runs) > 1


def test_a_step_starts_only_when_its_inputs_are_present():
    tree = juice_tree(rates=(1, 1, 1, 1))
    shuffled = TaskTree(tree.goal, (tree.steps[2], tree.steps[0], tree.steps[3], tree.steps[1]))
    robot, human = Scripted([]), ScriptedHuman()
    report = execute(shuffled, KITCHEN, robot=robot, human=human)
    assert report.status == "done"
    assert [s.motion for s in report.steps] == ["cut", "squeeze", "pour", "mix"]
    assert [s.step for s in report.steps] == [2, 4, 1, 3]


def test_blocked_step_is_never_started():
    robot = Scripted([])
    report = execute(juice_tree(rates=(1, 1, 1, 1)), [WHOLE, KNIFE, GLASS, SUGAR], robot=robot)
    assert report.status == "aborted"
    assert "step 2 (squeeze) cannot start: not in the kitchen: squeezer [empty]" == report.reason
    assert [i.step.motion for i in robot.seen] == ["cut"]
    assert [(s.step, s.motion, s.why) for s in report.left] == [
        (2, "squeeze", "blocked"),
        (3, "pour", "blocked"),
        (4, "mix", "blocked"),
    ]
    assert report.made == (HALVED,) and not report.goal_made


def test_retry_then_succeed():
    robot = Scripted(["failed", "failed", "done"])
    report = execute(juice_tree(), KITCHEN, robot=robot, policy=RetryPolicy(2))
    assert report.status == "done"
    assert summary(report)[0] == (1, "cut", "robot", 3, "done")
    assert [(d.step, d.attempt, d.action) for d in report.decisions] == [
        (1, 1, "retry"),
        (1, 2, "retry"),
    ]


def test_retries_used_up_abort():
    robot = Scripted(["failed"] * 3)
    report = execute(juice_tree(), KITCHEN, robot=robot, policy=RetryPolicy(2))
    assert report.status == "aborted"
    assert report.reason == "robot failed cut after 3 attempts"
    assert [d.action for d in report.decisions] == ["retry", "retry", "abort"]
    assert [(s.step, s.why) for s in report.left] == [
        (1, "failed"),
        (2, "not reached"),
        (3, "not reached"),
        (4, "not reached"),
    ]
    assert report.made == ()


def test_hand_over_to_the_human():
    tree = juice_tree(rates=(0.0, 1.0, 1.0, 1.0))  # the robot cannot cut at all
    report = execute(tree, KITCHEN, robot=SimulatedRobot(5), policy=HandOverPolicy(retries=1))
    assert report.status == "done"
    cut = report.steps[0]
    assert (cut.planned_performer, cut.performer, cut.attempts, cut.outcome) == (
        "robot",
        "human",
        3,
        "done",
    )
    assert cut.handed_over
    assert [(t.performer, t.attempt, t.outcome) for t in cut.tries] == [
        ("robot", 1, "failed"),
        ("robot", 2, "failed"),
        ("human", 1, "done"),
    ]
    assert [(d.action, d.to) for d in report.decisions] == [("retry", None), ("handover", "human")]
    assert report.performed_by == {"human": 2, "robot": 2}


def test_hand_over_and_the_human_fails_too():
    tree = juice_tree(rates=(0.0, 1.0, 1.0, 1.0))
    report = execute(
        tree,
        KITCHEN,
        robot=SimulatedRobot(5),
        human=ScriptedHuman(0.0),
        policy=HandOverPolicy(retries=0),
    )
    assert report.status == "aborted"
    assert [(d.performer, d.action) for d in report.decisions] == [
        ("robot", "handover"),
        ("human", "abort"),
    ]
    assert report.left[0].performer == "human" and report.left[0].why == "failed"


def test_abort_reports_what_was_made_and_what_is_left():
    robot = Scripted(["done", "failed"])
    report = execute(juice_tree(), KITCHEN, robot=robot, policy=AbortPolicy())
    assert report.status == "aborted"
    assert summary(report) == [
        (1, "cut", "robot", 1, "done"),
        (2, "squeeze", "human", 1, "done"),
        (3, "pour", "robot", 1, "failed"),
    ]
    assert report.made == (HALVED, JUICE_IN)
    assert [(s.step, s.motion, s.why) for s in report.left] == [
        (3, "pour", "failed"),
        (4, "mix", "not reached"),
    ]
    assert not report.goal_made


def test_skipped_step_blocks_what_needs_it():
    human = ScriptedHuman(outcomes=["skipped"])
    report = execute(juice_tree(rates=(1, 1, 1, 1)), KITCHEN, robot=Scripted([]), human=human)
    assert report.status == "aborted"
    assert summary(report)[-1] == (2, "squeeze", "human", 1, "skipped")
    assert report.decisions == ()  # a skip asks no policy
    assert [(s.step, s.why) for s in report.left] == [
        (2, "skipped"),
        (3, "blocked"),
        (4, "blocked"),
    ]


@pytest.mark.parametrize("exc", [RuntimeError("arm fault"), KeyboardInterrupt()])
def test_exception_mid_plan_passes_through(exc):
    robot = Scripted([], raise_at=3, exc=exc)
    with pytest.raises(type(exc)):
        execute(juice_tree(), KITCHEN, robot=robot)
    assert [i.index for i in robot.seen] == [1, 3]


def test_no_tree_no_execution():
    with pytest.raises(ExecutionError, match=r"no task tree .*\(missing: sugar \[granulated\]\)"):
        execute(TaskTree(SWEET, (), found=False, missing=(SUGAR,)), KITCHEN)


def test_unknown_performer():
    tree = TaskTree(HALVED, (Step(11, "cut", (WHOLE, KNIFE), (HALVED,), 1.0, "robot2"),))
    with pytest.raises(ExecutionError, match="'robot2', who has no executor"):
        execute(tree, KITCHEN)


def test_bad_executor_answer():
    with pytest.raises(ExecutionError, match="answered 'ok'"):
        execute(juice_tree(), KITCHEN, robot=Scripted(["ok"]))


# -- policies ------------------------------------------------------------------


def test_make_policy():
    assert make_policy("retry", 3) == RetryPolicy(3)
    assert make_policy("human", 0) == HandOverPolicy(0)
    assert isinstance(make_policy("abort", 5), AbortPolicy)
    with pytest.raises(ValueError, match="one of retry, human, abort"):
        make_policy("pray")
    with pytest.raises(ValueError, match="non-negative"):
        make_policy("retry", -1)


# -- the kitchen a retrieved plan runs in ----------------------------------------------


def test_leaf_inputs_are_what_the_kitchen_must_hold():
    assert leaf_inputs(juice_tree()) == (WHOLE, KNIFE, SQUEEZER, GLASS, SUGAR)


def test_plan_kitchen_takes_matched_items_in_the_foons_words():
    course = CourseObject("squeezer", ("empty",), (), None)  # course form, same object
    extra = node("spoon", "clean")
    kitchen = plan_kitchen(juice_tree(), [WHOLE, KNIFE, course, GLASS, SUGAR, extra, "towel"])
    assert kitchen == (WHOLE, KNIFE, SQUEEZER, GLASS, SUGAR, extra, Node("towel"))
    with pytest.raises(TypeError, match="kitchen item"):
        plan_kitchen(juice_tree(), [42])


def test_retrieved_steps_carry_their_active_objects(kb):
    from foonlogic.retrieval import retrieve

    goal = Node("orange", (State("halved"), State("on", "cutting board")))
    board = Node("cutting board", (State("contains"), State("on", "surface")), ("orange",))
    whole = Node("orange", (State("whole"), State("on", "cutting board")))
    knife = Node("knife", (State("clean"),))
    tree = retrieve(kb, goal, [board, whole, knife])
    [cut] = tree.steps
    assert cut.motion == "cut"
    # O302 orange 1 and O240 knife 1 move; O143 cutting board 0 does not; the halved orange
    # (an output, flag 1) comes after the inputs
    assert cut.moving_inputs == (whole, knife)
    assert cut.active == (whole, knife, goal)
    assert Instruction(cut, 1, 1, "robot", 1).active == ("knife", "orange")
    assert cut.to_json()["active"] == [n.to_json() for n in cut.active]
    assert set(cut.to_json()) >= set(tree.to_json()["units"][0])  # a superset of retrieve --json
    tea = retrieve(
        kb,
        Node("tea", (State("sweetened"), State("in", "tea cup"))),
        [
            Node("spoon", (State("clean"),)),
            Node("tea cup", (State("contains"),), ("sugar", "tea")),
            Node("tea", (State("unsweetened"), State("in", "tea cup"))),
        ],
    )
    assert tea.found and all(s.active == () for s in tea.steps)  # the label-only dialect


def test_the_performer_is_told_what_moves():
    tree = juice_tree(rates=(1.0, 1.0, 1.0, 1.0), performers=("robot",) * 4)
    cut, *rest = tree.steps
    tree = replace(tree, steps=(replace(cut, active=(KNIFE, HALVED)), *rest))
    robot = Scripted(["done"] * 4)
    execute(tree, KITCHEN, robot=robot)
    assert [ins.active for ins in robot.seen] == [("knife",), (), (), ()]
    assert "knife [clean]  (moves)" in robot.seen[0].text()
    assert "orange [whole]  (moves)" not in robot.seen[0].text()


# -- the human's rates from the plan --------------------------------------------


def test_human_rate_comes_from_the_plan():
    assert human_rate(Step(1, "cut", (), (), 0.2, "human")) == 0.2
    assert human_rate(Step(1, "cut", (), (), 0.9, "robot")) == 1.0  # no human rate known
    assert human_rate(Step(1, "cut", (), (), 0.9, "robot", human_rate=0.3)) == 0.3
    assert human_rate(Step(1, "cut", (), (), 0.2, "human", human_rate=0.2)) == 0.2


def test_scripted_human_following_the_plan_is_seeded_and_uses_each_steps_rate():
    low = Step(1, "squeeze", (HALVED,), (JUICE_IN,), 0.3, "human", robot_rate=0.9)
    sure = Step(2, "stir", (), (), 1.0, "human", robot_rate=0.1)
    handed = Step(3, "cut", (), (), 0.9, "robot", human_rate=0.0)

    def outcomes(seed, step, n=400):
        human = ScriptedHuman(None, seed)
        return [human.perform(Instruction(step, 1, 1, "human", 1)) for _ in range(n)]

    assert outcomes(5, low) == outcomes(5, low)
    assert outcomes(5, low) != outcomes(6, low)
    assert outcomes(5, low).count("done") / 400 == pytest.approx(0.3, abs=0.07)
    assert set(outcomes(5, sure)) == {"done"}
    assert set(outcomes(5, handed)) == {"failed"}  # a hand-over uses the human's rate
    human = ScriptedHuman(None)
    assert (human.probability(low), human.probability(sure), human.probability(handed)) == (
        0.3,
        1.0,
        0.0,
    )
    assert ScriptedHuman().probability(low) == 1.0  # the default still always succeeds


def test_a_clumsy_human_step_is_retried_in_a_seeded_run():
    tree = juice_tree(rates=(1.0, 0.25, 1.0, 1.0))  # squeeze is the human's, at 0.25
    runs = [
        execute(
            tree,
            KITCHEN,
            robot=SimulatedRobot(0),
            human=ScriptedHuman(None, 4),
            policy=RetryPolicy(30),
        )
        for _ in range(2)
    ]
    assert runs[0] == runs[1]
    squeeze = runs[0].steps[1]
    assert (squeeze.motion, squeeze.performer, squeeze.outcome) == ("squeeze", "human", "done")
    assert squeeze.attempts > 1
    assert [t.outcome for t in squeeze.tries] == ["failed"] * (squeeze.attempts - 1) + ["done"]
    assert [(d.step, d.performer, d.action) for d in runs[0].decisions] == [
        (2, "human", "retry")
    ] * (squeeze.attempts - 1)
    always = execute(
        tree, KITCHEN, robot=SimulatedRobot(0), human=ScriptedHuman(), policy=RetryPolicy(30)
    )
    assert always.steps[1].attempts == 1
