"""The KnowledgeBase API: loading, figures, units and objects per level,
independence of knowledge bases in one process."""

from __future__ import annotations

from pathlib import Path

import pytest

from foonlogic import KnowledgeBase, Node, State, Stats
from foonlogic.kb import EXAMPLES


@pytest.fixture
def levels_kb(fixtures_dir):
    with KnowledgeBase([fixtures_dir / "levels_a.txt", fixtures_dir / "levels_b.txt"]) as kb:
        yield kb


def test_session_kb_holds_the_examples(kb, fixtures_dir):
    files = {Path(s["path"]).name for s in kb.sources()}
    expected = {p.name for p in EXAMPLES.glob("*.txt")} or {
        p.name for p in fixtures_dir.glob("*.txt")
    }
    assert files == expected
    assert len(kb) == kb.stats(3).units > 0


def test_stats(levels_kb):
    assert levels_kb.stats(1) == Stats(1, 4, 4, 8, 4)
    assert levels_kb.stats(2) == Stats(2, 7, 5, 12, 5)
    assert levels_kb.stats() == Stats(3, 9, 6, 15, 6)


@pytest.mark.parametrize("level", [0, 4, "1", None])
def test_bad_level(levels_kb, level):
    with pytest.raises(ValueError, match="level must be 1, 2 or 3"):
        levels_kb.stats(level)


def test_units_per_level(levels_kb):
    assert [len(levels_kb.units(level)) for level in (1, 2, 3)] == [4, 5, 6]
    assert [u.id for u in levels_kb.iter_units(2)] == [u.id for u in levels_kb.units(2)]


def test_unit_classes(levels_kb):
    classes = levels_kb.unit_classes(1)
    assert sorted(classes) == [u.id for u in levels_kb.units(3)]
    reps = {u.id for u in levels_kb.units(1)}
    assert set(classes.values()) == reps
    # a class member equals its representative at that level
    for uid, rep in classes.items():
        a, b = levels_kb.unit(uid), levels_kb.unit(rep)
        assert a.motion == b.motion
        assert sorted(n.key(1) for n in a.inputs) == sorted(n.key(1) for n in b.inputs)


def test_unit_by_id(levels_kb):
    first = levels_kb.units(3)[0]
    assert levels_kb.unit(first.id) == first
    with pytest.raises(KeyError):
        levels_kb.unit(999_999)


def test_objects_cut_to_level(levels_kb):
    assert sorted(n.label for n in levels_kb.objects(1)) == ["bowl", "knife", "mango", "whisk"]
    assert all(n.states == () and n.ingredients == () for n in levels_kb.objects(1))
    assert all(n.ingredients == () for n in levels_kb.objects(2))
    assert Node("bowl", (State("mixed"),), ("egg", "milk", "salt")) in levels_kb.objects(3)


def test_files_of_a_folder(fresh_kb, tmp_path):
    for name in ("b.txt", "a.txt", "c.md"):
        (tmp_path / name).write_text("O\tx\nM\tm\nO\ty\n//\n")
    assert [Path(f).name for f in fresh_kb.files(tmp_path)] == ["a.txt", "b.txt"]


def test_knowledge_bases_are_independent(fixtures_dir):
    with KnowledgeBase([fixtures_dir / "orange_juice.txt"]) as a, KnowledgeBase() as b:
        b.load(fixtures_dir / "extras.txt")
        assert (len(a), len(b)) == (3, 3)
        assert {u.motion for u in a.units()} == {"wash", "slice", "squeeze"}
        assert {u.motion for u in b.units()} == {"stir", "rinse", "pour"}


def test_clear(fresh_kb, fixtures_dir):
    fresh_kb.load(fixtures_dir / "orange_juice.txt")
    fresh_kb.clear()
    assert len(fresh_kb) == 0 and fresh_kb.sources() == []
    assert fresh_kb.load(fixtures_dir / "orange_juice.txt") == 3


def test_one_path_as_it_is(fixtures_dir):
    # a str is a path, not an iterable of one-letter paths
    with (
        KnowledgeBase(str(fixtures_dir / "orange_juice.txt")) as one,
        KnowledgeBase([fixtures_dir / "orange_juice.txt"]) as listed,
    ):
        assert one.stats(3) == listed.stats(3) and one.stats(3).units > 0


@pytest.mark.parametrize("method", ["write", "write_json"])
def test_write_errors_name_the_path(tmp_path, fixtures_dir, method):
    from foonlogic.errors import FoonPathError

    with KnowledgeBase(fixtures_dir / "orange_juice.txt") as kb:
        for target, reason in [
            (tmp_path / "no" / "x.txt", "no such folder"),
            (tmp_path, "it is a folder"),
        ]:
            with pytest.raises(FoonPathError, match=f"cannot write {target}: {reason}"):
                getattr(kb, method)(target)
    assert list(tmp_path.iterdir()) == []  # no temporary file left behind
