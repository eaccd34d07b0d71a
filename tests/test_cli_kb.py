"""The knowledge-base commands: ``foonlogic stats`` and ``foonlogic merge``.

Bad input gives one clear message on stderr and exit status 1, never a
Python traceback; ``merge -o`` writes its output whole or not at all."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

from foonlogic import KnowledgeBase
from foonlogic.cli import main
from foonlogic.kb import EXAMPLES

ROOT = Path(__file__).resolve().parents[1]
FOONLOGIC = ROOT / ".venv" / "bin" / "foonlogic"
BAD = "O\tonion\nS\twhole\nM\tchop\nO\tonion\nM\tdice\nO\tx\n//\n"  # two motions, line 5


@pytest.fixture
def corpus(tmp_path, fixtures_dir):
    """A folder of two good files and one bad one between them."""
    d = tmp_path / "corpus"
    d.mkdir()
    (d / "a.txt").write_bytes((fixtures_dir / "orange_juice.txt").read_bytes())
    (d / "b_bad.txt").write_text(BAD)
    (d / "c.txt").write_bytes((fixtures_dir / "levels_a.txt").read_bytes())
    return d


def _run(capsys, *argv):
    code = main(list(map(str, argv)))
    out, err = capsys.readouterr()
    return code, out, err


def _figures(paths) -> dict:
    with KnowledgeBase(paths) as kb:
        return {str(level): kb.stats(level).to_json() for level in (1, 2, 3)}


def test_stats_json_shape(capsys, fixtures_dir):
    files = [fixtures_dir / "orange_juice.txt", fixtures_dir / "extras.txt"]
    code, out, err = _run(capsys, "stats", *files, "--json")
    assert code == 0 and err == ""
    data = json.loads(out)
    assert set(data) == {"files", "unchanged", "levels", "errors", "warnings", "skipped_units"}
    assert data["files"] == 2 and data["errors"] == [] and data["unchanged"] == []
    assert set(data["levels"]) == {"1", "2", "3"}
    for figures in data["levels"].values():
        assert {"object_nodes", "motion_nodes", "units"} <= set(figures)
        assert all(isinstance(v, int) for v in figures.values())
    assert data["levels"] == _figures(files)


def test_stats_default_is_the_examples(capsys):
    code, out, _ = _run(capsys, "stats", "--json")
    assert code == 0
    data = json.loads(out)
    assert data["files"] == len(list(EXAMPLES.glob("*.txt"))) + len(
        list(EXAMPLES.glob("weighted/*.txt"))
    )
    assert data["levels"] == _figures([EXAMPLES, EXAMPLES / "weighted"])


def test_stats_table(capsys, fixtures_dir):
    code, out, _ = _run(
        capsys, "stats", fixtures_dir / "levels_a.txt", fixtures_dir / "levels_b.txt"
    )
    assert code == 0
    rows = {line.split()[0]: line.split()[1:] for line in out.splitlines()[2:]}
    assert rows == {
        "1": ["4", "4", "8", "4"],
        "2": ["7", "5", "12", "5"],
        "3": ["9", "6", "15", "6"],
    }


def test_stats_stops_at_first_bad_file(capsys, corpus):
    code, out, err = _run(capsys, "stats", corpus, "--json")
    assert code == 1
    assert out == ""
    lines = err.splitlines()
    assert lines[0] == (
        f"foonlogic: error: {corpus / 'b_bad.txt'}:5: a second motion line in one "
        "unit (the unit's motion is 'chop'); end the unit with // first"
    )
    assert lines[1].strip() == "M\tdice"
    assert "Traceback" not in err


def test_stats_keep_going(capsys, corpus):
    code, out, err = _run(capsys, "stats", corpus, corpus / "missing.txt", "--json", "--keep-going")
    assert code == 1
    data = json.loads(out)
    assert data["files"] == 2
    assert data["levels"] == _figures([corpus / "a.txt", corpus / "c.txt"])
    assert [(Path(e["path"]).name, e["line"]) for e in data["errors"]] == [
        ("b_bad.txt", 5),
        ("missing.txt", None),
    ]
    assert "second motion line" in data["errors"][0]["message"]
    assert "Traceback" not in err
    # every error is on stderr too, one line each, file:line: reason
    lines = err.splitlines()
    assert len(lines) == 2
    assert lines[0].startswith(f"foonlogic: error: {corpus / 'b_bad.txt'}:5: a second motion line")
    assert lines[1].startswith(f"foonlogic: error: {corpus / 'missing.txt'}: ")


def test_stats_keep_going_all_good(capsys, fixtures_dir):
    code, out, _ = _run(
        capsys, "stats", fixtures_dir / "orange_juice.txt", "--keep-going", "--json"
    )
    assert code == 0 and json.loads(out)["errors"] == []


def test_stats_keep_going_text_output(capsys, corpus):
    code, out, err = _run(capsys, "stats", corpus, "--keep-going")
    assert code == 1
    assert out.splitlines()[0] == "2 file(s) loaded"
    assert f"foonlogic: error: {corpus / 'b_bad.txt'}:5: a second motion line" in err


def test_stats_same_file_twice(capsys, fixtures_dir):
    f = fixtures_dir / "orange_juice.txt"
    code, out, err = _run(capsys, "stats", f, f, "--json")
    assert code == 0 and err == ""
    data = json.loads(out)
    assert data["unchanged"] == [str(f)]
    assert data["levels"] == _figures([f])
    code, out, _ = _run(capsys, "stats", f, f)
    assert out.splitlines()[0] == "2 file(s) loaded (1 given twice: unchanged, loaded once)"


def test_stats_missing_path(capsys, tmp_path):
    code, out, err = _run(capsys, "stats", tmp_path / "nothing.txt")
    assert code == 1 and out == ""
    assert err.startswith("foonlogic: error: ") and "nothing.txt" in err
    assert len(err.splitlines()) == 1


def test_merge_writes_universal_foon(capsys, tmp_path, fixtures_dir):
    out_file = tmp_path / "universal.txt"
    files = [fixtures_dir / "levels_a.txt", fixtures_dir / "levels_b.txt"]
    code, out, _ = _run(capsys, "merge", *files, "-o", out_file)
    assert code == 0
    assert out.strip() == f"wrote {out_file}: 6 units from 2 file(s)"
    assert _figures([out_file]) == _figures(files)


def test_merge_json_export(capsys, tmp_path, fixtures_dir):
    out_file, json_file = tmp_path / "u.txt", tmp_path / "u.json"
    code, _, _ = _run(
        capsys, "merge", fixtures_dir / "orange_juice.txt", "-o", out_file, "--json", json_file
    )
    assert code == 0
    data = json.loads(json_file.read_text())
    assert len(data["units"]) == 3 and data["format"] == "foonlogic-units"


def test_failed_merge_leaves_no_output(capsys, tmp_path, corpus):
    out_file = tmp_path / "out" / "universal.txt"
    out_file.parent.mkdir()
    code, out, err = _run(capsys, "merge", corpus, "-o", out_file)
    assert code == 1
    assert not out_file.exists()
    assert list(out_file.parent.iterdir()) == []  # no temporary file either
    assert "b_bad.txt:5" in err and "Traceback" not in err


def test_failed_merge_keeps_old_output(capsys, tmp_path, corpus, fixtures_dir):
    out_file = tmp_path / "universal.txt"
    assert _run(capsys, "merge", fixtures_dir / "extras.txt", "-o", out_file)[0] == 0
    before = out_file.read_bytes()
    assert _run(capsys, "merge", corpus, "-o", out_file)[0] == 1
    assert out_file.read_bytes() == before


def test_merge_keep_going_writes_good_files(capsys, tmp_path, corpus):
    out_file = tmp_path / "universal.txt"
    code, _, err = _run(capsys, "merge", corpus, "-o", out_file, "--keep-going")
    assert code == 1
    assert "b_bad.txt:5" in err
    assert _figures([out_file]) == _figures([corpus / "a.txt", corpus / "c.txt"])


@pytest.mark.parametrize("option", ["-o", "--json"])
def test_merge_into_missing_folder_fails_before_loading(capsys, tmp_path, fixtures_dir, option):
    out = tmp_path / "out.txt"
    bad = str(tmp_path / "no" / "such" / "out.txt")
    outputs = {"-o": str(out), "--json": str(tmp_path / "out.json"), option: bad}
    with pytest.raises(SystemExit) as info:  # a usage error: nothing is loaded or written
        main(
            [
                "merge",
                str(fixtures_dir / "orange_juice.txt"),
                "-o",
                outputs["-o"],
                "--json",
                outputs["--json"],
            ]
        )
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert f"no such folder for {bad}" in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


def test_merge_onto_a_folder(capsys, tmp_path, fixtures_dir):
    with pytest.raises(SystemExit):
        main(["merge", str(fixtures_dir / "orange_juice.txt"), "-o", str(tmp_path)])
    assert "is a folder, not a file to write" in capsys.readouterr().err


def test_cache_option_on_a_file(capsys, tmp_path, fixtures_dir):
    afile = tmp_path / "afile"
    afile.write_text("")
    code, _, err = _run(capsys, "stats", fixtures_dir / "orange_juice.txt", "--cache", afile)
    assert code == 1
    assert err.strip() == f"foonlogic: error: cannot use the cache folder {afile}: not a folder"


@pytest.mark.parametrize(
    "argv",
    [
        ["stats", "{bad}"],
        ["merge", "{bad}", "-o", "{out}"],
        ["stats", "{bad}", "--keep-going", "--json"],
    ],
)
def test_no_traceback_in_a_real_process(tmp_path, argv):
    bad = tmp_path / "bad.txt"
    bad.write_bytes(b"O\tbo\xffwl\nM\tmix\nO\tbowl\n//\n")
    args = [a.format(bad=bad, out=tmp_path / "out.txt") for a in argv]
    run = subprocess.run([str(FOONLOGIC), *args], capture_output=True, text=True, timeout=120)
    assert run.returncode == 1
    assert "Traceback" not in run.stderr
    if "--json" in argv:  # with --keep-going the errors are part of the JSON too
        [error] = json.loads(run.stdout)["errors"]
        assert (error["path"], error["line"]) == (str(bad), 1)
        assert "not UTF-8 text" in error["message"]
    assert f"{bad}:1: the line holds bytes that are not UTF-8 text" in run.stderr
    assert not (tmp_path / "out.txt").exists()


@pytest.mark.parametrize("command", ["stats", "merge", "prolog"])
def test_help(capsys, command):
    with pytest.raises(SystemExit) as info:
        main([command, "--help"])
    assert info.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith(f"usage: foonlogic {command}")
    assert "--help" in out
