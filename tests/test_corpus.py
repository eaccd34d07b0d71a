"""The real FOON corpus (``../shared/foon-sample``): every file loads, the
merged figures per level are right, and the merged universal file reads
back to the same units at all three levels.

The expected figures come from a small independent implementation of the
file format and of Algorithm 1 (:func:`read_units`, :func:`algorithm_1`),
written from the format description and the dissertation, not from the
Prolog code; they are also pinned, so that a change of both at once is
noticed.
"""

from __future__ import annotations

import os
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import pytest

from foonlogic import KnowledgeBase
from foonlogic.cli import main

ROOT = Path(__file__).resolve().parents[1]
_SHARED = Path(os.environ.get("FOONLOGIC_SHARED_DIR", ROOT.parent / "shared"))
SAMPLE_FILES = sorted((_SHARED / "foon-sample").glob("*.txt"))

# Figures of the merged sample corpus (28 files), per level:
# (object nodes, motion nodes = units).
PINNED = {1: (218, 522), 2: (798, 545), 3: (1169, 548)}


# -- an independent reader and Algorithm 1 ----------------------------------


@dataclass(frozen=True)
class Obj:
    label: str
    states: frozenset  # of (label, related or None)
    ingredients: frozenset

    def key(self, level: int):
        if level == 1:
            return self.label
        if level == 2:
            return (self.label, self.states)
        return (self.label, self.states, self.ingredients)


@dataclass(frozen=True)
class FU:
    motion: str
    inputs: tuple
    outputs: tuple

    def key(self, level: int):
        """Algorithm 1's identity: the motion and the multisets of object keys."""
        return (
            self.motion,
            multiset(o.key(level) for o in self.inputs),
            multiset(o.key(level) for o in self.outputs),
        )


def multiset(items) -> frozenset:
    return frozenset(Counter(items).items())


def read_units(path: Path) -> tuple[list[FU], list[str]]:
    """The units and ``# Source:`` URLs of a FOON file (well-formed input only)."""
    units, urls = [], []
    inputs, outputs, motion = [], [], None
    obj = None

    def flush_obj():
        nonlocal obj
        if obj is not None:
            label, states, ingredients = obj
            (outputs if motion is not None else inputs).append(
                Obj(label, frozenset(states), frozenset(ingredients))
            )
        obj = None

    for raw in path.read_bytes().decode("utf-8").splitlines():
        line = raw.rstrip(" \t\r")
        if not line:
            continue
        if line.startswith("#"):
            body = line[1:].strip()
            if body.lower().startswith("source:") and body[7:].strip():
                urls.append(body[7:].strip())
            continue
        if line.startswith("//"):
            flush_obj()
            if motion is not None:
                units.append(FU(motion, tuple(inputs), tuple(outputs)))
            inputs, outputs, motion = [], [], None
            continue
        fields = [f.strip(" ") for f in line.split("\t")]
        kind, label, rest = fields[0][0], fields[1], fields[2:]
        if kind == "O":
            flush_obj()
            obj = (label, [], [])
        elif kind == "S":
            related = None
            for f in rest:
                if f.startswith("{"):
                    obj[2].extend(p.strip() for p in f[1:-1].split(",") if p.strip())
                elif f.startswith("["):
                    related = f[1:-1].strip() or None
            obj[1].append((label, related))
        elif kind == "M":
            flush_obj()
            motion = label.rstrip("*").rstrip(" ")
    flush_obj()
    if motion is not None:
        units.append(FU(motion, tuple(inputs), tuple(outputs)))
    return units, urls


def algorithm_1(files: list[Path]) -> tuple[list[FU], dict]:
    """Merge files as Algorithm 1 does: a unit is added unless an equal one
    (same motion, same multisets of level-3 objects) is there already.
    Returns the universal FOON's units and, per unit key, its files."""
    universal: list[FU] = []
    sources: dict = {}
    for f in files:
        units, _ = read_units(f)
        for fu in units:
            k = fu.key(3)
            if k not in sources:
                universal.append(fu)
                sources[k] = []
            if str(f) not in sources[k]:
                sources[k].append(str(f))
    return universal, sources


def figures(universal: list[FU]) -> dict:
    """Object nodes and units (= motion nodes) per level, as in Table 3.1."""
    out = {}
    for level in (1, 2, 3):
        objects = {o.key(level) for fu in universal for o in fu.inputs + fu.outputs}
        units = {fu.key(level) for fu in universal}
        out[level] = (len(objects), len(units))
    return out


# -- the same seen through foonlogic ----------------------------------------


def unit_key(unit, level: int):
    """The key of :meth:`FU.key` for a :class:`foonlogic.model.Unit`."""

    def node_key(n):
        if level == 1:
            return n.label
        states = frozenset((s.label, s.relative) for s in n.states)
        if level == 2:
            return (n.label, states)
        return (n.label, states, frozenset(n.ingredients))

    return (
        unit.motion,
        multiset(map(node_key, unit.inputs)),
        multiset(map(node_key, unit.outputs)),
    )


def kb_unit_keys(kb: KnowledgeBase, level: int) -> Counter:
    """The multiset of the keys of the units ``kb`` has at ``level``."""
    return Counter(unit_key(u, level) for u in kb.units(level))


# -- tests -------------------------------------------------------------------


def test_sample_corpus_is_complete(sample_dir):
    assert len(list(sample_dir.glob("*.txt"))) == 28


@pytest.mark.parametrize("path", SAMPLE_FILES or [None], ids=lambda p: p.name if p else "missing")
def test_every_sample_file_loads(sample_dir, fresh_kb, path):
    units, urls = read_units(path)
    distinct = {fu.key(3) for fu in units}
    assert fresh_kb.load(path) == len(distinct)
    assert fresh_kb.stats(3).units == len(distinct)
    [source] = fresh_kb.sources()
    assert source["units"] == len(units)
    assert source["urls"] == list(dict.fromkeys(urls))


@pytest.fixture(scope="module")
def sample_kb(sample_dir):
    with KnowledgeBase([sample_dir]) as kb:
        yield kb


def test_merged_figures(sample_kb, sample_dir):
    universal, _ = algorithm_1(sorted(sample_dir.glob("*.txt")))
    expected = figures(universal)
    got = {
        level: (sample_kb.stats(level).object_nodes, sample_kb.stats(level).units)
        for level in (1, 2, 3)
    }
    assert got == expected
    assert got == PINNED


def test_merged_figures_columns(sample_kb):
    for level in (1, 2, 3):
        s = sample_kb.stats(level)
        assert s.motion_nodes == s.units
        assert s.total_nodes == s.object_nodes + s.motion_nodes


def test_merged_units_are_algorithm_1s(sample_kb, sample_dir):
    universal, _ = algorithm_1(sorted(sample_dir.glob("*.txt")))
    for level in (1, 2, 3):
        # one representative per class of equal units
        expected = Counter({fu.key(level): 1 for fu in universal})
        assert kb_unit_keys(sample_kb, level) == expected


def test_provenance(sample_kb, sample_dir):
    _, sources = algorithm_1(sorted(sample_dir.glob("*.txt")))
    by_key = {unit_key(u, 3): list(u.sources) for u in sample_kb.units(3)}
    assert by_key == sources
    shared = [k for k, files in sources.items() if len(files) > 1]
    assert shared, "the sample corpus shares units between files"


def test_merged_file_round_trips(sample_kb, sample_dir, tmp_path, capsys):
    out = tmp_path / "universal.txt"
    assert main(["merge", str(sample_dir), "-o", str(out)]) == 0
    assert "548 units" in capsys.readouterr().out
    with KnowledgeBase([out]) as back:
        for level in (1, 2, 3):
            assert kb_unit_keys(back, level) == kb_unit_keys(sample_kb, level)
            assert back.stats(level) == sample_kb.stats(level)
    # and the independent reader sees the same universal FOON in the file
    universal, _ = algorithm_1([out])
    assert figures(universal) == PINNED
