"""Optimal retrieval under the execution semantics, checked against enumeration.

On small random FOONs whose objects change state (``a [s0]`` -> ``a [s1]``),
every task tree is found by the exhaustive enumeration of test_retrieval.py
and checked by a small simulator written here from the rules of
docs/semantics.md, independently of kb/execution/: an order of a tree
executes when each step's inputs are present when it starts, an input that
reappears among the outputs is kept, one whose label reappears in other
states is used up (one object of it; none of an unlimited one), every other
output comes in, and the goal is there at the end.  Whether *some* order
executes is decided by a search over the sets of steps done (the kitchen
after a set of steps does not depend on their order).

Then ``task_trees`` must yield exactly the trees that execute (ordered as
they are, or repaired: a repaired tree's steps must run in the simulator and
no order of its own units may), and ``retrieve`` (method optimal) the best
of them, on both bridges; with ``repair=False`` the best is the best over
the trees the simulator orders, a comparison that owes nothing to the
Prolog side.
"""

from __future__ import annotations

import math
import sys
from collections import Counter
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from foonlogic.kb import KnowledgeBase
from foonlogic.retrieval import retrieve, task_trees
from foonlogic.weights import load_profile

sys.path.insert(0, str(Path(__file__).resolve().parent))
from random_foons import node as _node  # noqa: E402
from random_foons import write_foon as _write  # noqa: E402
from test_retrieval import EXAMPLES_N, Exhaustive, random_problem  # noqa: E402

INF = math.inf


class Semantics:
    """The execution semantics of docs/semantics.md on level-3 keys."""

    def __init__(self, units, kitchen, unlimited, goal):
        self.units = {u.id: u for u in units}
        self.start: Counter = Counter()
        for item in kitchen:
            self.start[item.key(3)] += 1
        self.unlimited = {item.key(3) for item in kitchen if item.label in unlimited}
        self.goal = goal.key(3)
        self.effects = {u.id: self._effects(u) for u in units}

    @staticmethod
    def _effects(unit):
        ins = list(dict.fromkeys(n.key(3) for n in unit.inputs))
        outs = list(dict.fromkeys(n.key(3) for n in unit.outputs))
        adds = [k for k in outs if k not in ins]
        used = [k for k in ins if k not in outs and any(a[0] == k[0] for a in adds)]
        return set(ins), used, adds

    def _has(self, state: Counter, key) -> bool:
        return key in self.unlimited or state[key] > 0

    def _apply(self, state: Counter, u: int) -> Counter:
        _, used, adds = self.effects[u]
        after = Counter(state)
        for k in used:
            if k not in self.unlimited:
                after[k] -= 1
        for k in adds:
            after[k] += 1
        return after

    def run(self, steps) -> bool:
        """Whether the steps, in this order (repeats allowed), execute and leave the goal."""
        state = Counter(self.start)
        for u in steps:
            if not all(self._has(state, k) for k in self.effects[u][0]):
                return False
            state = self._apply(state, u)
        return self._has(state, self.goal)

    def orderable(self, tree: frozenset) -> bool:
        """Whether some order of the tree's units executes (a search over sets done)."""
        seen = {frozenset(): Counter(self.start)}
        frontier = [frozenset()]
        while frontier:
            done = frontier.pop()
            state = seen[done]
            for u in tree - done:
                if all(self._has(state, k) for k in self.effects[u][0]):
                    nxt = done | {u}
                    if nxt not in seen:
                        seen[nxt] = self._apply(state, u)
                        frontier.append(nxt)
        return tree in seen and self._has(seen[tree], self.goal)


def steps_probability(steps, rates, human, m: int) -> float:
    """The M-human-steps rule on a sequence: the M lowest robot rates (ties: higher human
    rate, then earlier) go to the human."""
    ranked = sorted(
        range(len(steps)), key=lambda i: (rates[steps[i]], -human.get(steps[i], 1.0), i)
    )
    to_human = set(ranked[:m])
    p = 1.0
    for i, u in enumerate(steps):
        p *= human.get(u, 1.0) if i in to_human else rates[u]
    return p


@st.composite
def state_problem(draw, max_units=8, max_nodes=7):
    units, kitchen, goal = draw(random_problem(max_units=max_units, max_nodes=max_nodes))
    twice = draw(st.lists(st.sampled_from(kitchen), unique=True)) if kitchen else []
    labels = sorted({label for label, _ in kitchen})
    unlimited = draw(st.lists(st.sampled_from(labels), unique=True, max_size=1)) if labels else []
    return units, kitchen + twice, goal, unlimited


@st.composite
def tool_problem(draw):
    """Ingredients a, b, c processed one way or another, some ways using up the one clean
    tool t (``t [clean]`` -> ``t [dirty]``), a goal unit or two combining them, and perhaps
    a unit that cleans the tool: most trees here share the tool, so many conflict."""
    rates = st.sampled_from([0.3, 0.5, 0.8, 0.95, 1.0])
    ingredients = draw(st.lists(st.sampled_from("abc"), min_size=1, max_size=3, unique=True))
    units = []
    for x in ingredients:
        ways = draw(
            st.lists(
                st.sampled_from(["dirties", "dirties", "keeps", "none"]), min_size=1, max_size=3
            )
        )
        for way in ways:
            ins = [(x, "s0")] + ([("t", "clean")] if way != "none" else [])
            outs = [(x, "s1")] + (
                [("t", "dirty")] if way == "dirties" else [("t", "clean")] if way == "keeps" else []
            )
            units.append((f"p{len(units)}", ins, outs, draw(rates), draw(rates)))
    for _ in range(draw(st.integers(1, 2))):
        need = (
            ingredients
            if draw(st.booleans())
            else draw(st.lists(st.sampled_from(ingredients), min_size=1, unique=True))
        )
        units.append(
            (f"g{len(units)}", [(x, "s1") for x in need], [("g", "s1")], draw(rates), draw(rates))
        )
    if draw(st.booleans()):
        units.append(
            (f"w{len(units)}", [("t", "dirty")], [("t", "clean")], draw(rates), draw(rates))
        )
    tools = [("t", "clean")] * draw(st.sampled_from([1, 1, 1, 2]))
    kitchen = [(x, "s0") for x in ingredients] + tools
    unlimited = ["t"] if draw(st.integers(0, 5)) == 0 else []
    return units, kitchen, ("g", "s1"), unlimited


@pytest.fixture(scope="module")
def state_kb(tmp_path_factory):
    kb = KnowledgeBase()
    yield kb, tmp_path_factory.mktemp("state_foons")
    kb.close()


@settings(max_examples=EXAMPLES_N, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(problem=state_problem(), with_human=st.booleans(), repair=st.booleans())
def test_optimal_is_exact_under_the_semantics(state_kb, problem, with_human, repair):
    check_states(state_kb, problem, with_human, repair)


@settings(max_examples=EXAMPLES_N, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(problem=tool_problem(), with_human=st.booleans(), repair=st.booleans())
def test_optimal_is_exact_when_trees_share_a_tool(state_kb, problem, with_human, repair):
    check_states(state_kb, problem, with_human, repair)


@settings(
    max_examples=max(EXAMPLES_N // 4, 10),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(
    problem=state_problem(max_units=11, max_nodes=8), with_human=st.booleans(), repair=st.booleans()
)
def test_optimal_is_exact_under_the_semantics_larger(state_kb, problem, with_human, repair):
    check_states(state_kb, problem, with_human, repair)


def check_states(state_kb, problem, with_human, repair):
    kb, folder = state_kb
    units_spec, kitchen_pairs, goal_pair, unlimited = problem
    kb.clear()
    path = folder / "foon.txt"
    _write(units_spec, path)
    kb.load(path)
    human = None
    human_rates: dict[int, float] = {}
    units = kb.units(3)
    every = [kb.unit(i) for i in kb.unit_classes(3)]  # a restoring unit may be any of them
    if with_human:
        (folder / "h.tsv").write_text("".join(f"{m}\t{h}\n" for m, _, _, _, h in units_spec))
        human = load_profile(kb, folder / "h.tsv", name="h")
        by_motion = {m: h for m, _, _, _, h in units_spec}
        human_rates = {u.id: by_motion[u.motion] for u in every}
    rates = {u.id: (u.success_rate if u.success_rate is not None else 1.0) for u in every}
    kitchen = [_node(p) for p in kitchen_pairs]
    goal = _node(goal_pair)
    ex = Exhaustive(units, kitchen, goal, rates, human_rates)
    trees = ex.trees()
    sem = Semantics(every, kitchen, set(unlimited), goal)
    executable = {t for t in trees if sem.orderable(t)}

    for m in range(3):
        qualifying = {t for t in trees if ex.prob(t, m) is not None}
        got = list(
            task_trees(
                kb,
                goal,
                kitchen,
                human=human,
                human_steps=m,
                timeout=None,
                repair=repair,
                unlimited=unlimited,
            )
        )
        values = []
        seen = set()
        for t in got:
            assert t.found
            plain_counts = Counter(t.units) - Counter(t.restoring_units)
            plain = frozenset(plain_counts)
            assert all(c == 1 for c in plain_counts.values())
            assert plain in qualifying and plain not in seen
            seen.add(plain)
            assert sem.run(t.units), (t.units, t.order)
            if t.order == "repaired":
                assert repair and t.restoring_units and plain not in executable
                value = steps_probability(list(t.units), rates, human_rates, m)
            else:
                assert t.order in ("as_found", "reordered") and not t.restoring_units
                assert plain in executable
                value = ex.prob(plain, m)
            assert t.success_probability == pytest.approx(value, rel=1e-9, abs=1e-15)
            values.append(value)
        # every tree that some order executes is yielded; the others only repaired
        assert executable & qualifying <= seen
        assert seen - executable == {
            frozenset(Counter(t.units) - Counter(t.restoring_units))
            for t in got
            if t.order == "repaired"
        }

        tree = retrieve(
            kb,
            goal,
            kitchen,
            human_steps=m,
            human=human,
            timeout=None,
            repair=repair,
            unlimited=unlimited,
        )
        if values:
            assert tree.found, tree
            assert sem.run(tree.units)
            assert tree.success_probability == pytest.approx(max(values), rel=1e-9, abs=1e-15)
            if not repair:  # independent of kb/execution/ entirely
                best = max(p for t in executable & qualifying if (p := ex.prob(t, m)) is not None)
                assert tree.success_probability == pytest.approx(best, rel=1e-9, abs=1e-15)
        elif qualifying:
            assert not tree.found and tree.reason == "conflict", tree
        else:
            assert not tree.found and tree.reason in ("missing", "human_steps")
