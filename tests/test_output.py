"""Safe output (foonlogic/output.py and kb/core/output.pl, rules in docs/outputs.md).

The same table of targets is written by the Python mechanism
(``open_output``, used by plots, CSV, caches) and by the Prolog writer
behind ``merge -o`` (``KnowledgeBase.write``), on both bridges: a regular
file keeps its mode, a symbolic link stays a link to the replaced file, a
FIFO and a device stay what they are, a dangling link or a folder is
refused with a clear error, and stale temporary files of dead processes
are removed.
"""

from __future__ import annotations

import os
import stat
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from foonlogic import FoonPathError, KnowledgeBase
from foonlogic.kb import EXAMPLES
from foonlogic.output import OutputError, clean_stale_temps, open_output, output_target, temp_path

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def kb():
    with KnowledgeBase([EXAMPLES]) as kb:
        yield kb


def _python_write(path, text: str) -> None:
    with open_output(path) as f:
        f.write(text)


def _prolog_write(kb):
    def write(path, _text: str) -> None:
        kb.write(path)

    return write


@pytest.fixture(params=["python", "prolog"])
def writer(request, kb):
    """A function ``write(path, text)`` through one of the two mechanisms, and its text."""
    if request.param == "python":
        return _python_write, "hello\n"
    expected = kb.call("foon_text")
    return _prolog_write(kb), expected


def _names(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def test_new_file_and_no_temp_left(tmp_path, writer):
    write, text = writer
    write(tmp_path / "out.txt", text)
    assert (tmp_path / "out.txt").read_text(encoding="utf-8") == text
    assert _names(tmp_path) == ["out.txt"]


def test_mode_kept(tmp_path, writer):
    write, text = writer
    target = tmp_path / "secret.txt"
    target.write_text("old\n")
    target.chmod(0o600)
    write(target, text)
    assert stat.S_IMODE(target.stat().st_mode) == 0o600
    assert target.read_text(encoding="utf-8") == text


def test_symlink_target_replaced_link_kept(tmp_path, writer):
    write, text = writer
    real = tmp_path / "real.txt"
    real.write_text("old\n")
    link = tmp_path / "link.txt"
    link.symlink_to("real.txt")
    write(link, text)
    assert link.is_symlink() and os.readlink(link) == "real.txt"
    assert real.read_text(encoding="utf-8") == text
    assert _names(tmp_path) == ["link.txt", "real.txt"]


def test_dangling_symlink_refused(tmp_path, writer):
    write, text = writer
    link = tmp_path / "link.txt"
    link.symlink_to("nowhere.txt")
    with pytest.raises(FoonPathError, match="symbolic link to nothing"):
        write(link, text)
    assert _names(tmp_path) == ["link.txt"] and link.is_symlink()


def test_folder_refused(tmp_path, writer):
    write, text = writer
    with pytest.raises(FoonPathError, match="it is a folder"):
        write(tmp_path, text)


def test_fifo_written_directly(tmp_path, writer):
    write, text = writer
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_text(encoding="utf-8")))
    reader.start()
    write(fifo, text)
    reader.join(30)
    assert got == [text]
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)


def test_dev_null_stays_a_device(writer):
    write, text = writer
    write("/dev/null", text)
    assert stat.S_ISCHR(os.lstat("/dev/null").st_mode)


@pytest.mark.skipif(os.geteuid() != 0, reason="mknod of a device needs root")
def test_device_node_made_with_mknod_stays_a_device(tmp_path, writer):
    write, text = writer
    node = tmp_path / "null"
    os.mknod(node, 0o666 | stat.S_IFCHR, os.makedev(1, 3))  # as /dev/null
    write(node, text)
    assert stat.S_ISCHR(os.lstat(node).st_mode)
    assert _names(tmp_path) == ["null"]


def test_full_device_is_a_clear_error(writer):
    write, text = writer
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    with pytest.raises(FoonPathError, match="cannot write /dev/full: No space left on device"):
        write("/dev/full", text * 10000)
    assert stat.S_ISCHR(os.lstat("/dev/full").st_mode)


def test_stale_temp_of_a_dead_process_removed(tmp_path, writer):
    write, text = writer
    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"],
        capture_output=True,
        text=True,
        check=True,
    )
    pid = int(dead.stdout)
    stale = temp_path(tmp_path / "out.txt", pid)
    stale.write_text("half a fi")
    live = temp_path(tmp_path / "out.txt", 1)  # init runs: kept
    live.write_text("in progress")
    other = tmp_path / f".other.txt.{pid}.tmp"  # another file's: kept
    other.write_text("x")
    write(tmp_path / "out.txt", text)
    assert _names(tmp_path) == sorted([live.name, other.name, "out.txt"])


def test_failed_write_leaves_the_old_file_and_no_temp(tmp_path):
    target = tmp_path / "out.txt"
    target.write_text("old\n")
    with pytest.raises(RuntimeError):
        with open_output(target) as f:
            f.write("new, half")
            raise RuntimeError("disk on fire")
    assert target.read_text() == "old\n" and _names(tmp_path) == ["out.txt"]


def test_interrupted_write_leaves_no_temp(tmp_path):
    with pytest.raises(KeyboardInterrupt):
        with open_output(tmp_path / "out.png", "wb") as f:
            f.write(b"\x89PNG")
            raise KeyboardInterrupt
    assert _names(tmp_path) == []


def test_targets():
    assert output_target("-").kind == "stdout"
    assert output_target("/dev/stdout").kind == "stdout"
    assert output_target("/dev/null").kind == "direct"
    with pytest.raises(OutputError, match="no such folder"):
        output_target("/no/such/folder/out.txt")


def test_clean_stale_temps_keeps_this_process(tmp_path):
    mine = temp_path(tmp_path / "a.txt")
    mine.write_text("x")
    assert clean_stale_temps(tmp_path / "a.txt") == [] and mine.exists()


# -- through the command line --------------------------------------------------------


def _foonlogic(*argv, **kw) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run(
        [sys.executable, "-m", "foonlogic", *argv],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
        **kw,
    )


def test_merge_dash_and_dev_stdout_write_to_stdout(tmp_path, kb):
    expected = kb.call("foon_text")
    for target in ("-", "/dev/stdout"):
        out = tmp_path / "redirected.txt"
        with open(out, "w") as f:
            run = subprocess.run(
                [sys.executable, "-m", "foonlogic", "merge", str(EXAMPLES), "-o", target],
                stdout=f,
                stderr=subprocess.PIPE,
                text=True,
                env={**os.environ, "PYTHONPATH": str(ROOT)},
                timeout=300,
            )
        assert run.returncode == 0, run.stderr
        assert out.read_text(encoding="utf-8") == expected  # the FOON alone, whole
        assert "wrote standard output" in run.stderr
        assert not (tmp_path / "-").exists() and sorted(os.listdir(tmp_path)) == ["redirected.txt"]


def test_merge_refuses_a_dangling_link_before_loading(tmp_path):
    link = tmp_path / "out.txt"
    link.symlink_to(tmp_path / "gone.txt")
    run = _foonlogic("merge", str(EXAMPLES), "-o", str(link))
    assert run.returncode == 2 and "symbolic link to nothing" in run.stderr
    assert (
        "Traceback" not in run.stderr and link.is_symlink() and not (tmp_path / "gone.txt").exists()
    )


def test_plan_plot_dash_is_a_png_on_stdout(tmp_path):
    weighted = EXAMPLES / "weighted"
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "foonlogic",
            "plan",
            "--foon",
            str(weighted),
            "--goal",
            str(weighted / "tea_goal.json"),
            "--kitchen",
            str(weighted / "tea_kitchen.json"),
            "--plot",
            "-",
        ],
        capture_output=True,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        timeout=300,
        cwd=tmp_path,
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith(b"\x89PNG\r\n\x1a\n")
    assert b"success table" in run.stderr and os.listdir(tmp_path) == []


def test_two_outputs_on_stdout_refused(tmp_path):
    run = _foonlogic("merge", str(EXAMPLES), "-o", "-", "--json", "-")
    assert run.returncode == 1 and "standard output" in run.stderr and not run.stdout


@pytest.mark.skipif(os.geteuid() != 0, reason="giving a file to another owner needs root")
def test_owner_kept_as_root(tmp_path, writer):
    write, text = writer
    target = tmp_path / "theirs.txt"
    target.write_text("old\n")
    os.chown(target, 65534, 65534)  # nobody
    write(target, text)
    st = target.stat()
    assert (st.st_uid, st.st_gid) == (65534, 65534) and target.read_text(encoding="utf-8") == text


WEIGHTED = EXAMPLES / "weighted"
POTATO = [
    "--foon",
    str(WEIGHTED),
    "--goal",
    str(WEIGHTED / "mashed_potato_goal.json"),
    "--kitchen",
    str(WEIGHTED / "mashed_potato_kitchen.json"),
    "--seed",
    "1",
]


def test_execute_log_targets(tmp_path):
    """--log: a device is written directly, a dangling link refused, '-' is --stdout."""
    run = _foonlogic("execute", *POTATO, "--log", "/dev/null", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert "recording: /dev/null" in run.stdout and stat.S_ISCHR(os.lstat("/dev/null").st_mode)
    link = tmp_path / "run.rrd"
    link.symlink_to("gone.rrd")
    run = _foonlogic("execute", *POTATO, "--log", str(link), cwd=tmp_path)
    assert run.returncode == 1 and "symbolic link to nothing" in run.stderr
    assert not (tmp_path / "gone.rrd").exists()
    with open(tmp_path / "piped.rrd", "wb") as f:
        run = subprocess.run(
            [sys.executable, "-m", "foonlogic", "execute", *POTATO, "--log", "-"],
            stdout=f,
            stderr=subprocess.PIPE,
            text=True,
            cwd=tmp_path,
            env={**os.environ, "PYTHONPATH": str(ROOT)},
            timeout=300,
        )
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "piped.rrd").read_bytes()[:4] == b"RRF2" and "recording: logs/" in run.stderr
    assert not (tmp_path / "-").exists()
