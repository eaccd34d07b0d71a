"""Similarity sources, overrides and the Prolog cache.

``foonlogic.similarity`` and ``kb/generalize/similarity.pl``.
"""

from __future__ import annotations

import itertools
import os

import pytest

from foonlogic.kb import KnowledgeBase
from foonlogic.similarity import (
    SimilarityDataError,
    cache_pairs,
    get_source,
    label_forms,
    most_similar,
    similarity,
)
from foonlogic.similarity.overrides import Overrides, OverridesError, load_overrides

PAIRS = [
    ("kale", "lettuce"),
    ("onion", "scallion"),
    ("knife", "scissors"),
    ("kale", "scissors"),
    ("honey", "sugar"),
    ("bowl", "pot"),
]


def _in_ci() -> bool:
    return os.environ.get("CI", "").strip().lower() not in ("", "0", "false", "no")


def _source_or_skip(name: str):
    try:
        return get_source(name)
    except SimilarityDataError as exc:
        if _in_ci():
            pytest.fail(f"{exc}; CI is set, and CI must run the {name} tests", pytrace=False)
        pytest.skip(str(exc))


@pytest.fixture(scope="session")
def wordnet():
    """The WordNet source, read once for the whole session."""
    return _source_or_skip("wordnet")


@pytest.fixture(scope="session")
def glove():
    return _source_or_skip("glove")


@pytest.fixture
def kb():
    k = KnowledgeBase()
    yield k
    k.close()


@pytest.fixture
def overrides():
    return Overrides({("corn starch", "flour"): 0.8, ("kale", "lettuce"): 0.3})


# -- the rules, on every source ---------------------------------------------


@pytest.mark.parametrize("name", ["wordnet", "glove", "overrides"])
def test_rules_hold_for_every_source(name, overrides):
    if name != "overrides":
        _source_or_skip(name)  # skip (or fail in CI) without its data
    src = get_source(name, overrides=overrides)
    for a, b in PAIRS + [("kale", "zorblax")]:
        assert similarity(a, b, src) == similarity(b, a, src)
        assert 0.0 <= similarity(a, b, src) <= 1.0
    for label in ("kale", "cutting board", "zorblax"):
        assert similarity(label, label, src) == 1.0
    assert similarity("kale", "zorblax", src) == 0.0
    assert similarity("qwxzy", "zorblax", src) == 0.0
    assert similarity("flour", "corn starch", src) == 0.8
    assert similarity("lettuce", "kale", src) == 0.3  # the override wins


def test_overrides_file(tmp_path):
    path = tmp_path / "ov.tsv"
    path.write_text("# comment\n\ncorn starch\tflour\t0.8\nprotein powder, milk, 0.5\n")
    ov = load_overrides(path)
    assert len(ov) == 2
    assert ov.get("flour", "corn starch") == 0.8
    assert ov.get("milk", "protein powder") == 0.5
    assert ov.get("milk", "flour") is None
    assert ov.labels() == {"corn starch", "flour", "protein powder", "milk"}


@pytest.mark.parametrize(
    "text, match",
    [("a\tb\n", ":1: expected"), ("a\tb\t2\n", "between 0 and 1"), ("a\tb\tmuch\n", "expected")],
)
def test_overrides_file_errors(text, match):
    with pytest.raises(OverridesError, match=match):
        Overrides.from_text(text)


def test_shipped_overrides_cover_missing_labels():
    src = get_source("overrides")
    assert similarity("corn starch", "flour", src) > 0
    assert similarity("muffin pan", "baking tray", src) > 0


def test_label_forms():
    assert label_forms("corn starch") == ["corn_starch", "cornstarch", "starch"]
    assert label_forms("stir-fried rice") == ["stir_fried_rice", "stirfriedrice", "rice"]
    assert label_forms("Kale") == ["kale"]
    assert label_forms("  ") == []


def test_most_similar_order(overrides):
    ov = Overrides({("kale", "lettuce"): 0.9, ("kale", "spinach"): 0.9, ("kale", "leek"): 0.5})
    src = get_source("overrides", overrides=ov)
    got = most_similar("kale", ["spinach", "leek", "lettuce", "kale", "knife"], src, top=3)
    assert got == [("lettuce", 0.9), ("spinach", 0.9), ("leek", 0.5)]


# -- the Prolog cache ------------------------------------------------------


def test_cache_matches_python(kb, overrides):
    src = get_source(
        "overrides", overrides=Overrides({("kale", "lettuce"): 0.86, ("onion", "scallion"): 0.94})
    )
    labels = ["kale", "lettuce", "onion", "scallion", "zorblax"]
    cache_pairs(kb, src, labels)
    for a, b in itertools.product(labels, repeat=2):
        assert kb.call("similarity", source=src.name, a=a, b=b) == pytest.approx(
            similarity(a, b, src)
        )
    got = kb.call("similar_labels", source=src.name, label="kale", threshold=0.5)
    assert got == [["lettuce", 0.86]]


def test_cache_scores_wordnet_into_prolog(kb, wordnet):
    labels = ["kale", "lettuce", "scissors", "knife"]
    n = cache_pairs(kb, wordnet, labels)
    assert n <= 6
    for a, b in itertools.combinations(labels, 2):
        assert kb.call("similarity", source="wordnet", a=b, b=a) == pytest.approx(
            similarity(a, b, wordnet), abs=1e-6
        )
    assert cache_pairs(kb, wordnet, labels) == 0  # nothing new to score


# -- WordNet on real pairs ----------------------------------------------------


@pytest.mark.parametrize(
    "a, b", [("kale", "lettuce"), ("onion", "scallion"), ("knife", "scissors")]
)
@pytest.mark.parametrize(
    "control", [("kale", "scissors"), ("onion", "knife"), ("lettuce", "scissors")]
)
def test_wordnet_similar_above_controls(wordnet, a, b, control):
    assert similarity(a, b, wordnet) > similarity(*control, wordnet) + 0.2


def test_wordnet_ignores_slang_senses(wordnet):
    # as 'boodle' (money) kale and lettuce would be the same synset, score 1.0
    assert 0.8 < similarity("kale", "lettuce", wordnet) < 1.0


def test_wordnet_label_forms(wordnet):
    assert wordnet.knows("muffin pan")  # head noun 'pan'
    assert wordnet.knows("cutting board")  # cutting_board
    assert not wordnet.knows("zorblax")
    assert wordnet.score("zorblax", "kale") is None


def test_wordnet_lexnames_restrict_senses(wordnet):
    assert all(s.lexname() in wordnet.lexnames for s in wordnet.synsets("salt"))


# -- GloVe ------------------------------------------------------------------


def test_glove_pairs(glove):
    assert similarity("kale", "lettuce", glove) > similarity("kale", "scissors", glove)
    assert similarity("knife", "scissors", glove) > similarity("knife", "honey", glove)


def test_glove_multiword_and_unknown(glove):
    assert glove.knows("cutting board")
    assert glove.score("qwxzyq", "kale") is None
    assert 0 < similarity("olive oil", "vegetable oil", glove) <= 1
