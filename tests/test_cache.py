"""The compiled cache seen from Python: ``KnowledgeBase.load(..., cache=)``
and ``load_cached`` give the same knowledge base as reading the files, and
a stale cache is not used (tests/cache.plt covers every way of going
stale)."""

from __future__ import annotations

import os
import shutil

import pytest

from foonlogic import FoonSyntaxError, KnowledgeBase


@pytest.fixture
def corpus(tmp_path, fixtures_dir):
    d = tmp_path / "corpus"
    d.mkdir()
    for name in ("orange_juice.txt", "extras.txt", "levels_a.txt", "quoted.txt"):
        shutil.copy(fixtures_dir / name, d / name)
    return d


def _view(kb: KnowledgeBase):
    return (
        [kb.stats(level) for level in (1, 2, 3)],
        kb.units(1),
        kb.units(3),
        kb.objects(2),
        kb.sources(),
        kb.unit_classes(1),
    )


def test_cache_gives_the_same_kb(corpus, tmp_path):
    cache = tmp_path / "foon.cache"
    with KnowledgeBase() as first:
        assert first.load_cached([corpus], cache) == "sources"
        expected = _view(first)
    assert cache.exists()
    with KnowledgeBase() as second:
        assert second.load_cached([corpus], cache) == "cache"
        assert _view(second) == expected
    with KnowledgeBase([corpus]) as plain:
        assert _view(plain) == expected


def test_load_with_cache_keyword(corpus, tmp_path):
    cache = tmp_path / "foon.cache"
    with KnowledgeBase() as a:
        assert a.load(corpus, cache=cache) == 3 + 3 + 4 + 1
    with KnowledgeBase() as b:
        assert b.load(corpus, cache=cache) == 11
        assert len(b) == 11


def test_changed_file_is_read_again(corpus, tmp_path):
    cache = tmp_path / "foon.cache"
    with KnowledgeBase() as kb:
        kb.load_cached([corpus], cache)
    target = corpus / "quoted.txt"
    target.write_text("O\tx\nM\tm\nO\ty\n//\nO\ty\nM\tn\nO\tz\n//\n")
    st = target.stat()
    os.utime(target, (st.st_atime, st.st_mtime + 5))
    with KnowledgeBase() as kb:
        assert kb.load_cached([corpus], cache) == "sources"
        assert len(kb) == 3 + 3 + 4 + 2
    with KnowledgeBase() as kb:
        assert kb.load_cached([corpus], cache) == "cache"
        assert len(kb) == 12


def test_cache_into_a_loaded_kb_reads_the_files(corpus, tmp_path, fixtures_dir):
    cache = tmp_path / "foon.cache"
    with KnowledgeBase() as kb:
        kb.load_cached([corpus], cache)
    with KnowledgeBase([fixtures_dir / "levels_b.txt"]) as kb:
        assert kb.load_cached([corpus], cache) == "sources"
        assert len(kb) == 11 + 3 - 1  # levels_b shares one unit with levels_a


def test_bad_file_writes_no_cache(corpus, tmp_path):
    (corpus / "zz_bad.txt").write_text("O\tx\nM\tm\nO\ty\tz\n//\n")
    cache = tmp_path / "foon.cache"
    with KnowledgeBase() as kb, pytest.raises(FoonSyntaxError):
        kb.load_cached([corpus], cache)
    assert not cache.exists()
