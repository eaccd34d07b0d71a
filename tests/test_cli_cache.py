"""``--cache DIR`` / ``--no-cache`` on the commands that load FOONs.

The cache is off unless ``--cache`` or ``$FOONLOGIC_CACHE_DIR`` says
otherwise; with it, the figures are those of reading the text, a valid
cache file is reused as it is, and a changed FOON file is read again."""

from __future__ import annotations

import json
import shutil

import pytest

from foonlogic import KnowledgeBase
from foonlogic.cli import build_parser, main
from foonlogic.cli.common import CACHE_ENV, cache_file, open_kb


@pytest.fixture
def corpus(tmp_path, fixtures_dir):
    d = tmp_path / "corpus"
    d.mkdir()
    for name in ("orange_juice.txt", "levels_a.txt"):
        shutil.copy(fixtures_dir / name, d / name)
    return d


@pytest.fixture(autouse=True)
def _no_cache_env(monkeypatch):
    monkeypatch.delenv(CACHE_ENV, raising=False)


def _run(capsys, *argv):
    code = main(list(map(str, argv)))
    out, err = capsys.readouterr()
    return code, out, err


def _figures(paths) -> dict:
    with KnowledgeBase(paths) as kb:
        return {str(level): kb.stats(level).to_json() for level in (1, 2, 3)}


def test_stats_with_cache(capsys, tmp_path, corpus):
    cache_dir = tmp_path / "cache" / "deeper"  # made when missing
    code, out, err = _run(capsys, "stats", corpus, "--json", "--cache", cache_dir)
    assert code == 0 and err == ""
    [cache] = list(cache_dir.iterdir())
    assert cache == cache_file(cache_dir, [corpus])
    first = cache.stat().st_mtime_ns
    assert json.loads(out)["levels"] == _figures([corpus])
    # the second run reads the cache (not rewritten) and gives the same figures
    code, out2, _ = _run(capsys, "stats", corpus, "--json", "--cache", cache_dir)
    assert code == 0 and out2 == out
    assert cache.stat().st_mtime_ns == first


def test_changed_file_is_read_again(capsys, tmp_path, corpus):
    cache_dir = tmp_path / "cache"
    _run(capsys, "stats", corpus, "--json", "--cache", cache_dir)
    (corpus / "levels_a.txt").write_text("O\tx\nM\tm\nO\ty\n//\n")
    code, out, _ = _run(capsys, "stats", corpus, "--json", "--cache", cache_dir)
    assert code == 0
    assert json.loads(out)["levels"] == _figures([corpus])
    assert json.loads(out)["levels"]["3"]["units"] == 3 + 1


def test_no_cache_by_default(capsys, tmp_path, corpus, monkeypatch):
    monkeypatch.chdir(tmp_path)
    before = sorted(tmp_path.rglob("*"))
    assert _run(capsys, "stats", corpus)[0] == 0
    assert sorted(tmp_path.rglob("*")) == before


def test_environment_names_the_default(capsys, tmp_path, corpus, monkeypatch):
    monkeypatch.setenv(CACHE_ENV, str(tmp_path / "envcache"))
    assert _run(capsys, "stats", corpus)[0] == 0
    assert len(list((tmp_path / "envcache").iterdir())) == 1


def test_no_cache_overrides_the_environment(capsys, tmp_path, corpus, monkeypatch):
    monkeypatch.setenv(CACHE_ENV, str(tmp_path / "envcache"))
    assert _run(capsys, "stats", corpus, "--no-cache")[0] == 0
    assert not (tmp_path / "envcache").exists()


def test_cache_and_no_cache_exclude_each_other(capsys, tmp_path, corpus):
    with pytest.raises(SystemExit) as info:
        main(["stats", str(corpus), "--cache", str(tmp_path), "--no-cache"])
    assert info.value.code == 2


def test_keep_going_with_cache_reports_bad_files(capsys, tmp_path, corpus):
    (corpus / "b_bad.txt").write_text("O\tx\nM\tm\nO\ty\tz\n//\n")
    cache_dir = tmp_path / "cache"
    code, out, err = _run(capsys, "stats", corpus, "--json", "--keep-going", "--cache", cache_dir)
    assert code == 1
    data = json.loads(out)
    assert data["files"] == 2 and [e["line"] for e in data["errors"]] == [3]
    assert f"{corpus / 'b_bad.txt'}:3:" in err
    assert list(cache_dir.iterdir()) == []  # nothing cached from a bad corpus


def test_bad_file_with_cache_without_keep_going(capsys, tmp_path, corpus):
    (corpus / "b_bad.txt").write_text("O\tx\nM\tm\nO\ty\tz\n//\n")
    code, out, err = _run(capsys, "stats", corpus, "--cache", tmp_path / "cache")
    assert code == 1 and out == ""
    assert err.startswith(f"foonlogic: error: {corpus / 'b_bad.txt'}:3:")


def test_unusable_cache_folder(capsys, tmp_path, corpus):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    code, _, err = _run(capsys, "stats", corpus, "--cache", blocker / "sub")
    assert code == 1
    assert (
        err.startswith("foonlogic: error: cannot use the cache folder") and "Traceback" not in err
    )


@pytest.mark.parametrize("order", ["cache_first", "foon_first"])
def test_foon_option_carries_the_cache(tmp_path, corpus, order):
    argv = ["analyze", "motions", "--json"]
    opts = (["--cache", str(tmp_path / "c")], ["--foon", str(corpus)])
    for opt in opts if order == "cache_first" else opts[::-1]:
        argv += opt
    args = build_parser().parse_args(argv)
    assert list(args.foon) == [str(corpus)]
    assert args.cache_dir == tmp_path / "c"


def test_foon_command_uses_the_cache(capsys, tmp_path, corpus):
    cache_dir = tmp_path / "c"
    code, out, _ = _run(
        capsys, "analyze", "motions", "--foon", corpus, "--json", "--cache", cache_dir
    )
    assert code == 0
    assert cache_file(cache_dir, [corpus]).exists()
    code, out2, _ = _run(capsys, "analyze", "motions", "--foon", corpus, "--json", "--no-cache")
    assert out2 == out


def test_open_kb_through_the_cache(tmp_path, corpus):
    kb = open_kb([str(corpus)], tmp_path / "c")
    try:
        assert cache_file(tmp_path / "c", [corpus]).exists()
        assert [kb.stats(level).to_json() for level in (1, 2, 3)] == [
            _figures([corpus])[str(level)] for level in (1, 2, 3)
        ]
    finally:
        kb.close()


def test_every_command_with_foon_has_the_cache_options():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    seen = 0

    def walk(p):
        nonlocal seen
        opts = {o for a in p._actions for o in a.option_strings}
        if "--foon" in opts and not p.prog.endswith(" prolog"):  # swipl loads, never a cache
            seen += 1
            assert {"--cache", "--no-cache"} <= opts, p.prog
        for a in p._actions:
            if a.dest == "command" or a.__class__.__name__ == "_SubParsersAction":
                for child in a.choices.values():
                    walk(child)

    for child in sub.choices.values():
        walk(child)
    assert seen > 0
