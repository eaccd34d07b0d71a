"""Small random FOONs for the exactness tests of ``test_retrieval.py`` and ``test_team.py``.

A random FOON is a list of units ``(motion, inputs, outputs, ...)`` whose
objects are ``(label, state)`` pairs; :func:`write_foon` writes it as FOON
text.  :func:`all_trees` finds every task tree by brute force over the
subsets of the units (each subset replayed against the kitchen, the
minimal valid ones kept), independently of ``kb/retrieval/``.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Mapping
from pathlib import Path

from foonlogic.model import Node, State, Unit


def node(pair: tuple[str, str]) -> Node:
    """The node of a ``(label, state)`` pair."""
    return Node(pair[0], (State(pair[1]),))


def write_foon(units: Iterable[tuple], path: Path) -> None:
    """Write ``units`` as FOON text; a fourth element of a unit is its robot success rate."""
    lines = []
    for motion, ins, outs, *rest in units:
        for label, state in ins:
            lines += [f"O\t{label}", f"S\t{state}"]
        rate = f"\trobot\t{rest[0]}" if rest else ""
        lines.append(f"M\t{motion}\tAssumed\tAssumed{rate}")
        for label, state in outs:
            lines += [f"O\t{label}", f"S\t{state}"]
        lines.append("//")
    path.write_text("\n".join(lines) + "\n")


def all_trees(
    units: Mapping[int, Unit], kitchen: Iterable[Node], goal: Node, level: int = 3
) -> set[frozenset]:
    """Every task tree of ``goal`` from ``kitchen``: the minimal sets of unit ids that make it."""
    have0 = {n.key(level) for n in kitchen}
    want = goal.key(level)

    def valid(ids) -> bool:
        have, left, changed = set(have0), set(ids), True
        while changed:
            changed = False
            for u in sorted(left):
                if all(n.key(level) in have for n in units[u].inputs):
                    have.update(n.key(level) for n in units[u].outputs)
                    left.discard(u)
                    changed = True
        return not left and want in have

    if want in have0:
        return {frozenset()}
    out = set()
    for r in range(1, len(units) + 1):
        for combo in itertools.combinations(sorted(units), r):
            s = frozenset(combo)
            if valid(s) and not any(valid(s - {u}) for u in s):
                out.add(s)
    return out
