"""The two bridges: janus-swi and pyswip see one Prolog and answer alike.

The rest of the suite runs once per bridge (``FOONLOGIC_ENGINE``, see the
Makefile); this file loads both bridges in one process and checks that
they give the same answers about the same facts.
"""

from __future__ import annotations

import os

import pytest

from foonlogic import FoonSyntaxError, KnowledgeBase
from foonlogic.engine import get_engine
from foonlogic.engine.base import NoSolution, ensure_swipl_on_path
from foonlogic.engine.janus_engine import JanusEngine
from foonlogic.engine.pyswip_engine import PyswipEngine


@pytest.fixture(scope="module")
def bridges():
    ensure_swipl_on_path()
    return JanusEngine(), PyswipEngine()


def test_engine_follows_the_environment():
    wanted = os.environ.get("FOONLOGIC_ENGINE", "janus").strip().lower() or "janus"
    assert get_engine().name == wanted


def test_both_bridges_see_the_same_facts(bridges, fixtures_dir):
    janus, pyswip = bridges
    store = "test_engines_shared"
    try:
        janus.call(store, "load_file", {"path": str(fixtures_dir / "orange_juice.txt")})
        pyswip.call(store, "load_file", {"path": str(fixtures_dir / "extras.txt")})
        for level in (1, 2, 3):
            assert janus.call(store, "stats", {"level": level}) == pyswip.call(
                store, "stats", {"level": level}
            )
            assert janus.call(store, "units", {"level": level}) == pyswip.call(
                store, "units", {"level": level}
            )
        assert janus.call(store, "unit_count") == pyswip.call(store, "unit_count") == 6
        assert janus.call_all(store, "objects", {"level": 1}) == pyswip.call_all(
            store, "objects", {"level": 1}
        )
    finally:
        janus.call(store, "drop_store")


def test_knowledge_bases_on_each_bridge_agree(bridges, fixtures_dir):
    janus, pyswip = bridges
    paths = [fixtures_dir / "quoted.txt", fixtures_dir / "extras.txt"]
    with KnowledgeBase(paths, engine=janus) as a, KnowledgeBase(paths, engine=pyswip) as b:
        assert a.store != b.store
        assert [a.stats(level) for level in (1, 2, 3)] == [b.stats(level) for level in (1, 2, 3)]
        assert a.units() == b.units()
        assert a.objects(3) == b.objects(3)
        rates = [u.success_rate for u in b.units() if u.success_rate is not None]
        assert rates == [0.85, 1.0] and all(isinstance(r, float) for r in rates)


def test_errors_alike(bridges, tmp_path):
    bad = tmp_path / "bad.txt"
    bad.write_text("O\tx\nM\tm\nO\ty\tz\n//\n")
    errors = []
    for engine in bridges:
        with KnowledgeBase(engine=engine) as kb, pytest.raises(FoonSyntaxError) as info:
            kb.load(bad)
        errors.append((info.value.path, info.value.line, info.value.text, info.value.reason))
    assert errors[0] == errors[1] == (str(bad), 3, "O\ty\tz", errors[0][3])


def test_failure_alike(bridges):
    for engine in bridges:
        with pytest.raises(NoSolution):
            engine.call("test_engines_empty", "unit", {"id": 12345})
        engine.call("test_engines_empty", "drop_store")
