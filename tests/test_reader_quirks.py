"""Real FOON data as it is (issue 10): the variants public data sets use
load, degenerate units are skipped with a warning naming file, line and
reason, ``--strict``/``strict=True`` makes them errors, the JSON unit-list
format of FOON course tools is read and written, and what the reader
cannot read (FIFOs, devices, link loops, files cut off) gets the right
message (issue 11, item 8)."""

from __future__ import annotations

import json
import os
import subprocess
import time
from collections import Counter
from pathlib import Path

import pytest

from foonlogic import FoonPathError, FoonSyntaxError, KnowledgeBase, Node, State
from foonlogic.cli import build_parser, main

ROOT = Path(__file__).resolve().parents[1]
QUIRKS = Path(__file__).resolve().parent / "fixtures" / "quirks"
CORE = Path(__file__).resolve().parent / "fixtures" / "core"
QUIRKS_TXT = QUIRKS / "foon_111_quirks.txt"
COURSE_JSON = QUIRKS / "course_units.json"


def _counts(kb: KnowledgeBase) -> list:
    return [kb.stats(level) for level in (1, 2, 3)]


def _keys(kb: KnowledgeBase, level: int) -> Counter:
    return Counter(
        (
            u.motion,
            frozenset(Counter(n.key(level) for n in u.inputs).items()),
            frozenset(Counter(n.key(level) for n in u.outputs).items()),
        )
        for u in kb.units(level)
    )


# -- the variants of FOON-111 and of course FOONs ---------------------------


def test_quirks_load_and_degenerate_units_are_skipped(fresh_kb, caplog):
    fresh_kb.load(QUIRKS_TXT)
    by_motion = {u.motion: u for u in fresh_kb.units()}
    assert list(by_motion) == ["turn on", "melt", "chop", "fry"]
    assert [(w.line, w.skipped) for w in fresh_kb.warnings()] == [(3, True), (10, True)]
    first, second = fresh_kb.warnings()
    assert Path(first.path) == QUIRKS_TXT
    assert "unit skipped (lines 3-8)" in first.message and "without output objects" in first.message
    assert "no motion line" in second.message
    assert [r.getMessage() for r in caplog.records] == [str(first), str(second)]
    assert str(first).startswith(f"{QUIRKS_TXT}:3: unit skipped")
    turn_on = by_motion["turn on"]
    egg = Node("egg", (State("under", "cooking pan"),))
    assert egg in turn_on.inputs and egg in turn_on.outputs  # both spellings, one state
    assert Node("stove", (State("off"),)) in turn_on.inputs  # 'S<TAB>off<TAB>'
    assert [by_motion[m].time for m in ("turn on", "melt", "chop", "fry")] == [
        ("Assumed", "Assumed"),
        ("0:34", "0:36"),
        ("0:26", "0:39"),
        ("1:10", "1:11"),
    ]


def test_intervals_are_kept_and_written_back(fresh_kb, tmp_path):
    fresh_kb.load(QUIRKS_TXT)
    chop = next(d for d in fresh_kb.call("units", level=3) if d["motion"] == "chop")
    assert chop["time"]["intervals"] == [["0:26", "0:31"], ["0:33", "0:35"], ["0:37", "0:39"]]
    out = tmp_path / "out.txt"
    fresh_kb.write(out)
    assert "\tchop\t<0:26-0:31,0:33-0:35,0:37-0:39>\n" in out.read_text()


def test_strict_makes_degenerate_units_errors(fresh_kb):
    with pytest.raises(FoonSyntaxError) as info:
        fresh_kb.load(QUIRKS_TXT, strict=True)
    assert (info.value.line, info.value.text) == (8, "//")
    assert "without output objects" in info.value.reason
    assert len(fresh_kb) == 0 and fresh_kb.warnings() == []


def test_strict_rejects_a_file_loaded_before_with_warnings(fresh_kb):
    fresh_kb.load(QUIRKS_TXT)
    with pytest.raises(FoonSyntaxError):
        fresh_kb.load(QUIRKS_TXT, strict=True)
    assert len(fresh_kb) == 4


def test_file_cut_off_is_warned(fresh_kb, tmp_path):
    cut = tmp_path / "cut.txt"
    cut.write_bytes(b"O\tbread\nS\twhole\nM\tslice\nO\tbre")
    fresh_kb.load(cut)
    messages = [(w.line, w.message) for w in fresh_kb.warnings()]
    assert [line for line, _ in messages] == [4, 4]
    assert "does not end with a line end" in messages[0][1]
    assert "ends inside the unit that starts at line 1" in messages[1][1]
    with pytest.raises(FoonSyntaxError) as info:
        KnowledgeBase().load(cut, strict=True)
    assert info.value.line == 4


def test_bare_cr_line_ends_are_read(fresh_kb, tmp_path):
    text = (CORE / "orange_juice.txt").read_bytes()
    cr = tmp_path / "cr.txt"
    cr.write_bytes(text.replace(b"\n", b"\r"))
    fresh_kb.load(cr)
    with KnowledgeBase([CORE / "orange_juice.txt"]) as lf:
        assert _counts(fresh_kb) == _counts(lf)
        assert [u.sources and u.motion for u in fresh_kb.units()] == [u.motion for u in lf.units()]
    assert fresh_kb.warnings() == []


# -- the JSON unit list ---------------------------------------------------


def test_course_json_units(fresh_kb):
    assert fresh_kb.load(COURSE_JSON) == 2
    [warning] = fresh_kb.warnings()
    assert (warning.line, warning.skipped) == (6, True)
    assert "unit 2 skipped: it has no output_nodes" in warning.message
    first = fresh_kb.units()[0]
    assert first.motion == "pick-and-place"
    assert Node("egg", (State("in", "carton"), State("whole"))) in first.inputs
    assert Node("bowl", (State("contains"),), ("egg",)) in first.outputs
    assert [s for u in fresh_kb.units() for s in u.sources] == [str(COURSE_JSON)] * 2
    # the course form's identity is the text's: the same unit in text is no new unit
    assert fresh_kb.load(QUIRKS / "same_as_json_unit3.txt") == 0


def test_json_detected_by_content(fresh_kb, tmp_path):
    copy = tmp_path / "units.txt"
    copy.write_bytes(COURSE_JSON.read_bytes())
    assert fresh_kb.load(copy) == 2


def test_json_schema_error_names_unit_and_key(fresh_kb, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(
        '[\n{"input_nodes": [{"label": "a"}], "motion_node": "m",\n'
        ' "output_nodes": [{"label": "b", "states": 5}]}\n]\n'
    )
    with pytest.raises(FoonSyntaxError) as info:
        fresh_kb.load(bad)
    assert info.value.line == 2
    assert info.value.reason == "unit 1: output_nodes[1].states: expected a list, not the number 5"


def _round_trip_json(paths, tmp_path) -> None:
    with KnowledgeBase(paths) as text_kb:
        out = tmp_path / "units.json"
        text_kb.write(out)
        units = json.loads(out.read_text(encoding="utf-8"))
        assert isinstance(units, list) and len(units) == len(text_kb)
        assert set(units[0]) == {"input_nodes", "motion_node", "output_nodes"}
        assert set(units[0]["input_nodes"][0]) == {"label", "states", "ingredients", "container"}
        with KnowledgeBase([out]) as json_kb:
            assert _counts(json_kb) == _counts(text_kb)
            for level in (1, 2, 3):
                assert _keys(json_kb, level) == _keys(text_kb, level)
            assert json_kb.warnings() == []


def test_text_written_as_json_reads_back_the_same(tmp_path):
    _round_trip_json(sorted(CORE.glob("*.txt")) + [QUIRKS_TXT], tmp_path)


def test_sample_written_as_json_reads_back_the_same(sample_dir, tmp_path):
    _round_trip_json([sample_dir], tmp_path)


def test_merge_writes_json_unit_list(tmp_path, capsys):
    out = tmp_path / "merged.json"
    assert main(["merge", str(CORE / "orange_juice.txt"), str(COURSE_JSON), "-o", str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    with (
        KnowledgeBase([out]) as back,
        KnowledgeBase([CORE / "orange_juice.txt", COURSE_JSON]) as original,
    ):
        assert _counts(back) == _counts(original)


def test_folder_means_txt_and_foon_json_files(fresh_kb, tmp_path):
    (tmp_path / "a.txt").write_bytes((CORE / "orange_juice.txt").read_bytes())
    (tmp_path / "b.json").write_bytes(COURSE_JSON.read_bytes())
    (tmp_path / "kitchen.json").write_text('[{"label": "egg", "states": ["whole"]}]')
    assert [Path(f).name for f in fresh_kb.files(tmp_path)] == ["a.txt", "b.json"]
    fresh_kb.load(tmp_path)
    assert len(fresh_kb) == 5


# -- files the reader cannot read ----------------------------------------


@pytest.fixture
def odd_folder(tmp_path):
    folder = tmp_path / "odd"
    folder.mkdir()
    (folder / "a.txt").write_bytes((CORE / "orange_juice.txt").read_bytes())
    os.mkfifo(folder / "fifo.txt")
    (folder / "dangling.txt").symlink_to(folder / "nowhere.txt")
    (folder / "loop1.txt").symlink_to(folder / "loop2.txt")
    (folder / "loop2.txt").symlink_to(folder / "loop1.txt")
    return folder


def test_folder_entries_that_are_no_files_are_warned_about(fresh_kb, odd_folder, caplog):
    fresh_kb.load(odd_folder)
    assert len(fresh_kb) == 3
    found = {Path(w.path).name: w.message for w in fresh_kb.warnings()}
    assert set(found) == {"fifo.txt", "dangling.txt", "loop1.txt", "loop2.txt"}
    assert "FIFO" in found["fifo.txt"]
    assert "does not exist" in found["dangling.txt"] and "nowhere.txt" in found["dangling.txt"]
    assert "loop" in found["loop1.txt"]
    assert len(caplog.records) == 4


def test_strict_folder_entry_is_an_error(fresh_kb, odd_folder):
    with pytest.raises(FoonPathError):
        fresh_kb.load(odd_folder, strict=True)
    assert len(fresh_kb) == 0


@pytest.mark.parametrize(
    "kind, words",
    [
        ("fifo", "FIFO"),
        ("device", "character device"),
        ("loop", "leads back to itself"),
        ("dangling", "does not exist"),
        ("missing", "no such file or folder"),
    ],
)
def test_path_messages(fresh_kb, tmp_path, kind, words):
    path = tmp_path / "x.txt"
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "device":
        path = Path("/dev/zero")
    elif kind == "loop":
        path.symlink_to(path)
    elif kind == "dangling":
        path.symlink_to(tmp_path / "gone.txt")
    started = time.monotonic()
    with pytest.raises(FoonPathError) as info:
        fresh_kb.load(path)
    assert time.monotonic() - started < 10
    assert words in str(info.value) and str(path) in str(info.value)


# -- the command line ------------------------------------------------------


def test_stats_warnings_on_stderr_and_in_json(capsys):
    assert main(["stats", str(QUIRKS_TXT)]) == 0
    out, err = capsys.readouterr()
    assert "2 units skipped (warnings above)" in out
    lines = err.splitlines()
    assert lines[0].startswith(f"foonlogic: warning: {QUIRKS_TXT}:3: unit skipped")
    assert lines[1].startswith(f"foonlogic: warning: {QUIRKS_TXT}:10: unit skipped")
    assert main(["stats", "--json", str(QUIRKS_TXT)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [(Path(w["path"]), w["line"]) for w in data["warnings"]] == [
        (QUIRKS_TXT, 3),
        (QUIRKS_TXT, 10),
    ]
    assert all(set(w) == {"path", "line", "message"} for w in data["warnings"])
    assert data["skipped_units"] == 2 and data["levels"]["3"]["units"] == 4


def test_stats_strict(capsys):
    assert main(["stats", "--strict", str(QUIRKS_TXT)]) == 1
    err = capsys.readouterr().err
    assert f"foonlogic: error: {QUIRKS_TXT}:8: the unit ends without output objects" in err


def test_warnings_from_a_cached_load(tmp_path, capsys):
    cache = tmp_path / "cache"
    for _ in range(2):
        assert main(["stats", "--json", "--cache", str(cache), str(QUIRKS_TXT)]) == 0
        out, err = capsys.readouterr()
        assert [w["line"] for w in json.loads(out)["warnings"]] == [3, 10]
        assert err.count("foonlogic: warning:") == 2
    assert main(["stats", "--strict", "--cache", str(cache), str(QUIRKS_TXT)]) == 1
    assert ":8: the unit ends without output objects" in capsys.readouterr().err


def test_every_loading_command_has_strict():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    seen = 0
    for name, p in sub.choices.items():
        options = {o for a in p._actions for o in a.option_strings}
        nested = [
            a for a in p._actions if getattr(a, "choices", None) and isinstance(a.choices, dict)
        ]
        parsers = [p] if not nested else list(nested[0].choices.values())
        for q in parsers:
            options = {o for a in q._actions for o in a.option_strings}
            if "--cache" in options or "--foon" in options:
                assert "--strict" in options, name
                seen += 1
    assert seen >= 8
    prolog = {o for a in sub.choices["prolog"]._actions for o in a.option_strings}
    assert "--strict" in prolog


def test_prolog_strict(tmp_path):
    exe = str(ROOT / ".venv" / "bin" / "foonlogic")
    run = subprocess.run(
        [exe, "prolog", "--strict", str(QUIRKS_TXT), "--", "-g", "halt"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 1 and "without output objects" in run.stderr
    run = subprocess.run(
        [exe, "prolog", str(QUIRKS_TXT), "--", "-g", "halt"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0 and "unit skipped" in run.stderr
