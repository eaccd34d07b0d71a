"""Issue 12, items 4-7: the command line's conventions, through ``foonlogic`` in a subprocess.

4. one default knowledge base for every command, stated in every --help;
5. progress bars on a terminal only (a pseudo-terminal here), none with --quiet or a pipe,
   and ``make run ARGS=--json`` printing nothing but JSON on stdout;
6. one vocabulary: every --json output validated against its schema in docs/schemas/,
   old spellings working with a deprecation warning, --plot's format from its extension;
7. --version, shell completion, swipl linked into the venv, no internal names in messages.
"""

from __future__ import annotations

import contextlib
import fcntl
import io
import json
import os
import pty
import select
import shutil
import signal
import struct
import subprocess
import sys
import termios
import time
from pathlib import Path

import pytest

jsonschema = pytest.importorskip("jsonschema")
referencing = pytest.importorskip("referencing")

ROOT = Path(__file__).resolve().parents[1]
EX = ROOT / "kb" / "examples"
W = EX / "weighted"
SCHEMAS = ROOT / "docs" / "schemas"
SCHEMA_BASE = "https://foonlogic.invalid/schemas/"


def _env(**extra) -> dict:
    env = dict(os.environ, PYTHONPATH=str(ROOT), **extra)
    env.pop("_ARGCOMPLETE", None)
    return env


def foonlogic(*argv, cwd=None, timeout=300, **kw) -> subprocess.CompletedProcess:
    """``python -m foonlogic ARGV`` with stdin closed and stdout/stderr captured as text."""
    return subprocess.run(
        [sys.executable, "-m", "foonlogic", *map(str, argv)],
        cwd=cwd or ROOT,
        env=_env(),
        stdin=subprocess.DEVNULL,
        capture_output=True,
        text=True,
        timeout=timeout,
        **kw,
    )


# -- 4. one default knowledge base ---------------------------------------------------


def test_item4_one_default_kb_for_every_command():
    # the README's tea goal without --foon: the default KB has the weighted FOONs too
    tea = foonlogic(
        "retrieve", "--goal", W / "tea_goal.json", "--kitchen", W / "tea_kitchen.json", "--json"
    )
    assert tea.returncode == 0, tea.stderr
    assert json.loads(tea.stdout)["found"] is True
    stats = foonlogic("stats", "--json")
    files = len(list(EX.glob("*.txt"))) + len(list(W.glob("*.txt")))
    assert stats.returncode == 0 and json.loads(stats.stdout)["files"] == files == 7
    units = json.loads(stats.stdout)["levels"]["3"]["units"]
    # `prolog` with no path loads the same knowledge base
    prolog = foonlogic("prolog", "--", "-g", "halt")
    assert prolog.returncode == 0, prolog.stderr
    assert f"{units} units loaded" in prolog.stderr
    # and every command that reads FOON files says so in its --help
    from foonlogic.cli import _leaf_parsers, build_parser
    from foonlogic.cli.common import DEFAULT_KB_HELP

    def flat(text):
        return " ".join(text.split())

    readers = [
        p
        for p in _leaf_parsers(build_parser())
        if {"--foon", "paths"} & {o for a in p._actions for o in [*a.option_strings, a.dest]}
        and not p.prog.endswith(" merge")
    ]  # merge needs its paths: no default
    assert len(readers) >= 12
    for p in readers:
        assert flat(DEFAULT_KB_HELP) in flat(p.format_help()), p.prog
    shown = foonlogic("analyze", "motions", "--help")
    assert "kb/examples/weighted/" in flat(shown.stdout)


# -- 5. progress on a terminal only ----------------------------------------------------


def _stderr_on_a_terminal(*argv) -> tuple[int, bytes]:
    """Run foonlogic with stderr on a pseudo-terminal (stdout a pipe): exit status and stderr."""
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))  # 24 x 100
    proc = subprocess.Popen(
        [sys.executable, "-m", "foonlogic", *map(str, argv)],
        cwd=ROOT,
        env=_env(COLUMNS="100"),
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=slave,
    )
    os.close(slave)
    seen = b""
    while True:
        ready, _, _ = select.select([master], [], [], 120)
        if not ready:
            proc.kill()
            break
        try:
            chunk = os.read(master, 65536)
        except OSError:  # the terminal closed: the process ended
            break
        if not chunk:
            break
        seen += chunk
    proc.stdout.read()
    os.close(master)
    return proc.wait(timeout=60), seen


def test_item5_progress_bars_on_a_terminal_only():
    rc, tty = _stderr_on_a_terminal("stats", "--foon", EX, W)
    assert rc == 0 and b"loading" in tty and b"%|" in tty  # the bar (bytes of the files)
    rc, quiet = _stderr_on_a_terminal("stats", "--foon", EX, W, "--quiet")
    assert rc == 0 and b"loading" not in quiet and b"%|" not in quiet
    rc, quiet = _stderr_on_a_terminal("--quiet", "motion", "embed", "--method", "mds")
    assert rc == 0 and b"embedding" not in quiet
    rc, embed = _stderr_on_a_terminal("motion", "embed", "--method", "mds")
    assert rc == 0 and b"embedding the motion codes" in embed
    piped = foonlogic("stats", "--foon", EX, W)
    assert piped.returncode == 0 and piped.stderr == ""  # no bar into a pipe


@pytest.mark.skipif(shutil.which("make") is None, reason="needs make")
def test_item5_make_run_json_prints_only_json(tmp_path):
    log = tmp_path / "run.rrd"
    # -o setup: take the set-up as done (the tests never run it; the venv is there)
    run = subprocess.run(
        ["make", "-s", "-o", "setup", "run", f"ARGS=--json --log {log}"],
        cwd=ROOT,
        env=_env(),
        stdin=subprocess.DEVNULL,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["status"] == "done"  # nothing else on stdout
    assert "==> foonlogic run" in run.stderr and log.is_file()


# -- 6. one vocabulary: the JSON Schemas -------------------------------------------------


def _registry():
    resources = []
    for path in sorted(SCHEMAS.glob("*.json")):
        schema = json.loads(path.read_text())
        jsonschema.Draft202012Validator.check_schema(schema)
        assert schema["$id"] == SCHEMA_BASE + path.name
        resources.append((schema["$id"], referencing.Resource.from_contents(schema)))
    return referencing.Registry().with_resources(resources)


def _json_commands(tmp: Path) -> dict[str, tuple[str, list]]:
    """Every --json output on the bundled examples: name -> (schema, argv)."""
    tea = ["--goal", W / "tea_goal.json", "--kitchen", W / "tea_kitchen.json", "--robot", "nao"]
    potato = [
        "--goal",
        W / "mashed_potato_goal.json",
        "--kitchen",
        W / "mashed_potato_kitchen.json",
    ]
    goals = tmp / "goals.json"
    goals.write_text(
        json.dumps(
            [
                json.loads((W / "tea_goal.json").read_text()),
                json.loads((W / "mashed_potato_goal.json").read_text()),
            ]
        )
    )
    both = tmp / "kitchen.json"
    both.write_text(
        json.dumps(
            json.loads((W / "tea_kitchen.json").read_text())
            + json.loads((W / "mashed_potato_kitchen.json").read_text())
        )
    )
    salad = EX / "kale_salad.txt"
    team = tmp / "team.toml"
    team.write_text(
        '[[performer]]\nname = "arm"\nprofile = "nao"\n'
        '[[performer]]\nname = "helper"\nkind = "human"\nmax_steps = 2\n'
    )
    positions = tmp / "pos.csv"
    positions.write_text("\n".join(f"{0.01 * i},0,0" for i in range(40)))
    return {
        "stats": ("stats", ["stats", "--json"]),
        "merge": (
            "merge",
            [
                "merge",
                EX,
                "-o",
                tmp / "u.txt",
                "-o",
                tmp / "u.json",
                "--export",
                tmp / "x.json",
                "--json",
            ],
        ),
        "retrieve": ("retrieve", ["retrieve", *tea, "--json"]),
        "retrieve-all": ("retrieve", ["retrieve", *potato, "--method", "all", "--json"]),
        "retrieve-list": ("retrieve", ["retrieve", "--goal", goals, "--kitchen", both, "--json"]),
        "retrieve-none": (
            "retrieve",
            [
                "retrieve",
                "--goal",
                W / "tea_goal.json",
                "--kitchen",
                W / "mashed_potato_kitchen.json",
                "--json",
            ],
        ),
        "retrieve-substitute": (
            "retrieve",
            [
                "retrieve",
                "--foon",
                salad,
                "--goal",
                json.dumps(
                    {"label": "salad", "states": ["mixed", {"label": "in", "relative": "bowl"}]}
                ),
                "--kitchen",
                '[{"label": "lettuce"}]',
                "--substitute",
                "--source",
                "overrides",
                "--json",
            ],
        ),
        "plan": ("plan", ["plan", *tea, "--json"]),
        "plan-list": ("plan", ["plan", "--goal", goals, "--kitchen", both, "--json"]),
        "execute": (
            "execute",
            ["execute", *potato, "--seed", "1", "--log", tmp / "x.rrd", "--json"],
        ),
        "run": ("execute", ["run", "--log", tmp / "run.rrd", "--json"]),
        "execute-parallel": (
            "execute",
            [
                "execute",
                *tea,
                "--human-steps",
                "3",
                "--parallel",
                "--seed",
                "2",
                "--log",
                tmp / "p.rrd",
                "--json",
            ],
        ),
        "learn": ("learn", ["learn", tmp / "x.rrd", "-o", tmp / "learned.tsv", "--json"]),
        "schedule": ("schedule", ["schedule", *tea, "--json"]),
        "schedule-team": ("schedule", ["schedule", *tea[:4], "--team", team, "--json"]),
        "retrieve-team": ("retrieve", ["retrieve", *tea[:4], "--team", team, "--json"]),
        "plan-team": ("plan", ["plan", *tea[:4], "--team", team, "--json"]),
        "similar": ("similar", ["similar", "kale", "--source", "overrides", "--json"]),
        "expand": (
            "expand",
            ["expand", salad, "-o", tmp / "e.txt", "--source", "overrides", "--json"],
        ),
        "expand-table": (
            "expand",
            ["expand", salad, "--table", "0.9", "0.8", "--source", "overrides", "--json"],
        ),
        "generalize": ("generalize", ["generalize", "-o", tmp / "g.txt", "--json"]),
        "experiment": (
            "experiment",
            [
                "experiment",
                "random-search",
                "--trials",
                "1",
                "--goals",
                "2",
                "--source",
                "overrides",
                "--json",
            ],
        ),
        "centrality": ("analyze_centrality", ["analyze", "centrality", "--level", "3", "--json"]),
        "motions": ("analyze_frequency", ["analyze", "motions", "--level", "1", "--json"]),
        "objects": ("analyze_frequency", ["analyze", "objects", "--level", "2", "--json"]),
        "states": ("analyze_frequency", ["analyze", "states", "--level", "3", "--json"]),
        "motion-code": ("motion_code", ["motion", "code", "dice", "pour", "--json"]),
        "motion-decode": ("motion_decode", ["motion", "decode", "111001100100000001", "--json"]),
        "motion-nearest": ("motion_nearest", ["motion", "nearest", "pour", "--json"]),
        "motion-embed": ("motion_embed", ["motion", "embed", "--method", "mds", "--json"]),
        "motion-aliases": ("motion_aliases", ["motion", "aliases", "--json"]),
        "motion-aliases-labels": ("motion_aliases", ["motion", "aliases", "turn on", "--json"]),
        "motion-estimate": (
            "motion_estimate",
            ["motion", "estimate", "--positions", positions, "--json"],
        ),
        "motion-corrections": ("motion_corrections", ["motion", "corrections", "--json"]),
    }


def _in_process(argv, cwd: Path) -> subprocess.CompletedProcess:
    """``foonlogic ARGV`` run by :func:`foonlogic.cli.main` in this process (one Prolog for all:
    the subprocess tests above and below cover the command line itself)."""
    from foonlogic.cli import main

    out, err = io.StringIO(), io.StringIO()
    here = os.getcwd()
    os.chdir(cwd)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main([str(a) for a in argv])
    finally:
        os.chdir(here)
    return subprocess.CompletedProcess(argv, code, out.getvalue(), err.getvalue())


@pytest.fixture(scope="module")
def json_outputs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("json")
    commands = _json_commands(tmp)
    runs = {name: _in_process(argv, tmp) for name, (_, argv) in commands.items()}
    runs["retrieve"] = foonlogic(*commands["retrieve"][1], cwd=tmp)  # and one as users run it
    # log summary reads back the recording execute wrote
    runs["log-summary"] = _in_process(["log", "summary", tmp / "x.rrd", "--json"], tmp)
    runs["log-summary-parallel"] = _in_process(["log", "summary", tmp / "p.rrd", "--json"], tmp)
    schemas = {name: schema for name, (schema, _) in commands.items()}
    schemas["log-summary"] = schemas["log-summary-parallel"] = "log_summary"
    return runs, schemas


def test_item6_every_json_output_matches_its_schema(json_outputs):
    runs, schemas = json_outputs
    registry = _registry()
    published = {p.stem for p in SCHEMAS.glob("*.json")} - {"common"}
    assert published == set(schemas.values())  # a schema per output, none unused
    for name, run in runs.items():
        assert run.returncode in (0, 2), f"{name}: {run.stderr}"  # 2: no task tree
        data = json.loads(run.stdout)
        assert isinstance(data, dict), f"{name}: the top level of --json is an object"
        validator = jsonschema.Draft202012Validator(
            {"$ref": SCHEMA_BASE + schemas[name] + ".json"}, registry=registry
        )
        errors = [e.message for e in validator.iter_errors(data)]
        assert not errors, f"{name}: {errors[:3]}"
    # one name for the steps of a plan or a run: a list of objects under "steps"
    assert json.loads(runs["retrieve"].stdout)["steps"][0]["unit"] >= 0
    assert isinstance(json.loads(runs["plan"].stdout)["table"][0]["steps"], list)
    assert json.loads(runs["execute"].stdout)["steps"][0]["outcome"] == "done"
    parallel = json.loads(runs["execute-parallel"].stdout)
    assert parallel["timing"] == json.loads(runs["log-summary-parallel"].stdout)["timing"]
    assert json.loads(runs["retrieve-list"].stdout)["goals"][1]["goal"]["label"] == "potato"
    # a team's plan: the same steps, each with its performer's kind and rates
    assert json.loads(runs["retrieve-team"].stdout)["steps"][0]["rates"]
    assert isinstance(json.loads(runs["plan-team"].stdout)["table"][0]["steps"], list)
    # merge -o by extension: OUT.json the unit list (a FOON that loads again); --export the export
    merged = json.loads(runs["merge"].stdout)
    assert [o["format"] for o in merged["outputs"]] == ["foon", "units", "export"]
    assert isinstance(json.loads((runs["merge"].args[-2]).read_text())["units"], list)
    assert "motion_node" in json.loads((runs["merge"].args[5]).read_text())[0]


def test_item6_schemas_allow_the_fields_other_commands_add():
    registry = _registry()

    def valid(name, data):
        return jsonschema.Draft202012Validator(
            {"$ref": SCHEMA_BASE + name + ".json"}, registry=registry
        ).is_valid(data)

    figures = {"object_nodes": 1, "motion_nodes": 1, "total_nodes": 2, "units": 1}
    stats = {
        "files": 1,
        "unchanged": [],
        "levels": {"1": figures, "2": figures, "3": figures},
        "errors": [],
        "warnings": [{"path": "a.txt", "line": 3, "message": "odd line"}],
    }
    assert valid("stats", stats)
    stats["warnings"] = [{"path": "a.txt"}]  # a warning says line and message
    assert not valid("stats", stats)
    tree = {
        "found": True,
        "goal": {"label": "tea", "states": [], "ingredients": []},
        "steps": [],
        "success_probability": 1.0,
        "human_steps": 0,
        "missing": [],
        "unmatched_kitchen": [
            {"item": {"label": "mashr"}, "label": "mashr", "nearest": ["masher"]}
        ],
    }
    assert valid("retrieve", tree) and valid("retrieve", {"goals": [tree], "unmatched_kitchen": []})
    assert not valid("retrieve", [tree])  # never a list at the top
    assert not valid("similar", [["lettuce", 0.86]])  # the old pairs


def test_item6_old_spellings_warn_and_conflicts_fail(tmp_path):
    # merge --json OUT.json (now: --export OUT.json) still writes the export, with a warning
    old = foonlogic(
        "merge", EX / "tea.txt", "-o", tmp_path / "u.txt", "--json", tmp_path / "u.json"
    )
    assert old.returncode == 0 and "deprecated" in old.stderr and "--export OUT.json" in old.stderr
    assert json.loads((tmp_path / "u.json").read_text())["units"]
    # experiment --retrieval (now --method) and --methods (now --compare)
    exp = foonlogic(
        "experiment",
        "random-search",
        EX / "tea.txt",
        "--trials",
        "1",
        "--goals",
        "1",
        "--retrieval",
        "optimal",
        "--methods",
        "REG",
        "--source",
        "overrides",
        "--json",
    )
    assert exp.returncode == 0, exp.stderr
    assert exp.stderr.count("deprecated") == 2 and "use --method" in exp.stderr
    assert json.loads(exp.stdout)["config"]["retrieval"] == "optimal"
    # analyze keeps level 1 without --level for this release, and says the default becomes 3
    ana = foonlogic("analyze", "motions", "--foon", EX / "tea.txt", "--json")
    assert json.loads(ana.stdout)["level"] == 1 and "becomes 3" in ana.stderr
    # run --save A --log B named the recording twice and kept one silently: now an error
    both = foonlogic("run", "--save", tmp_path / "a.rrd", "--log", tmp_path / "b.rrd")
    assert both.returncode == 1 and "give one of them" in both.stderr
    assert list(tmp_path.glob("*.rrd")) == []


def test_item6_plot_format_from_the_extension(tmp_path):
    for name, magic in (("m.jpg", b"\xff\xd8\xff"), ("m.svg", b"<?xml"), ("m.png", b"\x89PNG")):
        run = foonlogic("analyze", "motions", "--level", "1", "--plot", tmp_path / name)
        assert run.returncode == 0, run.stderr
        assert (tmp_path / name).read_bytes().startswith(magic), name
    # every --plot, those that write through foonlogic.output included
    exp = foonlogic(
        "experiment",
        "random-search",
        EX / "tea.txt",
        "--trials",
        "1",
        "--goals",
        "1",
        "--source",
        "overrides",
        "--plot",
        tmp_path / "e.svg",
    )
    assert exp.returncode == 0, exp.stderr
    assert (tmp_path / "e.svg").read_bytes().startswith(b"<?xml")
    st = foonlogic("stats", EX / "tea.txt", "--plot", tmp_path / "s.pdf")
    assert st.returncode == 0 and (tmp_path / "s.pdf").read_bytes().startswith(b"%PDF"), st.stderr
    bad = foonlogic("motion", "embed", "--method", "mds", "--plot", tmp_path / "m.gif")
    assert bad.returncode == 2 and "the format of a plot is its extension" in bad.stderr
    assert not (tmp_path / "m.gif").exists()


# -- 7. conventions ---------------------------------------------------------------------


def test_item7_version_completion_and_user_facing_names(tmp_path):
    from foonlogic.cli import version_text

    version = foonlogic("--version")
    assert version.returncode == 0 and version.stdout.strip() == version_text()
    assert version.stdout.startswith("foonlogic ")
    # bash completion: the script calls `foonlogic` by name, here a wrapper of this Python
    bindir = tmp_path / "bin"
    bindir.mkdir()
    wrapper = bindir / "foonlogic"
    wrapper.write_text(f'#!/bin/sh\nexec {sys.executable} -m foonlogic "$@"\n')
    wrapper.chmod(0o755)
    script = foonlogic("completion", "bash").stdout
    (tmp_path / "complete.bash").write_text(script)
    line = "foonlogic retrieve --me"
    probe = (
        f"source {tmp_path / 'complete.bash'}; COMP_WORDS=(foonlogic retrieve --me); "
        f'COMP_CWORD=2; COMP_LINE="{line}"; COMP_POINT={len(line)}; '
        '_python_argcomplete foonlogic; echo "${COMPREPLY[*]}"'
    )
    done = subprocess.run(
        ["bash", "-c", probe],
        env=_env(PATH=f"{bindir}:{os.environ['PATH']}"),
        capture_output=True,
        text=True,
        timeout=120,
        stdin=subprocess.DEVNULL,
    )
    assert done.stdout.split() == ["--method"], done.stderr
    assert "compdef" in foonlogic("completion", "zsh").stdout
    # a search past --timeout: said in the command line's words
    slow = foonlogic(
        "retrieve",
        "--goal",
        W / "tea_goal.json",
        "--kitchen",
        W / "tea_kitchen.json",
        "--timeout",
        "0.00001",
    )
    assert slow.returncode == 1 and "--timeout" in slow.stderr
    for internal in ("task_tree/4", "option timeout", "Traceback"):
        assert internal not in slow.stderr
    # Ctrl-C while the run waits for the human: no Python exception names
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "foonlogic",
            "execute",
            "--goal",
            W / "mashed_potato_goal.json",
            "--kitchen",
            W / "mashed_potato_kitchen.json",
            "--robot",
            "nao",
            "--human-steps",
            "2",
            "--interactive",
            "--log",
            tmp_path / "int.rrd",
        ],
        cwd=tmp_path,
        env=_env(),
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    prompt = b""
    deadline = time.monotonic() + 120
    while b"skip?" not in prompt and time.monotonic() < deadline:
        ready, _, _ = select.select([proc.stdout], [], [], 5)
        if ready:
            chunk = os.read(proc.stdout.fileno(), 4096)
            if not chunk:
                break
            prompt += chunk
    if b"skip?" not in prompt:
        proc.kill()
        pytest.fail(f"no prompt: {prompt[-300:]!r} {proc.communicate()[1][-500:]!r}")
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    proc.stdin.close()
    assert proc.returncode == 130
    err = err.decode()
    assert "Ctrl-C" in err and "KeyboardInterrupt" not in err and "Traceback" not in err


def test_item7_setup_links_swipl_into_the_venv(tmp_path):
    venv, tools = tmp_path / "venv", tmp_path / "tools"
    (venv / "bin").mkdir(parents=True)
    tools.mkdir()
    swipl = tools / "swipl"
    swipl.write_text("#!/bin/sh\necho fake swipl\n")
    swipl.chmod(0o755)
    link = ROOT / "scripts" / "link_swipl.sh"
    for _ in range(2):  # idempotent
        done = subprocess.run(["bash", link, venv, swipl], capture_output=True, text=True)
        assert done.returncode == 0 and done.stdout == "", done.stderr
    assert os.readlink(venv / "bin" / "swipl") == str(swipl)
    mine = venv / "bin" / "swipl"
    mine.unlink()
    mine.write_text("mine")  # a user's own file stays
    assert subprocess.run(["bash", link, venv, swipl]).returncode == 0
    assert mine.read_text() == "mine"
