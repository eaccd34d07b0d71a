"""Learning success rates from recordings: ``foonlogic.learn`` and ``foonlogic learn``.

The loop of docs/learning.md: a hidden true profile drives seeded
simulated runs, each recorded; learning reads the recordings back through
the rerun SDK and must recover the hidden rates, better with more runs,
and plan as the hidden profile would.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from foonlogic import KnowledgeBase
from foonlogic.cli import main
from foonlogic.execution import AttemptRecord
from foonlogic.kb import EXAMPLES
from foonlogic.learn import (
    RateEstimate,
    count_attempts,
    learn_profile,
    max_error,
    recording_files,
    simulate_runs,
)
from foonlogic.model import Node, State, Step, TaskTree
from foonlogic.objects_io import read_objects
from foonlogic.recordings import AttemptLog, read_attempts
from foonlogic.retrieval import retrieve, task_trees
from foonlogic.weights import load_profile, profiles

WEIGHTED = EXAMPLES / "weighted"
POTATO = Node("potato", (State("mashed"),))
HIDDEN = {"wash": 0.9, "peel": 0.3, "mash": 0.8, "boil": 0.7}


def _chain(spec: dict[str, int]) -> tuple[TaskTree, list[Node]]:
    """A toy tree: a chain of steps, ``spec[m]`` of them with motion ``m``, interleaved."""
    motions = [m for m, n in spec.items() for _ in range(n)]
    motions = motions[0::3] + motions[1::3] + motions[2::3]
    node = lambda i: Node("dough", (State(f"stage {i}"),))  # noqa: E731
    steps = tuple(Step(i + 1, m, (node(i),), (node(i + 1),), 0.5) for i, m in enumerate(motions))
    return TaskTree(node(len(motions)), steps, 0.5 ** len(steps)), [node(0)]


def test_posterior_is_beta_with_the_prior_as_pseudo_counts():
    e = RateEstimate("pour", None, successes=8, failures=2, prior_alpha=4.5, prior_beta=0.5)
    assert e.rate == pytest.approx((8 + 4.5) / (10 + 5))
    lo, hi = e.interval()
    assert lo < e.rate < hi
    from scipy.stats import beta

    assert beta.cdf(lo, 12.5, 2.5) == pytest.approx(0.05)
    assert beta.cdf(hi, 12.5, 2.5) == pytest.approx(0.95)
    # more evidence, narrower interval
    wide = RateEstimate("pour", None, 8, 2).interval()
    narrow = RateEstimate("pour", None, 800, 200).interval()
    assert narrow[1] - narrow[0] < (wide[1] - wide[0]) / 5


def test_counts_only_the_performers_done_and_failed_attempts():
    tree, _ = _chain({"pour": 1, "stir": 1})
    log = AttemptLog(
        "x.rrd",
        {},
        tree.steps,
        (
            AttemptRecord(1, "robot", 1, "failed"),
            AttemptRecord(1, "robot", 2, "done"),
            AttemptRecord(2, "robot", 1, "failed"),
            AttemptRecord(2, "human", 1, "done"),
            AttemptRecord(2, "robot", 1, "skipped"),
        ),
    )
    by_motion = {k[0]: v for k, v in count_attempts([log]).items()}
    assert by_motion == {"pour": [1, 1], "stir": [0, 1]}
    assert {k[0]: v for k, v in count_attempts([log], performer="human").items()} == {
        "stir": [1, 0]
    }


def test_recordings_read_back_their_attempts(tmp_path):
    tree, kitchen = _chain({"pour": 2, "stir": 1})
    paths = simulate_runs([tree], kitchen, {1: 0.5, 2: 0.5, 3: 0.5}, 3, tmp_path, seed=3)
    assert recording_files([tmp_path]) == paths
    for path in paths:
        back = read_attempts(path)
        assert back.steps == tree.steps
        first = [a.outcome for a in back.attempts if a.step == 1]
        assert first[-1] == "done" and set(first[:-1]) <= {"failed"}
        assert [a.step for a in back.attempts] == sorted(a.step for a in back.attempts)


@pytest.mark.slow
def test_recovers_rates_within_005_from_500_attempts_per_motion(tmp_path):
    # steps per motion in proportion to its rate: each motion gets about as many attempts per run
    truth = {"pour": 0.9, "stir": 0.6, "cut": 0.3}
    tree, kitchen = _chain({"pour": 9, "stir": 6, "cut": 3})
    rates = {s.unit: truth[s.motion] for s in tree.steps}
    paths: list = []
    for batch in range(20):  # bounded: at most 20 batches of 10 runs
        paths += simulate_runs(
            [tree], kitchen, rates, 10, tmp_path / str(batch), seed=1000 * batch, retries=100
        )
        learned = learn_profile(paths)
        if min(learned.estimate(m).attempts for m in truth) >= 500:
            break
    assert min(learned.estimate(m).attempts for m in truth) >= 500
    for motion, rate in truth.items():
        est = learned.estimate(motion)
        assert abs(est.rate - rate) <= 0.05, (motion, est)
        lo, hi = est.interval()
        assert hi - lo < 0.1


@pytest.fixture
def potato_kb():
    kb = KnowledgeBase([WEIGHTED / "mashed_potato_fig7_3.txt"])
    yield kb
    kb.close()


def _hidden_profile(kb, tmp_path) -> str:
    path = tmp_path / "hidden.tsv"
    path.write_text("".join(f"{m}\t{r}\n" for m, r in HIDDEN.items()))
    return load_profile(kb, path)


@pytest.mark.slow
def test_the_loop_error_shrinks_and_the_learned_profile_plans_as_the_hidden_one(
    potato_kb, tmp_path
):
    kb = potato_kb
    kitchen = read_objects(WEIGHTED / "mashed_potato_kitchen.json")
    hidden = _hidden_profile(kb, tmp_path)
    trees = list(task_trees(kb, POTATO, kitchen))
    assert len(trees) == 2
    from foonlogic.weights import unit_rate

    true = {s.unit: unit_rate(kb, s.unit, hidden)[0] for t in trees for s in t.steps}
    paths = simulate_runs(trees, kitchen, true, 80, tmp_path / "runs", seed=11)
    errors = {n: max_error(learn_profile(paths[:n]), HIDDEN) for n in (4, 20, 80)}
    assert errors[80] < errors[4]
    assert errors[80] < 0.1
    # the FOON's own weights prefer the other tree; the learned profile finds the hidden one's
    by_foon = retrieve(kb, POTATO, kitchen)
    by_hidden = retrieve(kb, POTATO, kitchen, robot=hidden)
    assert by_foon.units != by_hidden.units
    out = tmp_path / "learned.tsv"
    learn_profile(paths).write(out)
    learned = load_profile(kb, out)
    assert retrieve(kb, POTATO, kitchen, robot=learned).units == by_hidden.units


def test_motion_object_overrides_tell_units_apart(potato_kb, tmp_path):
    kb = potato_kb
    kitchen = read_objects(WEIGHTED / "mashed_potato_kitchen.json")
    trees = list(task_trees(kb, POTATO, kitchen))

    # mashing with the fork is hard, with the masher easy
    def true(step):
        if step.motion == "mash":
            return 0.2 if any(n.label == "fork" for n in step.inputs) else 0.9
        return 0.8

    paths = simulate_runs(trees, kitchen, true, 30, tmp_path, seed=5)
    learned = learn_profile(paths, by="motion+object")
    assert learned.estimate("mash", "potato") is None  # in every mash unit: no override
    assert learned.estimate("mash", "fork").rate < 0.4
    assert learned.estimate("mash", "masher").rate > 0.7
    assert 0.3 < learned.estimate("mash").rate < 0.8  # the motion line mixes both
    out = tmp_path / "p.tsv"
    learned.write(out)
    name = load_profile(kb, out)
    rates = {
        s.unit: s.success_rate
        for t in task_trees(kb, POTATO, kitchen, robot=name)
        for s in t.steps
        if s.motion == "mash"
    }
    expected = sorted(
        [learned.estimate("mash", "fork").rate, learned.estimate("mash", "masher").rate]
    )
    assert sorted(rates.values()) == pytest.approx(expected, abs=1e-4)


def test_a_prior_counts_as_pseudo_trials_and_keeps_untouched_entries(tmp_path):
    tree, kitchen = _chain({"pour": 1, "stir": 1})
    paths = simulate_runs([tree], kitchen, {1: 1.0, 2: 0.0}, 1, tmp_path, retries=3)
    kb = KnowledgeBase()
    try:
        load_profile(kb, "nao")
        nao = profiles(kb)[0]
    finally:
        kb.close()
    learned = learn_profile(paths, prior=nao, prior_weight=10)
    pour, stir = learned.estimate("pour"), learned.estimate("stir")
    assert (pour.successes, pour.failures, stir.successes, stir.failures) == (1, 0, 0, 4)
    assert pour.rate == pytest.approx((9 + 1) / (10 + 1))  # nao: pour 0.9
    assert stir.rate == pytest.approx((9.5 + 0) / (10 + 4))  # nao: stir 0.95
    assert learned.estimate("cut").rate == pytest.approx(0.01)  # untouched: the prior's
    assert learned.estimate("pour", "kettle").rate == pytest.approx(0.01)
    assert learned.default == 0.5
    assert "*\t0.5000" in learned.to_tsv()


def test_cli_learn_writes_a_profile_and_json(tmp_path, capsys):
    tree, kitchen = _chain({"pour": 2, "stir": 2})
    simulate_runs([tree], kitchen, {1: 0.5, 2: 0.5, 3: 0.7, 4: 0.7}, 6, tmp_path / "runs")
    (tmp_path / "runs" / "junk.rrd").write_text("not a recording")
    out = tmp_path / "learned.tsv"
    assert main(["learn", str(tmp_path / "runs"), "-o", str(out), "--json"]) == 0
    captured = capsys.readouterr()
    data = json.loads(captured.out)
    assert data["recordings"] == 6 and len(data["skipped"]) == 1
    assert "junk.rrd" in captured.err
    rates = {r["motion"]: r for r in data["rates"]}
    assert set(rates) == {"pour", "stir"}
    assert rates["pour"]["ci90"][0] < rates["pour"]["rate"] < rates["pour"]["ci90"][1]
    assert rates["pour"]["attempts"] == rates["pour"]["successes"] + rates["pour"]["failures"]
    kb = KnowledgeBase()
    try:
        assert load_profile(kb, out) == "learned"
        assert {e.motion: e.rate for e in profiles(kb)[0].entries} == {
            m: pytest.approx(r["rate"], abs=1e-4) for m, r in rates.items()
        }
    finally:
        kb.close()
    # --strict: the junk file is an error and nothing is written
    out2 = tmp_path / "strict.tsv"
    assert main(["learn", str(tmp_path / "runs"), "-o", str(out2), "--strict"]) == 1
    assert "junk.rrd" in capsys.readouterr().err and not out2.exists()


def test_cli_learn_bad_input(tmp_path, capsys):
    assert main(["learn", str(tmp_path / "nope"), "-o", str(tmp_path / "x.tsv")]) == 1
    assert "no such recording" in capsys.readouterr().err
    (tmp_path / "empty").mkdir()
    assert main(["learn", str(tmp_path / "empty"), "-o", str(tmp_path / "x.tsv")]) == 1
    assert "no *.rrd" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["learn", str(tmp_path), "-o", str(tmp_path / "empty")])  # a folder as output
    assert "is a folder" in capsys.readouterr().err


def test_learn_help_names_every_option():
    out = subprocess.run(
        [sys.executable, "-m", "foonlogic", "learn", "--help"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    for option in (
        "--prior",
        "--prior-weight",
        "--by",
        "--performer",
        "--strict",
        "--json",
        "-o",
        "--quiet",
    ):
        assert option in out
