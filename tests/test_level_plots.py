"""``stats --plot`` and ``expand --table … --plot``: sizes per level drawn (issue 12, item 8)."""

from __future__ import annotations

import pytest

from foonlogic.cli import main
from foonlogic.kb import EXAMPLES

PNG = b"\x89PNG\r\n\x1a\n"


def _run(capsys, argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("suffix", ["png", "svg"])
def test_stats_plot(tmp_path, capsys, suffix):
    out_file = tmp_path / f"stats.{suffix}"
    code, out, err = _run(capsys, ["stats", EXAMPLES, "--plot", out_file])
    assert code == 0
    assert "level" in out and f"wrote {out_file}" in err
    data = out_file.read_bytes()
    if suffix == "png":
        assert data[:8] == PNG
    else:
        text = data.decode()
        assert "<svg" in text
        for level in ("level 1", "level 2", "level 3"):
            assert level in text
    assert [p.name for p in tmp_path.iterdir()] == [out_file.name]  # no temporary left


def test_stats_plot_refuses_other_formats(tmp_path, capsys):
    # the one --plot rule (docs/cli.md): the format is the extension, one matplotlib writes
    with pytest.raises(SystemExit) as exc:
        main(["stats", str(EXAMPLES), "--plot", str(tmp_path / "x.gif")])
    assert exc.value.code == 2
    assert "the format of a plot is its extension: give" in capsys.readouterr().err
    assert not (tmp_path / "x.gif").exists()


def test_stats_plot_bad_folder_fails_before_loading(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main(["stats", str(EXAMPLES), "--plot", str(tmp_path / "no" / "x.png")])
    assert "no such folder" in capsys.readouterr().err


def test_expand_table_plot(tmp_path, capsys):
    out_file = tmp_path / "exp.svg"
    code, out, err = _run(
        capsys,
        ["expand", EXAMPLES, "--source", "overrides", "--table", "0.95", "0.9", "--plot", out_file],
    )
    assert code == 0, err
    assert "FOON-EXP" in out and f"wrote {out_file}" in err
    svg = out_file.read_text()
    assert "similarity threshold" in svg and "not expanded" in svg


def test_expand_plot_needs_table(tmp_path, capsys):
    code, out, err = _run(
        capsys, ["expand", EXAMPLES, "-o", tmp_path / "e.txt", "--plot", tmp_path / "p.png"]
    )
    assert code == 1 and "--plot draws the --table" in err
    assert not (tmp_path / "e.txt").exists()
