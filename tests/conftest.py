"""Set-up shared by the whole test session; pytest loads this file first.

- The project's SWI-Prolog (``.swipl/bin``, built by ``scripts/setup.sh``)
  comes first on ``PATH``, for ``swipl`` subprocesses and for pyswip, which
  finds libswipl through ``swipl`` when it is imported.
- rerun's usage analytics stay off (see :func:`_rerun_analytics_off`).
- The similarity disk cache lives in a private folder for the session
  (see :func:`_similarity_cache_private`).
- Fixtures :func:`shared_dir` and :func:`foon_sample_dir` (also called
  :func:`sample_dir`) give the real FOON data beside the repository
  (``../shared``): tests using them skip with a reason when it is absent,
  and fail instead when the environment variable ``CI`` is set, because CI
  always has it.
- The bridge is chosen by ``FOONLOGIC_ENGINE`` (``janus`` or ``pyswip``);
  the Makefile runs the whole suite once with each.
- :func:`kb` is one read-only knowledge base for the session, loaded with
  the embedded examples (``kb/examples``); :func:`fresh_kb` is an empty one
  per test, for tests that load, merge or clear.  Doctests get ``kb`` and
  ``EXAMPLES`` in their namespace.
"""

from __future__ import annotations

import atexit
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SHARED = Path(os.environ.get("FOONLOGIC_SHARED_DIR", ROOT.parent / "shared"))


def _swipl_first_on_path() -> None:
    bin_dir = ROOT / ".swipl" / "bin"
    if (bin_dir / "swipl").exists():
        rest = [p for p in os.environ.get("PATH", "").split(os.pathsep) if p != str(bin_dir)]
        os.environ["PATH"] = os.pathsep.join([str(bin_dir), *rest])


def _rerun_analytics_off() -> None:
    """Give every rerun process of the session a config with analytics off.

    rerun-sdk 0.41 has no environment variable that disables analytics (no
    ``RERUN_DISABLE_ANALYTICS``).  The SDK calls the tests make (``rr.init``,
    ``rr.save``, logging) collect nothing; the ``rerun`` executable (the
    viewer, ``rerun rrd ...``) does, unless ``CI`` is set or its config file
    ``$XDG_CONFIG_HOME/rerun/analytics.json`` says it is disabled.  ``CI``
    also decides here whether missing data may be skipped, so instead
    ``XDG_CONFIG_HOME`` points at a private folder in which
    ``rerun analytics disable`` writes that file, in its own format.
    """
    config_home = tempfile.mkdtemp(prefix="foonlogic-tests-config-")
    atexit.register(shutil.rmtree, config_home, ignore_errors=True)
    os.environ["XDG_CONFIG_HOME"] = config_home
    rerun = shutil.which("rerun", path=str(ROOT / ".venv" / "bin")) or shutil.which("rerun")
    if rerun is None:
        return
    # CI=1 in this one command keeps the command itself from collecting.
    subprocess.run(
        [rerun, "analytics", "disable"],
        env={**os.environ, "CI": "1"},
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        timeout=60,
        check=False,
    )


def _similarity_cache_private() -> None:
    """Keep the similarity disk cache of the session in a private folder.

    foonlogic keeps computed similarity scores in ``~/.cache/foonlogic``
    (``foonlogic/similarity/cache.py``); tests must neither read a user's
    scores nor leave files there.
    """
    cache_home = tempfile.mkdtemp(prefix="foonlogic-tests-similarity-")
    atexit.register(shutil.rmtree, cache_home, ignore_errors=True)
    os.environ["FOONLOGIC_SIMILARITY_CACHE"] = cache_home


_swipl_first_on_path()
_rerun_analytics_off()
_similarity_cache_private()


def _in_ci() -> bool:
    return os.environ.get("CI", "").strip().lower() not in ("", "0", "false", "no")


def _need(path: Path, what: str) -> None:
    reason = f"{what} not found at {path} (../shared beside the repository)"
    if _in_ci():
        pytest.fail(f"{reason}; CI is set, and CI must run these tests", pytrace=False)
    pytest.skip(reason)


@pytest.fixture(scope="session")
def shared_dir() -> Path:
    """The shared data folder beside the repository (``FOONLOGIC_SHARED_DIR`` overrides)."""
    if not SHARED.is_dir():
        _need(SHARED, "the shared data folder")
    return SHARED


@pytest.fixture(scope="session")
def foon_sample_dir(shared_dir: Path) -> Path:
    """``../shared/foon-sample``: the 28 FOON files of the public FOON-111 set."""
    path = shared_dir / "foon-sample"
    if not any(path.glob("*.txt")):
        _need(path, "the FOON sample files (*.txt)")
    return path


@pytest.fixture(scope="session")
def sample_dir(foon_sample_dir: Path) -> Path:
    """The same as :func:`foon_sample_dir`: ``../shared/foon-sample``."""
    return foon_sample_dir


FIXTURES = ROOT / "tests" / "fixtures" / "core"


@pytest.fixture(scope="session")
def fixtures_dir() -> Path:
    """``tests/fixtures/core``: the small FOON files of the core tests."""
    return FIXTURES


def _examples_or_fixtures() -> list[Path]:
    from foonlogic.kb import EXAMPLES

    if any(EXAMPLES.glob("*.txt")):
        return [EXAMPLES]
    return sorted(FIXTURES.glob("*.txt"))  # until kb/examples/ holds files


@pytest.fixture(scope="session")
def kb():
    """A knowledge base loaded with the embedded examples, shared by the session.

    Read-only: tests that load, merge or clear use :func:`fresh_kb`.
    """
    from foonlogic import KnowledgeBase

    base = KnowledgeBase(_examples_or_fixtures())
    yield base
    base.close()


@pytest.fixture
def fresh_kb():
    """An empty knowledge base of its own for one test, dropped afterwards."""
    from foonlogic import KnowledgeBase

    base = KnowledgeBase()
    yield base
    base.close()


@pytest.fixture(autouse=True)
def _doctest_names(request, doctest_namespace):
    """``kb`` and ``EXAMPLES`` for the doctests of foonlogic/ (only those ask)."""
    if isinstance(request.node, pytest.DoctestItem):
        from foonlogic.kb import EXAMPLES

        doctest_namespace["EXAMPLES"] = EXAMPLES
        doctest_namespace["kb"] = request.getfixturevalue("kb")


@pytest.fixture(scope="module")
def fix_kb():
    """One knowledge base per FOON of ``tests/fixtures/semantics``, loaded on first use
    (the execution-semantics and PDDL tests share them)."""
    from foonlogic.kb import KnowledgeBase

    folder = Path(__file__).resolve().parent / "fixtures" / "semantics"
    kbs: dict[str, KnowledgeBase] = {}

    def get(name: str) -> KnowledgeBase:
        if name not in kbs:
            kbs[name] = KnowledgeBase([folder / f"{name}.txt"])
        return kbs[name]

    yield get
    for kb in kbs.values():
        kb.close()


@pytest.fixture(scope="module")
def random_kb(tmp_path_factory):
    """An empty knowledge base and a folder for the random FOONs of one test module
    (``tests/random_foons.py``); each example clears the base and loads its own."""
    from foonlogic import KnowledgeBase

    base = KnowledgeBase()
    yield base, tmp_path_factory.mktemp("random_foons")
    base.close()
