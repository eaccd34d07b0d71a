"""Make a synthetic universal FOON of N distinct functional units.

The file is in the id dialect of the public FOON data set (or, with
``--dialect label``, the label-only dialect of FOON course material, as
the course's universal FOONs are written) and looks like
real data: object, state and motion labels are drawn from the vocabulary
of real FOON files (``../shared/foon-sample`` by default, else the
embedded examples in ``kb/examples``), objects have one to three states,
some with a related object (``in [bowl]``) and some holding ingredients
(``contains {a,b}``), motion lines carry time stamps, and object lines
the active flag.  Units come in *recipes*: chains in which an output of
one unit is an input of the next, so that task-tree retrieval over the
file has real work to do (benchmarks of retrieval reuse these files).

Every unit of the file is distinct at level 3 (the generator checks
identity as Algorithm 1 does), so loading the file gives exactly N units.

Usage::

    .venv/bin/python benchmarks/gen_synthetic.py --units 100000 --seed 1 \\
        -o benchmarks/data/synthetic_100k.txt

The output is deterministic for a given ``--units``, ``--seed`` and
vocabulary.  ``benchmarks/data/`` is git-ignored.
"""

from __future__ import annotations

import argparse
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["Vocabulary", "read_vocabulary", "generate", "main"]

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_CORPORA = [ROOT.parent / "shared" / "foon-sample", ROOT / "kb" / "examples"]

_FALLBACK = {
    "objects": [
        "bowl",
        "knife",
        "cutting board",
        "onion",
        "tomato",
        "pan",
        "spoon",
        "salt",
        "egg",
        "milk",
        "butter",
        "plate",
        "cup",
        "water",
        "pot",
        "garlic",
    ],
    "states": [
        "whole",
        "chopped",
        "sliced",
        "empty",
        "mixed",
        "hot",
        "clean",
        "raw",
        "cooked",
        "melted",
        "peeled",
        "diced",
    ],
    "relations": ["in", "on", "with"],
    "motions": [
        "pick-and-place",
        "pour",
        "chop",
        "slice",
        "stir",
        "mix",
        "boil",
        "fry",
        "sprinkle",
        "scoop",
        "crack",
        "whisk",
    ],
}


@dataclass
class Vocabulary:
    """Labels to draw from: objects, plain states, relation states, motions."""

    objects: list[str] = field(default_factory=list)
    states: list[str] = field(default_factory=list)
    relations: list[str] = field(default_factory=list)
    motions: list[str] = field(default_factory=list)

    def complete(self) -> Vocabulary:
        """Fill any empty list from a small built-in vocabulary."""
        for name, words in _FALLBACK.items():
            if len(getattr(self, name)) < 3:
                merged = list(dict.fromkeys(getattr(self, name) + words))
                setattr(self, name, merged)
        return self


_LINE = re.compile(r"^([OSM])\d*\t([^\t]+)(?:\t(.*))?$")


def read_vocabulary(paths: list[Path]) -> Vocabulary:
    """The labels used in the FOON files of ``paths`` (files or folders).

    Labels are sorted, so the vocabulary (and hence the output) does not
    depend on the order files are listed in.
    """
    objects, states, relations, motions = set(), set(), set(), set()
    files: list[Path] = []
    for p in paths:
        if p.is_dir():
            files.extend(sorted(p.glob("*.txt")))
        elif p.is_file():
            files.append(p)
    for f in files:
        for raw in f.read_text(encoding="utf-8", errors="replace").splitlines():
            m = _LINE.match(raw.rstrip(" \t\r"))
            if not m:
                continue
            kind, label, rest = m.group(1), m.group(2).strip(), (m.group(3) or "")
            if any(c in label for c in "{}[]"):
                continue
            if kind == "O":
                objects.add(label)
            elif kind == "M":
                motions.add(label.rstrip("*").strip())
            elif label == "contains":
                continue
            elif re.search(r"\[[^\]]+\]", rest):
                relations.add(label)
            elif "{" not in rest:
                states.add(label)
    return Vocabulary(
        sorted(objects), sorted(states), sorted(relations), sorted(m for m in motions if m)
    ).complete()


# An object as written: label, states (label, related or None), ingredients.
Obj = tuple[str, tuple[tuple[str, str | None], ...], tuple[str, ...]]


class _Writer:
    """Writes units in the id dialect with one stable id per label, or in the
    label-only dialect of FOON course material (no ids, no flags; times as
    ``<start,end>``)."""

    def __init__(self, out, dialect: str = "id"):
        self.out = out
        self.labels_only = dialect == "label"
        self.ids: dict[tuple[str, str], int] = {}
        self.counts: dict[str, int] = {}

    def _id(self, kind: str, label: str) -> str:
        if self.labels_only:
            return ""
        key = (kind, label)
        if key not in self.ids:
            self.ids[key] = self.counts.get(kind, 0)
            self.counts[kind] = self.ids[key] + 1
        return str(self.ids[key])

    def obj(self, o: Obj, flag: int) -> None:
        label, states, ingredients = o
        w = self.out.write
        w(f"O\t{label}\n" if self.labels_only else f"O{self._id('O', label)}\t{label}\t{flag}\n")
        for s, rel in states:
            line = f"S{self._id('S', s)}\t{s}"
            if ingredients and s == "contains" and rel is None:
                line += "\t{" + ",".join(ingredients) + "}"
            if rel is not None:
                line += f"\t[{rel}]"
            w(line + "\n")

    def unit(
        self,
        inputs: list[Obj],
        motion: str,
        outputs: list[Obj],
        times: tuple[str, str],
        active: int,
    ) -> None:
        for i, o in enumerate(inputs):
            self.obj(o, 1 if i == active else 0)
        if self.labels_only:
            self.out.write(f"M\t{motion}\t<{times[0]},{times[1]}>\n")
        else:
            self.out.write(f"M{self._id('M', motion)}\t{motion}\t{times[0]}\t{times[1]}\n")
        for i, o in enumerate(outputs):
            self.obj(o, 1 if i == active else 0)
        self.out.write("//\n")


def _level3_key(motion: str, inputs: list[Obj], outputs: list[Obj]) -> tuple:
    def node(o: Obj) -> tuple:
        states = sorted({(rel is not None, s, rel or "") for s, rel in o[1]})
        return (o[0], tuple(states), tuple(sorted(set(o[2]))))

    return (motion, tuple(sorted(map(node, inputs))), tuple(sorted(map(node, outputs))))


def generate(
    out,
    units: int,
    seed: int,
    vocab: Vocabulary,
    recipe_length: tuple[int, int] = (8, 30),
    progress=None,
    dialect: str = "id",
    pantry: int | None = None,
) -> int:
    """Write ``units`` distinct units to the text stream ``out``; return how many.

    Parameters
    ----------
    out : text stream
        Where the FOON text goes.
    units : int
        How many distinct (level-3) units to write.
    seed : int
        Seed of the random generator; the same seed gives the same file.
    vocab : Vocabulary
        Labels to draw from.
    recipe_length : (int, int)
        Bounds of the length of a recipe chain.
    progress : callable, optional
        Called with the number of units written so far, every 1000 units.
    dialect : {"id", "label"}
        The id dialect of FOON-111 (default) or the label-only dialect of
        FOON course material.
    """
    rng = np.random.default_rng(seed)
    w = _Writer(out, dialect)
    seen: set = set()
    objects, states, relations, motions = (
        vocab.objects,
        vocab.states,
        vocab.relations,
        vocab.motions,
    )

    # a Zipf-like preference for some labels, as in real recipes
    def pick(words: list[str]) -> str:
        i = (
            int(min(rng.zipf(1.3) - 1, len(words) - 1))
            if rng.random() < 0.6
            else int(rng.integers(len(words)))
        )
        return words[i]

    def new_obj(container: str | None = None) -> Obj:
        label = pick(objects)
        k = int(rng.integers(1, 4))
        sts: list[tuple[str, str | None]] = []
        for _ in range(k):
            if rng.random() < 0.3:
                sts.append((pick(relations), container or pick(objects)))
            else:
                sts.append((pick(states), None))
        ingredients: tuple[str, ...] = ()
        if rng.random() < 0.2:
            ingredients = tuple(sorted({pick(objects) for _ in range(int(rng.integers(1, 5)))}))
            sts[0] = ("contains", None)
        return (label, tuple(dict.fromkeys(sts)), ingredients)

    def evolve(o: Obj) -> Obj:
        label, sts, ingredients = o
        changed = list(sts)
        free = [i for i, st in enumerate(changed) if st != ("contains", None)]
        new = (pick(states), None)
        if free:
            changed[free[int(rng.integers(len(free)))]] = new
        else:
            changed.append(new)
        if ingredients and rng.random() < 0.5:
            ingredients = tuple(sorted(set(ingredients) | {pick(objects)}))
        return (label, tuple(dict.fromkeys(changed)), ingredients)

    pool = [new_obj() for _ in range(pantry)] if pantry else []

    def fresh() -> Obj:
        return pool[int(rng.integers(len(pool)))] if pool else new_obj()

    written = 0
    clock = 0
    while written < units:
        length = int(rng.integers(recipe_length[0], recipe_length[1] + 1))
        carried: list[Obj] = [fresh()]
        for _ in range(length):
            if written >= units:
                break
            n_in = int(rng.integers(1, 5))
            inputs = carried[: max(1, n_in - 1)] + [
                fresh() for _ in range(max(0, n_in - len(carried)))
            ]
            motion = pick(motions)
            main = evolve(inputs[0])
            outputs = [main] + [evolve(o) for o in inputs[1:] if rng.random() < 0.3]
            key = _level3_key(motion, inputs, outputs)
            if key in seen:
                carried = [fresh()]
                continue
            seen.add(key)
            if rng.random() < 0.4:
                times = ("Assumed", "Assumed")
            else:
                start = clock % 3600
                clock += int(rng.integers(2, 40))
                end = clock % 3600
                times = (f"{start // 60}:{start % 60:02d}", f"{end // 60}:{end % 60:02d}")
            w.unit(inputs, motion, outputs, times, int(rng.integers(len(inputs))))
            written += 1
            if progress is not None and written % 1000 == 0:
                progress(written)
            carried = [main] + ([outputs[1]] if len(outputs) > 1 and rng.random() < 0.5 else [])
    return written


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description="Make a synthetic universal FOON (id dialect) of N distinct units, with "
        "labels drawn from real FOON files and recipe-like chains of units."
    )
    parser.add_argument(
        "--units",
        type=int,
        required=True,
        metavar="N",
        help="number of distinct functional units to write",
    )
    parser.add_argument(
        "--seed",
        type=int,
        default=1,
        metavar="S",
        help="random seed (default 1); the same seed gives the same file",
    )
    parser.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="PATH",
        help="the file to write (its folder is made if needed)",
    )
    parser.add_argument(
        "--vocabulary",
        nargs="+",
        metavar="PATH",
        default=None,
        help="FOON files or folders whose labels are used (default: "
        "../shared/foon-sample if present, plus kb/examples)",
    )
    parser.add_argument(
        "--dialect",
        choices=("id", "label"),
        default="id",
        help="id: FOON-111's O<id>/S<id>/M<id> lines (default); label: the "
        "label-only dialect of FOON course material (no ids or flags, "
        "times as <start,end>)",
    )
    parser.add_argument(
        "--pantry",
        type=int,
        default=None,
        metavar="K",
        help="draw the objects that enter recipes from a fixed pool of K "
        "objects, so that recipes share starting objects as real ones do "
        "(default: every one made anew)",
    )
    args = parser.parse_args(argv)
    if args.units < 1:
        parser.error("--units must be at least 1")
    vocab = read_vocabulary(
        [Path(p) for p in args.vocabulary]
        if args.vocabulary
        else [p for p in DEFAULT_CORPORA if p.exists()]
    )
    out_path = Path(args.output)
    out_path.parent.mkdir(parents=True, exist_ok=True)
    tmp = out_path.with_name(f".{out_path.name}.tmp")
    with tmp.open("w", encoding="utf-8", newline="\n") as out:
        out.write(f"# Synthetic universal FOON: {args.units} units, seed {args.seed}\n")
        out.write("# Source:\tsynthetic://gen_synthetic.py\n//\n")
        n = generate(out, args.units, args.seed, vocab, dialect=args.dialect, pantry=args.pantry)
    tmp.replace(out_path)
    print(
        f"wrote {out_path}: {n} units ({len(vocab.objects)} object, {len(vocab.states)} state, "
        f"{len(vocab.motions)} motion labels)",
        file=sys.stderr,
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
