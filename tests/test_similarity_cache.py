"""The similarity disk cache and the fast WordNet scorer (``foonlogic/similarity/``)."""

from __future__ import annotations

import itertools
import json
import logging
import os
import shutil
import subprocess
import sys

import pytest

from foonlogic import similarity as sim
from foonlogic.cli import main
from foonlogic.kb import EXAMPLES, KnowledgeBase
from foonlogic.similarity import (
    SimilarityDataError,
    cache_pairs,
    get_source,
    most_similar,
    similarity,
)
from foonlogic.similarity.cache import FORMAT, ScoreCache, default_cache_dir
from foonlogic.similarity.overrides import Overrides

T_NAME = "t_wordnet_cache"
LABELS = [
    "kale",
    "lettuce",
    "spinach",
    "onion",
    "scallion",
    "knife",
    "scissors",
    "bowl",
    "pot",
    "honey",
    "sugar",
    "cutting board",
    "muffin pan",
    "corn starch",
    "zorblax",
]
PAIRS = list(itertools.combinations(LABELS, 2))


def _in_ci() -> bool:
    return os.environ.get("CI", "").strip().lower() not in ("", "0", "false", "no")


def _need(exc: Exception):
    if _in_ci():
        pytest.fail(f"{exc}; CI is set, and CI must run the WordNet tests", pytrace=False)
    pytest.skip(str(exc))


@pytest.fixture
def fresh_wordnet():
    """A new WordNetSource each call, as a new process would have: its own memory, no disk cache."""
    from foonlogic.similarity.wordnet import WordNetSource

    try:
        WordNetSource()
    except SimilarityDataError as exc:
        _need(exc)
    return WordNetSource


def _with_cache(src, folder, name=None):
    if name is not None:
        src.name = name  # its own Prolog facts, apart from the session's "wordnet" ones
    src.disk_cache = ScoreCache(folder, src.cache_name, src.fingerprint())
    return src


# -- the cache file ------------------------------------------------------------


def test_round_trip_and_symmetry(tmp_path):
    c = ScoreCache(tmp_path, "toy", {"scorer": 1})
    c.add({("lettuce", "kale"): 0.86, ("kale", "zorblax"): None})
    assert c.save()
    data = json.loads((tmp_path / "toy.json").read_text())
    assert data["format"] == FORMAT and data["fingerprint"] == {"scorer": 1}
    again = ScoreCache(tmp_path, "toy", {"scorer": 1})
    found, missing = again.lookup([("kale", "lettuce"), ("zorblax", "kale"), ("kale", "onion")])
    assert found == {("kale", "lettuce"): 0.86, ("zorblax", "kale"): None}
    assert missing == [("kale", "onion")]
    assert (again.hits, again.misses) == (2, 1)


def test_nothing_new_nothing_written(tmp_path):
    c = ScoreCache(tmp_path, "toy", {"scorer": 1})
    assert not c.save()
    assert not (tmp_path / "toy.json").exists()


def test_stale_fingerprint_ignored_with_warning(tmp_path, caplog):
    old = ScoreCache(tmp_path, "toy", {"data": "A"})
    old.add({("kale", "lettuce"): 0.86})
    old.save()
    new = ScoreCache(tmp_path, "toy", {"data": "B"})
    with caplog.at_level(logging.WARNING, logger="foonlogic.similarity.cache"):
        found, missing = new.lookup([("kale", "lettuce")])
    assert found == {} and missing == [("kale", "lettuce")]
    assert "stale" in caplog.text
    new.add({("kale", "lettuce"): 0.5})
    new.save()  # replaced, now made for B
    assert json.loads((tmp_path / "toy.json").read_text())["fingerprint"] == {"data": "B"}
    assert ScoreCache(tmp_path, "toy", {"data": "B"}).lookup([("kale", "lettuce")])[0] == {
        ("kale", "lettuce"): 0.5
    }


def _filled(tmp_path, n=200):
    c = ScoreCache(tmp_path, "toy", {"scorer": 1})
    c.add({(f"a{i}", f"b{i}"): i / n for i in range(n)})
    c.save()
    return tmp_path / "toy.json"


@pytest.mark.parametrize(
    "damage", ["truncate", "garbage", "empty", "bad score", "bad index", "other format"]
)
def test_damaged_file_ignored_and_rebuilt(tmp_path, caplog, damage):
    path = _filled(tmp_path)
    text = path.read_text()
    data = json.loads(text)
    if damage == "truncate":
        path.write_text(text[: len(text) // 2])
    elif damage == "garbage":
        path.write_bytes(b"\x00\xff not json")
    elif damage == "empty":
        path.write_text("")
    elif damage == "bad score":
        data["pairs"][3][2] = 7.5
        path.write_text(json.dumps(data))
    elif damage == "bad index":
        data["pairs"][3][0] = 10**6
        path.write_text(json.dumps(data))
    else:
        data["format"] = "something-else/9"
        path.write_text(json.dumps(data))
    c = ScoreCache(tmp_path, "toy", {"scorer": 1})
    with caplog.at_level(logging.WARNING, logger="foonlogic.similarity.cache"):
        assert c.lookup([("a1", "b1")]) == ({}, [("a1", "b1")])
    assert "corrupt" in caplog.text
    c.add({("a1", "b1"): 0.25})
    assert c.save()
    rebuilt = ScoreCache(tmp_path, "toy", {"scorer": 1})
    assert rebuilt.lookup([("a1", "b1")])[0] == {("a1", "b1"): 0.25}
    assert len(rebuilt) == 1


def test_unwritable_folder_warns_and_goes_on(tmp_path, caplog):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    c = ScoreCache(blocker / "cache", "toy", {"scorer": 1})
    c.add({("kale", "lettuce"): 0.86})
    with caplog.at_level(logging.WARNING, logger="foonlogic.similarity.cache"):
        assert not c.save()
    assert "cannot write" in caplog.text
    assert c.lookup([("kale", "lettuce")])[0] == {("kale", "lettuce"): 0.86}  # still in memory


def test_writers_merge_their_pairs(tmp_path):
    one = ScoreCache(tmp_path, "toy", {"scorer": 1})
    two = ScoreCache(tmp_path, "toy", {"scorer": 1})
    one.lookup([])
    two.lookup([])  # both read the (absent) file first
    one.add({("a", "b"): 0.1})
    two.add({("c", "d"): 0.2})
    one.save()
    two.save()  # sees one's file changed: keeps its pair
    found, missing = ScoreCache(tmp_path, "toy", {"scorer": 1}).lookup([("a", "b"), ("c", "d")])
    assert found == {("a", "b"): 0.1, ("c", "d"): 0.2} and missing == []


WRITER = """
import sys
from foonlogic.similarity.cache import ScoreCache
folder, w = sys.argv[1], int(sys.argv[2])
for r in range(15):
    c = ScoreCache(folder, "toy", {"scorer": 1})
    c.add({(f"w{w}", f"r{r}-{i}"): (w * 1000 + r * 10 + i) / 10 ** 5 for i in range(50)})
    c.save()
"""


def test_concurrent_writers_never_leave_half_a_file(tmp_path):
    procs = [
        subprocess.Popen([sys.executable, "-c", WRITER, str(tmp_path), str(w)]) for w in range(3)
    ]
    reads = 0
    while any(p.poll() is None for p in procs):
        path = tmp_path / "toy.json"
        if path.exists():
            data = json.loads(path.read_text())  # never half-written
            assert data["format"] == FORMAT
            reads += 1
    assert [p.wait() for p in procs] == [0, 0, 0]
    want = {
        (f"w{w}", f"r{r}-{i}"): (w * 1000 + r * 10 + i) / 10**5
        for w in range(3)
        for r in range(15)
        for i in range(50)
    }
    found, missing = ScoreCache(tmp_path, "toy", {"scorer": 1}).lookup(want)
    assert missing == []  # the lock: no writer lost a save
    assert found == want  # and no score is mixed up
    assert not list(tmp_path.glob(".*.tmp"))  # no temporary file left behind
    assert reads > 0


# -- where the cache lives ------------------------------------------------------


def test_default_folder(monkeypatch, tmp_path):
    monkeypatch.setenv("FOONLOGIC_SIMILARITY_CACHE", str(tmp_path / "mine"))
    assert default_cache_dir() == tmp_path / "mine"
    for off in ("off", "0", "false", "NO"):
        monkeypatch.setenv("FOONLOGIC_SIMILARITY_CACHE", off)
        assert default_cache_dir() is None
    monkeypatch.delenv("FOONLOGIC_SIMILARITY_CACHE")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert default_cache_dir() == tmp_path / "xdg" / "foonlogic" / "similarity"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert default_cache_dir() == tmp_path / "home" / ".cache" / "foonlogic" / "similarity"


def test_get_source_cache_argument(fresh_wordnet, tmp_path, monkeypatch):
    monkeypatch.setenv("FOONLOGIC_SIMILARITY_CACHE", str(tmp_path / "env"))
    assert get_source("wordnet").disk_cache.path == tmp_path / "env" / "wordnet.json"
    assert (
        get_source("wordnet", cache=tmp_path / "x").disk_cache.path
        == tmp_path / "x" / "wordnet.json"
    )
    assert get_source("wordnet", cache=False).disk_cache is None
    assert get_source("overrides").disk_cache is None  # nothing to keep
    monkeypatch.setenv("FOONLOGIC_SIMILARITY_CACHE", "off")
    assert get_source("wordnet").disk_cache is None


# -- WordNet: a second run reads the cache ---------------------------------------


def test_second_run_reads_scores_without_computing(fresh_wordnet, tmp_path):
    first = _with_cache(fresh_wordnet(), tmp_path)
    got = first.scores(PAIRS)
    assert first.computed == len(PAIRS)
    assert (tmp_path / "wordnet.json").is_file()
    second = _with_cache(fresh_wordnet(), tmp_path)
    again = second.scores(PAIRS)
    assert again == got  # the same numbers, exactly
    assert second.computed == 0  # and none computed
    assert second.disk_cache.hits == len(PAIRS)
    assert second._wn_reader is None  # WordNet itself was never opened
    uncached = fresh_wordnet()
    assert {p: uncached.score(*p) for p in PAIRS} == got


def test_only_new_pairs_computed(fresh_wordnet, tmp_path):
    _with_cache(fresh_wordnet(), tmp_path).scores(PAIRS[:40])
    src = _with_cache(fresh_wordnet(), tmp_path)
    src.scores(PAIRS)
    assert src.computed == len(PAIRS) - 40
    assert len(ScoreCache(tmp_path, src.cache_name, src.fingerprint())) == len(PAIRS)


def test_cache_pairs_into_prolog_from_the_disk_cache(fresh_wordnet, tmp_path):
    labels = LABELS[:8]
    _with_cache(fresh_wordnet(), tmp_path, T_NAME).scores(itertools.combinations(labels, 2))
    src = _with_cache(fresh_wordnet(), tmp_path, T_NAME)
    with KnowledgeBase() as kb:
        try:
            n = cache_pairs(kb, src, labels)
            assert n == len(labels) * (len(labels) - 1) // 2
            assert src.computed == 0
            for a, b in itertools.combinations(labels, 2):
                assert kb.call("similarity", source=T_NAME, a=a, b=b) == pytest.approx(
                    similarity(a, b, src), abs=1e-6
                )
            assert kb.call("similarity_count", source=T_NAME) > 0
        finally:
            kb.call("similarity_clear", source=T_NAME)
            sim._PUSHED.pop((id(kb.engine), T_NAME), None)


def test_changed_overrides_apply_to_cached_scores(fresh_wordnet, tmp_path):
    # The file holds WordNet's own scores; the overrides go on top at lookup,
    # so new overrides take effect with the cache still read (nothing recomputed).
    _with_cache(fresh_wordnet(), tmp_path).scores([("kale", c) for c in LABELS if c != "kale"])
    before = most_similar("kale", LABELS, _with_cache(fresh_wordnet(), tmp_path), top=3)
    assert before[0][0] in ("lettuce", "spinach")
    src = _with_cache(fresh_wordnet(), tmp_path)
    src.overrides = Overrides({("kale", "zorblax"): 0.99, ("kale", "lettuce"): 0.1})
    after = most_similar("kale", LABELS, src, top=3)
    assert after[0] == ("zorblax", 0.99)
    assert ("lettuce", 0.1) not in after
    assert src.computed == 0
    src.name = T_NAME
    with KnowledgeBase() as kb:
        try:
            cache_pairs(kb, src, ["kale", "lettuce", "zorblax"])
            assert kb.call("similarity", source=T_NAME, a="lettuce", b="kale") == 0.1
            assert kb.call("similarity", source=T_NAME, a="kale", b="zorblax") == 0.99
        finally:
            sim.push_overrides(kb, get_source("wordnet").overrides)  # the session's again
            kb.call("similarity_clear", source=T_NAME)
            sim._PUSHED.pop((id(kb.engine), T_NAME), None)


def test_other_senses_other_file(fresh_wordnet, tmp_path):
    food = _with_cache(fresh_wordnet(lexnames={"noun.food"}), tmp_path)
    default = _with_cache(fresh_wordnet(), tmp_path)
    assert food.cache_name != default.cache_name
    assert food.fingerprint() != default.fingerprint()
    food.scores(PAIRS[:10])
    default.scores(PAIRS[:10])
    assert default.computed == 10  # not read from the food-only file


def test_changed_wordnet_data_is_another_fingerprint(fresh_wordnet, tmp_path):
    from foonlogic.similarity.wordnet import wordnet_data_dir, wordnet_fingerprint

    src_dir = wordnet_data_dir() / "corpora" / "wordnet"
    copy = tmp_path / "nltk" / "corpora" / "wordnet"
    copy.mkdir(parents=True)
    for name in ("data.noun", "index.noun", "noun.exc", "lexnames", "data.adj"):
        shutil.copy(src_dir / name, copy / name)
    same = wordnet_fingerprint(tmp_path / "nltk")
    assert same == wordnet_fingerprint(wordnet_data_dir())
    assert same["wordnet_version"] == "3.0"
    with open(copy / "noun.exc", "a", encoding="utf-8") as f:
        f.write("kales kale\n")
    changed = wordnet_fingerprint(tmp_path / "nltk")
    assert changed["data_sha256"] != same["data_sha256"]


# -- the fast scorer is NLTK's Wu-Palmer -------------------------------------------

KITCHEN = [
    "apple",
    "banana",
    "bread",
    "butter",
    "carrot",
    "cheese",
    "chicken",
    "egg",
    "flour",
    "garlic",
    "lemon",
    "milk",
    "oil",
    "pepper",
    "potato",
    "rice",
    "salt",
    "tomato",
    "cup",
    "fork",
    "glass",
    "ladle",
    "oven",
    "pan",
    "plate",
    "spoon",
    "whisk",
    "blender",
]


def test_fast_wup_equals_nltk(fresh_wordnet):
    src = fresh_wordnet()
    senses = {s for label in KITCHEN + LABELS for s in src.synsets(label)}
    assert len(senses) > 50
    for x, y in itertools.product(sorted(senses), repeat=2):
        assert src._wup(x, y) == x.wup_similarity(y), (x, y)


def test_label_scores_equal_nltk_best_sense_pair(fresh_wordnet):
    src = fresh_wordnet()
    for a, b in PAIRS:
        sa, sb = src.synsets(a), src.synsets(b)
        want = (
            None
            if not sa or not sb
            else min(
                1.0,
                max([0.0] + [s for x in sa for y in sb if (s := x.wup_similarity(y)) is not None]),
            )
        )
        assert src.score(a, b) == want, (a, b)


# -- GloVe --------------------------------------------------------------------------


def test_glove_cached_scores(tmp_path):
    from foonlogic.similarity.glove import GloveSource

    try:
        first = _with_cache(GloveSource(), tmp_path)
    except SimilarityDataError as exc:
        _need(exc)
    got = first.scores(PAIRS)
    assert first.computed == len(PAIRS)
    second = _with_cache(GloveSource(), tmp_path)
    assert second.scores(PAIRS) == got and second.computed == 0
    assert (tmp_path / "glove.json").is_file()


# -- the commands --------------------------------------------------------------------


def _expand(tmp_path, out, *options):
    return main(
        [
            "expand",
            str(EXAMPLES),
            "-o",
            str(tmp_path / out),
            "--threshold",
            "0.9",
            "--json",
            *options,
        ]
    )


def test_expand_cache_options(fresh_wordnet, tmp_path, capsys):
    folder = tmp_path / "simcache"
    assert _expand(tmp_path, "a.txt", "--similarity-cache", str(folder)) == 0
    first = json.loads(capsys.readouterr().out)
    assert (folder / "wordnet.json").is_file()
    assert _expand(tmp_path, "b.txt", "--no-similarity-cache") == 0
    second = json.loads(capsys.readouterr().out)
    assert first["levels"] == second["levels"] and first["new_units"] == second["new_units"]
    assert (tmp_path / "a.txt").read_text() == (tmp_path / "b.txt").read_text()


def test_no_cache_option_writes_nothing(fresh_wordnet, tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("FOONLOGIC_SIMILARITY_CACHE", str(tmp_path / "env"))
    assert main(["similar", "kale", "--top", "3", "--json", "--no-similarity-cache"]) == 0
    uncached = json.loads(capsys.readouterr().out)
    assert not (tmp_path / "env").exists()
    assert main(["similar", "kale", "--top", "3", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == uncached
    assert (tmp_path / "env" / "wordnet.json").is_file()
    assert len(uncached) == 3


def test_cache_options_exclusive_and_checked(tmp_path, capsys):
    with pytest.raises(SystemExit):  # an argparse usage error
        main(["similar", "kale", "--similarity-cache", str(tmp_path), "--no-similarity-cache"])
    assert "not allowed with" in capsys.readouterr().err
    afile = tmp_path / "f"
    afile.write_text("")
    assert main(["similar", "kale", "--source", "overrides", "--similarity-cache", str(afile)]) == 1
    assert "not a folder" in capsys.readouterr().err


def test_damaged_cache_is_one_warning_line_on_stderr(fresh_wordnet, tmp_path, capsys):
    # A new process, as a user runs it: the in-process source remembers its scores.
    folder = tmp_path / "simcache"
    assert main(["similar", "kale", "--top", "3", "--json", "--similarity-cache", str(folder)]) == 0
    first = json.loads(capsys.readouterr().out)
    (folder / "wordnet.json").write_text("{ not json")
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "foonlogic",
            "similar",
            "kale",
            "--top",
            "3",
            "--json",
            "--similarity-cache",
            str(folder),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout) == first
    warnings = [line for line in run.stderr.splitlines() if "corrupt" in line]
    assert len(warnings) == 1 and warnings[0].startswith("foonlogic: warning: similarity cache")
    assert "Traceback" not in run.stderr


def test_knows_from_the_cache_without_opening_wordnet(fresh_wordnet, tmp_path):
    _with_cache(fresh_wordnet(), tmp_path).scores(PAIRS)
    src = _with_cache(fresh_wordnet(), tmp_path)
    assert src.knows("kale") and src.knows("cutting board")
    assert not src.knows("zorblax")  # only None scores, with known labels
    assert src._wn_reader is None  # answered from the cache alone
    assert src.disk_cache.knows("saffron") is None  # in no cached pair: the cache cannot tell
    assert src.knows("saffron") and src._wn_reader is not None
    uncached = fresh_wordnet()
    assert [uncached.knows(x) for x in LABELS] == [src.knows(x) for x in LABELS]


def test_cached_similar_text_output_does_not_open_wordnet(
    fresh_wordnet, tmp_path, monkeypatch, capsys
):
    import foonlogic.similarity.wordnet as wordnet

    folder = tmp_path / "simcache"
    runs = {}
    for opened in (True, False):
        # A new process each time: no source, no disk cache object in memory.
        monkeypatch.setattr(sim, "_SOURCE_CACHE", {})
        monkeypatch.setattr(sim, "_DISK_CACHES", {})
        if not opened:

            def refuse():
                raise AssertionError("a cached 'similar' opened WordNet")

            monkeypatch.setattr(wordnet, "_wordnet", refuse)
        for label in ("kale", "zorblax"):
            assert main(["similar", label, "--top", "3", "--similarity-cache", str(folder)]) == 0
            runs[opened, label] = capsys.readouterr()
    for label in ("kale", "zorblax"):
        assert runs[True, label] == runs[False, label]
    assert "cabbage" in runs[False, "kale"].out and runs[False, "kale"].err == ""
    assert "'zorblax' is unknown to wordnet" in runs[False, "zorblax"].err
