"""Make a course-form ``kitchen.json`` for a FOON, as FOON course tools write one.

The kitchen holds every *starting object* of the FOON (an object some unit
takes as input and no unit makes), or a random sample of them, in the
course form of ``kitchen.json`` (``{"label", "states", "ingredients",
"container"}``: the label in lower case, the plain states, the contents of
the ``{...}`` state as ingredients, the related object of a ``[...]``
state as container), plus objects the FOON does not hold, as real kitchens
do: labels the FOON never uses, and FOON labels in states it never has
them in.  A companion ``goals.json`` (``--goals``) lists every object some
unit outputs, in the canonical form, as retrieval goals.

Usage::

    .venv/bin/python benchmarks/gen_kitchen.py benchmarks/data/synthetic_2400_label.txt \\
        --starting 900 --foreign 300 -o benchmarks/data/kitchen_2400.json \\
        --goals benchmarks/data/goals_2400.json

The output is deterministic for a given FOON, ``--starting``, ``--foreign``
and ``--seed``.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from foonlogic.kb import KnowledgeBase  # noqa: E402
from foonlogic.model import Node  # noqa: E402

__all__ = ["course_form", "make_kitchen", "main"]

# kitchen things and foods no FOON of the sample names
FOREIGN_LABELS = [
    "colander",
    "zester",
    "mandoline",
    "ladle rest",
    "pastry brush",
    "rolling mat",
    "thermometer",
    "oven mitt",
    "trivet",
    "salad spinner",
    "garlic press",
    "egg timer",
    "kitchen scale",
    "piping bag",
    "sieve stand",
    "bread bin",
    "apron",
    "dish rack",
    "sponge",
    "tea towel",
    "jam jar",
    "spice rack",
    "pepper mill",
    "ice tray",
    "funnel",
    "skewer",
    "mortar",
    "pestle",
    "cheese grater",
    "meat mallet",
    "kitchen shears",
    "cookie cutter",
    "muffin tin",
    "loaf pan",
    "wok lid",
    "steamer basket",
    "tongs rest",
    "quinoa",
    "kohlrabi",
    "star anise",
    "sumac",
    "tahini",
    "miso paste",
    "yuzu",
    "okra",
]
FOREIGN_STATES = [
    "whole",
    "clean",
    "dry",
    "empty",
    "closed",
    "stored",
    "unopened",
    "cold",
    "folded",
    "in drawer",
    "on shelf",
    "wrapped",
]


def course_form(node: Node) -> dict:
    """``node`` as course tools write it in ``kitchen.json``.

    The state that held the ingredients (``contains {...}``) is not among
    the plain states; the container is the related object of the last
    state that has one.
    """
    plain = [s.label for s in node.states if s.relative is None]
    if node.ingredients and "contains" in plain:
        plain.remove("contains")
    related = [s.relative for s in node.states if s.relative is not None]
    return {
        "label": node.label.lower(),
        "states": sorted(set(plain)),
        "ingredients": sorted(set(node.ingredients)),
        "container": related[-1] if related else None,
    }


def make_kitchen(
    kb: KnowledgeBase, starting: int | None, foreign: int, seed: int
) -> tuple[list[dict], list[dict]]:
    """The kitchen's items (course form) and the goals (every output, canonical form)."""
    units = kb.units(3)
    outs = {n for u in units for n in u.outputs}
    ins = {n for u in units for n in u.inputs}
    start = sorted(ins - outs, key=str)
    rng = np.random.default_rng(seed)
    if starting is not None and starting < len(start):
        start = [start[i] for i in sorted(rng.choice(len(start), starting, replace=False))]
    items: list[dict] = []
    seen: set[str] = set()
    for n in start:
        d = course_form(n)
        key = json.dumps(d, sort_keys=True)
        if key not in seen:
            seen.add(key)
            items.append(d)
    labels = sorted({n.label.lower() for u in units for n in (*u.inputs, *u.outputs)})
    known = {json.dumps(course_form(n), sort_keys=True) for n in ins | outs}
    pool = [w for w in FOREIGN_LABELS if w not in labels] + labels
    added = 0
    while added < foreign:
        label = pool[int(rng.integers(len(pool)))]
        states = sorted(
            {
                FOREIGN_STATES[int(i)]
                for i in rng.choice(len(FOREIGN_STATES), int(rng.integers(1, 3)), replace=False)
            }
        )
        d = {"label": label, "states": states, "ingredients": [], "container": None}
        key = json.dumps(d, sort_keys=True)
        if key in seen or key in known:
            continue
        seen.add(key)
        items.append(d)
        added += 1
    goals = [n.to_json() for n in sorted(outs, key=str)]
    return items, goals


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("foon", nargs="+", help="FOON files or folders (merged)")
    ap.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="KITCHEN.json",
        help="the kitchen file to write (- for stdout)",
    )
    ap.add_argument(
        "--starting",
        type=int,
        default=None,
        metavar="N",
        help="take N starting objects drawn at random (default: every one)",
    )
    ap.add_argument(
        "--foreign",
        type=int,
        default=300,
        metavar="N",
        help="objects the FOON does not hold (default: %(default)s)",
    )
    ap.add_argument(
        "--goals",
        metavar="GOALS.json",
        default=None,
        help="also write every object some unit outputs, as goals",
    )
    ap.add_argument("--seed", type=int, default=1, help="random seed (default: %(default)s)")
    args = ap.parse_args(argv)
    with KnowledgeBase(args.foon) as kb:
        items, goals = make_kitchen(kb, args.starting, args.foreign, args.seed)
    text = json.dumps(items, indent=1) + "\n"
    if args.output == "-":
        sys.stdout.write(text)
    else:
        Path(args.output).write_text(text, encoding="utf-8")
    if args.goals:
        Path(args.goals).write_text(json.dumps(goals, indent=1) + "\n", encoding="utf-8")
    print(
        f"{args.output}: {len(items)} items ({len(items) - args.foreign} starting objects, "
        f"{args.foreign} not in the FOON)"
        + (f"; {args.goals}: {len(goals)} goals" if args.goals else ""),
        file=sys.stderr,
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
