"""Make-like loading and the provenance round trip, from Python.

Loading a file again is a no-op when its content is unchanged and a
replacement when it changed; a universal FOON written by ``kb.write`` and
read back names the original files and lines as its units' sources
(checked on the real sample corpus)."""

from __future__ import annotations

import json

import pytest

from foonlogic import FoonSyntaxError, KnowledgeBase
from foonlogic.kb import FileLoad


def _unit_text(motion: str) -> str:
    return f"O\tx\nM\t{motion}\nO\ty\n//\n"


def test_unchanged_file_is_a_no_op(fresh_kb, fixtures_dir):
    f = fixtures_dir / "orange_juice.txt"
    assert fresh_kb.load_file_report(f) == FileLoad(str(f), "loaded", 3, 0)
    before = (fresh_kb.sources(), fresh_kb.units(3))
    assert fresh_kb.load_file_report(f) == FileLoad(str(f), "unchanged", 0, 0)
    assert fresh_kb.load(f) == 0
    assert (fresh_kb.sources(), fresh_kb.units(3)) == before
    assert [s["units"] for s in fresh_kb.sources()] == [3]


def test_changed_file_replaces_its_units(fresh_kb, tmp_path):
    shared, mine = tmp_path / "shared.txt", tmp_path / "mine.txt"
    shared.write_text(_unit_text("a"))
    mine.write_text(_unit_text("a") + _unit_text("b"))
    fresh_kb.load(shared)
    fresh_kb.load(mine)
    mine.write_text(_unit_text("c"))
    report = fresh_kb.load_many([mine])
    assert report.reloaded == [str(mine)] and report.new_units == 1 and report.removed_units == 1
    assert sorted(u.motion for u in fresh_kb.units()) == ["a", "c"]
    [a] = [u for u in fresh_kb.units() if u.motion == "a"]
    assert a.sources == (str(shared),)
    assert {s["path"]: s["units"] for s in fresh_kb.sources()} == {str(shared): 1, str(mine): 1}


def test_failed_reload_keeps_the_kb(fresh_kb, tmp_path):
    f = tmp_path / "f.txt"
    f.write_text(_unit_text("a"))
    fresh_kb.load(f)
    f.write_text("O\tx\nM\tm\nO\ty\tz\n//\n")
    with pytest.raises(FoonSyntaxError):
        fresh_kb.load(f)
    assert [u.motion for u in fresh_kb.units()] == ["a"]
    f.write_text(_unit_text("a"))
    assert fresh_kb.load_file_report(f).status == "unchanged"


def _provenance(kb: KnowledgeBase) -> dict:
    """Every unit's level-3 identity -> its (source, line) pairs."""
    out = {}
    for d in kb.call("units", level=3):
        key = json.dumps([d["motion"], d["inputs"], d["outputs"]], sort_keys=True)
        out[key] = list(zip(d["sources"], d["source_lines"], strict=True))
    return out


def test_provenance_survives_write_and_read(sample_dir, tmp_path):
    universal = tmp_path / "universal.txt"
    with KnowledgeBase([sample_dir]) as merged:
        before = _provenance(merged)
        urls = {s["path"]: s["urls"] for s in merged.sources()}
        merged.write(universal)
    assert any(len(pairs) > 1 for pairs in before.values())  # the corpus shares units
    with KnowledgeBase([universal]) as back:
        assert _provenance(back) == before
        again = tmp_path / "again.txt"
        back.write(again)
    # each file's own URLs are in the file, and reading it back keeps them:
    # written again, the universal FOON is the same text
    written = universal.read_text()
    for path, file_urls in urls.items():
        for url in file_urls:
            assert f"# foonlogic-url:\t{url}\t{path}\n" in written
    assert again.read_text() == written
