"""Every kind of bad input of issue 2 gives a FoonSyntaxError naming the
file, the line, the line's text and what was expected, and leaves the
knowledge base exactly as it was (checked through the figures and through
queries).  Degenerate units (no motion line, no outputs) are errors only
when loading strictly; otherwise they are skipped with a warning
(tests/test_reader_quirks.py)."""

from __future__ import annotations

from pathlib import Path

import pytest

from foonlogic import FoonPathError, FoonSyntaxError, KnowledgeBase

GOOD = "O\tbowl\nS\tempty\nM\tpour\nO\tbowl\nS\tfull\n//\n"

# name, file content (str, or bytes for non-text), line, text, words of the reason
BAD = [
    (
        "state_before_object",
        "S\twhole\nO\tonion\nM\tchop\nO\tonion\n//\n",
        1,
        "S\twhole",
        "must follow an object line",
    ),
    ("state_after_unit_end", GOOD + "S\tcut\n", 7, "S\tcut", "must follow an object line"),
    ("unit_without_motion", "O\tonion\nS\twhole\n//\n", 3, "//", "without a motion line"),
    ("unit_without_outputs", "O\tonion\nM\tchop\n//\n", 3, "//", "without output objects"),
    (
        "outputs_missing_at_end_of_file",
        GOOD + "O\tonion\nM\tchop\n",
        8,
        "(end of file)",
        "without output objects",
    ),
    ("unit_without_inputs", "M\tchop\nO\tonion\n//\n", 1, "M\tchop", "input objects"),
    (
        "two_motion_lines",
        "O\tonion\nM\tchop\nO\tonion\nM\tdice\nO\tx\n//\n",
        4,
        "M\tdice",
        "second motion line",
    ),
    (
        "unbalanced_open_brace",
        "O\tbowl\nS\tcontains\t{egg,salt\nM\tmix\nO\tbowl\n//\n",
        2,
        "S\tcontains\t{egg,salt",
        "unbalanced '{'",
    ),
    (
        "unbalanced_close_brace",
        "O\tbowl\nS\tcontains\tegg}\nM\tmix\nO\tbowl\n//\n",
        2,
        "S\tcontains\tegg}",
        "unbalanced '}'",
    ),
    (
        "unbalanced_open_bracket",
        "O\tbowl\nS\tin\t[cup\nM\tmix\nO\tbowl\n//\n",
        2,
        "S\tin\t[cup",
        "unbalanced '['",
    ),
    (
        "unbalanced_close_bracket",
        "O\tbowl\nS\tin\tcup]\nM\tmix\nO\tbowl\n//\n",
        2,
        "S\tin\tcup]",
        "unbalanced ']'",
    ),
    (
        "rate_not_numeric",
        "O1\tbowl\t0\nM1\tmix\t0:01\t0:02\trobot\thigh\nO1\tbowl\t0\n//\n",
        2,
        "M1\tmix\t0:01\t0:02\trobot\thigh",
        "success rate must be a plain decimal number",
    ),
    (
        "rate_out_of_range",
        "O1\tbowl\t0\nM1\tmix\t0:01\t0:02\trobot\t1.5\nO1\tbowl\t0\n//\n",
        2,
        "M1\tmix\t0:01\t0:02\trobot\t1.5",
        "from 0 to 1, not 1.5",
    ),
    (
        "rate_negative",
        "O1\tbowl\t0\nM1\tmix\t0:01\t0:02\trobot\t-0.2\nO1\tbowl\t0\n//\n",
        2,
        "M1\tmix\t0:01\t0:02\trobot\t-0.2",
        "from 0 to 1",
    ),
    (
        "id_not_a_number",
        "O12a\tbowl\t0\nM1\tmix\t0:01\t0:02\nO1\tbowl\t0\n//\n",
        1,
        "O12a\tbowl\t0",
        "must be a number, not '12a'",
    ),
    (
        "state_id_not_a_number",
        "O1\tbowl\t0\nSx\tempty\nM1\tmix\t1\t2\nO1\tbowl\t0\n//\n",
        2,
        "Sx\tempty",
        "after S must be a number",
    ),
    (
        "nul_byte",
        b"O\tbowl\nS\tem\x00pty\nM\tmix\nO\tbowl\n//\n",
        2,
        "S\tempty",
        "control character U+0000",
    ),
    ("latin1_byte", b"O\tcr\xe8me\nM\tmix\nO\tbowl\n//\n", 1, None, "not UTF-8 text"),
    (
        "control_character",
        b"O\tbowl\x1b[0m\nM\tmix\nO\tbowl\n//\n",
        1,
        None,
        "control character U+001B",
    ),
    ("bidi_override", "O\tbowl\u202e\nM\tmix\nO\tbowl\n//\n", 1, None, "bidirectional control"),
    (
        "rate_prolog_syntax",
        "O1\tbowl\t0\nM1\tmix\t0:01\t0:02\trobot\t0b1\nO1\tbowl\t0\n//\n",
        2,
        None,
        "plain decimal",
    ),
    (
        "nested_angle_time",
        "O1\tbowl\t0\nM1\tpour\t<<a,b>>\nO1\tbowl\t0\n//\n",
        2,
        None,
        "expected a time",
    ),
    (
        "huge_recipe_category",
        "O1\tbowl\t0\t" + "9" * 4400 + "\nM1\tmix\nO1\tbowl\t0\n//\n",
        1,
        None,
        "too many digits",
    ),
    (
        "unknown_line",
        "O\tbowl\nthis is prose\nM\tmix\nO\tbowl\n//\n",
        2,
        "this is prose",
        "not a FOON line",
    ),
    ("lower_case_kind", "o\tbowl\nM\tmix\nO\tbowl\n//\n", 1, "o\tbowl", "not a FOON line"),
    ("spaces_for_tabs", "O1 bowl 0\nM\tmix\nO\tbowl\n//\n", 1, "O1 bowl 0", "separated by tabs"),
    (
        "leading_space",
        "O\tbowl\n S\tempty\nM\tmix\nO\tbowl\n//\n",
        2,
        " S\tempty",
        "not with a space",
    ),
]


def _write(tmp_path: Path, name: str, content) -> Path:
    path = tmp_path / f"{name}.txt"
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    return path


def _state(kb: KnowledgeBase):
    """What a user sees of the KB: figures, units, objects and sources."""
    return (
        [kb.stats(level) for level in (1, 2, 3)],
        kb.units(3),
        kb.objects(3),
        kb.objects(1),
        kb.sources(),
        len(kb),
    )


@pytest.fixture
def loaded_kb(fresh_kb, fixtures_dir):
    fresh_kb.load(fixtures_dir / "orange_juice.txt")
    fresh_kb.load(fixtures_dir / "extras.txt")
    return fresh_kb


DEGENERATE = {"unit_without_motion", "unit_without_outputs", "outputs_missing_at_end_of_file"}


@pytest.mark.parametrize("name, content, line, text, reason", BAD, ids=[b[0] for b in BAD])
def test_bad_input_error(loaded_kb, tmp_path, name, content, line, text, reason):
    path = _write(tmp_path, name, content)
    before = _state(loaded_kb)
    with pytest.raises(FoonSyntaxError) as info:
        loaded_kb.load(path, strict=name in DEGENERATE)
    err = info.value
    assert Path(err.path) == path
    assert err.line == line
    if text is not None:
        assert err.text == text
    assert reason in err.reason
    assert str(path) in str(err) and f":{line}:" in str(err)
    assert _state(loaded_kb) == before


@pytest.mark.parametrize("name, content, line, text, reason", BAD[:6], ids=[b[0] for b in BAD[:6]])
def test_bad_unit_after_good_ones_adds_nothing(
    loaded_kb, tmp_path, name, content, line, text, reason
):
    # the good unit and the source URL before the error are not kept either
    prefix = "# Source:\thttps://example.org/bad.mp4\nO\tnew thing\nM\tmake\nO\tmade thing\n//\n"
    path = _write(tmp_path, name, prefix + content)
    before = _state(loaded_kb)
    with pytest.raises(FoonSyntaxError) as info:
        loaded_kb.load(path, strict=True)
    assert info.value.line == line + 5
    assert _state(loaded_kb) == before
    assert "new thing" not in {n.label for n in loaded_kb.objects(1)}


def test_non_text_shows_the_printable_part(fresh_kb, tmp_path):
    path = _write(tmp_path, "nul", b"O\tbo\x00wl\nM\tmix\nO\tbowl\n//\n")
    with pytest.raises(FoonSyntaxError) as info:
        fresh_kb.load(path)
    assert info.value.text == "O\tbowl"


def test_error_quotes_at_most_200_characters(fresh_kb, tmp_path):
    path = _write(tmp_path, "long", "O\tbowl\t" + "x" * 100_000 + "\nM\tmix\nO\tbowl\n//\n")
    with pytest.raises(FoonSyntaxError) as info:
        fresh_kb.load(path)
    assert len(info.value.text) < 260 and len(info.value.reason) < 260
    assert "100,007 characters in all" in info.value.text


def test_missing_path(loaded_kb, tmp_path):
    before = _state(loaded_kb)
    with pytest.raises(FoonPathError) as info:
        loaded_kb.load(tmp_path / "no such file.txt")
    assert "no such file.txt" in str(info.value)
    assert _state(loaded_kb) == before


def test_folder_stops_at_first_bad_file(fresh_kb, tmp_path):
    (tmp_path / "a.txt").write_text(GOOD)
    (tmp_path / "b.txt").write_text("O\tx\nS\tin\t[y\nM\tm\n//\n")
    (tmp_path / "c.txt").write_text("O\tz\nM\tm\nO\tzz\n//\n")
    with pytest.raises(FoonSyntaxError) as info:
        fresh_kb.load(tmp_path)
    assert Path(info.value.path).name == "b.txt"
    assert [Path(s["path"]).name for s in fresh_kb.sources()] == ["a.txt"]


def test_load_many_keep_going(fresh_kb, tmp_path):
    (tmp_path / "a.txt").write_text(GOOD)
    (tmp_path / "b.txt").write_text("O\tx\nM\tm\n//\n")
    (tmp_path / "c.txt").write_text("O\tz\nM\tm\nO\tzz\n//\n")
    report = fresh_kb.load_many([tmp_path, tmp_path / "none.txt"], keep_going=True, strict=True)
    assert [Path(f).name for f in report.files] == ["a.txt", "c.txt"]
    assert [(Path(f.path).name, f.line) for f in report.failures] == [
        ("b.txt", 3),
        ("none.txt", None),
    ]
    assert len(fresh_kb) == 2
