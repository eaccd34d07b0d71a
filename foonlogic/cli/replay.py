"""Commands that look at run recordings: replay (the rerun viewer, or serving) and log summary.

``replay`` opens a recording in the rerun viewer (or, with ``--serve``,
serves it over gRPC and the web viewer, opening nothing); ``log summary``
reads one back with the rerun SDK.  :func:`print_steps` is the step
table that ``execute`` and ``run`` print too.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

from ..execution import ExecutionReport
from ..serving import DEFAULT_BIND, serve_command, serve_recording, viewer_command
from .argtypes import bind_address, whole_number
from .common import CommandError, print_json
from .parallel import print_timing

__all__ = ["register", "RRD_MAGIC", "print_steps", "check_recording_file"]

RRD_MAGIC = b"RRF2"
"""The first bytes of a recording file of the rerun format this SDK reads."""


def register(sub) -> None:
    p = sub.add_parser(
        "replay", help="open a run recording in the rerun viewer",
        description="Open FILE.rrd in the rerun viewer. Where there is no display (no DISPLAY "
                    "or WAYLAND_DISPLAY on Linux), print how to look at it instead. With "
                    "--serve, open no viewer: serve the recording from this machine (a gRPC "
                    "server and the web viewer over HTTP) until Ctrl-C, SIGTERM or SIGHUP. A "
                    "file that is not a rerun recording is refused.")
    p.add_argument("file", metavar="FILE.rrd", help="the recording to open")
    how = p.add_mutually_exclusive_group()
    how.add_argument("--web", action="store_true",
                     help="serve the web viewer and open it in a browser instead of the native "
                          "viewer")
    how.add_argument("--serve", action="store_true",
                     help="open no viewer and no browser: serve the recording over gRPC (for "
                          "`rerun --connect URL` elsewhere) and the web viewer over HTTP, print "
                          "both addresses, and run until Ctrl-C, SIGTERM or SIGHUP, which stop "
                          "the server too (works without a display)")
    p.add_argument("--port", type=_port, default=9876, metavar="N",
                   help="--serve: the gRPC port (default: 9876; 0: a free one)")
    p.add_argument("--web-port", type=_port, default=9090, metavar="N",
                   help="--serve: the web viewer's HTTP port (default: 9090; 0: a free one)")
    p.add_argument("--bind", type=bind_address, default=DEFAULT_BIND, metavar="ADDRESS",
                   help="--serve: the address to listen on (default: 127.0.0.1, this machine "
                        "only; 0.0.0.0 for every interface)")
    p.add_argument("--print-command", action="store_true",
                   help="only print the command that opens the viewer (or, with --serve, serves)")
    p.set_defaults(func=cmd_replay)

    p = sub.add_parser("log", help="read run recordings back",
                       description="Read run recordings (.rrd) back with the rerun SDK.")
    logs = p.add_subparsers(dest="log_command", metavar="SUBCOMMAND")
    logs.required = True
    q = logs.add_parser(
        "summary", help="print a recording's step table and final result",
        description="Read FILE.rrd back with the rerun SDK (no side file) and print the run's "
                    "settings, its step table (step, motion, performer, attempts, outcome), "
                    "the policy decisions and the final result.")
    q.add_argument("file", metavar="FILE.rrd", help="the recording to read")
    q.add_argument("--json", action="store_true",
                   help="print the result as JSON, in the shape of `foonlogic execute --json`")
    q.set_defaults(func=cmd_log_summary)


# -- printing ----------------------------------------------------------------------

def print_steps(report: ExecutionReport, out=None) -> None:
    """Print the step table, the decisions, the outcome, what was made and what is left."""
    out = out or sys.stdout
    rows = [(str(s.step), s.motion,
             s.performer + (f" (for {s.planned_performer})" if s.handed_over else ""),
             str(s.attempts), s.outcome) for s in report.steps]
    head = ("step", "motion", "performer", "attempts", "outcome")
    widths = [max(len(r[k]) for r in [head, *rows]) for k in range(5)]
    fmt = "  ".join(f"{{:{align}{w}}}" for align, w in zip("><<><", widths, strict=True))
    print(fmt.format(*head).rstrip(), file=out)
    for r in rows:
        print(fmt.format(*r).rstrip(), file=out)
    for d in report.decisions:
        to = f" to the {d.to}" if d.to else ""
        print(f"  step {d.step}: {d.performer} attempt {d.attempt} failed -> "
              f"{d.action}{to} ({d.reason})", file=out)
    line = f"{report.status}"
    if report.reason:
        line += f": {report.reason}"
    if report.status == "done":
        line += f"; {report.goal} " + ("made" if report.goal_made else "NOT in the kitchen")
    print(line, file=out)
    if report.status != "done":
        made = "; ".join(str(n) for n in report.made) or "nothing"
        print(f"made: {made}", file=out)
        left = "; ".join(f"{s.step}. {s.motion} ({s.performer}, {s.why})" for s in report.left)
        print(f"left: {left or 'nothing'}", file=out)


def _port(text: str) -> int:
    port = whole_number(text)
    if port > 65535:
        raise argparse.ArgumentTypeError(f"a port is a number from 0 to 65535, not {text!r}")
    return port


def _has_display() -> bool:
    if sys.platform.startswith(("win", "darwin")):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def check_recording_file(path: Path) -> None:
    """Refuse, in one line, a file that is not a recording this rerun can read.

    Only the first bytes are read (a recording of the current format starts
    with :data:`RRD_MAGIC`); :func:`foonlogic.recordings.read_recording` reads it all.

    Raises
    ------
    CommandError
        If there is no such file or it is not such a recording.
    """
    if not path.is_file():
        raise CommandError(f"no such recording: {path}")
    try:
        with open(path, "rb") as f:
            head = f.read(len(RRD_MAGIC))
    except OSError as exc:
        raise CommandError(f"cannot read {path} ({exc.strerror or exc})") from None
    if head == RRD_MAGIC:
        return
    if head in (b"RRF0", b"RRF1"):
        raise CommandError(f"{path}: a recording of an older rerun format, which this rerun "
                           "cannot open")
    what = "an empty file" if not head else "not a rerun recording (.rrd)"
    raise CommandError(f"{path}: {what}")


def cmd_replay(args) -> int:
    path = Path(args.file)
    check_recording_file(path)
    if args.serve:
        if args.print_command:
            print(" ".join(_quote(c) for c in serve_command(path, args.port, args.web_port,
                                                            args.bind)))
            return 0
        return serve_recording(path, bind=args.bind, port=args.port, web_port=args.web_port)
    command = viewer_command(path, args.web)
    shown = " ".join(_quote(c) for c in command)
    if args.print_command:
        print(shown)
        return 0
    if not args.web and not _has_display():
        print(f"no display here (DISPLAY and WAYLAND_DISPLAY are unset), so no viewer can open.\n"
              f"To look at {path}:\n"
              f"  - on a machine with a display:  rerun {_quote(str(path))}\n"
              f"  - in a browser, served from here:  "
              f"{' '.join(_quote(c) for c in viewer_command(path, True))}\n"
              f"  - as text:  foonlogic log summary {_quote(str(path))}")
        return 0
    try:
        return subprocess.call(command)
    except OSError as exc:
        raise CommandError(f"cannot start the rerun viewer ({exc}); try: {shown}") from exc


def cmd_log_summary(args) -> int:
    from ..recordings import read_recording

    rec = read_recording(args.file)
    if args.json:
        print_json(rec.to_json())
        return 0
    props = rec.properties
    print(f"recording {rec.path}")
    print(f"goal: {props.get('goal', rec.tree.goal)}")
    for key in ("sources", "robot", "human_steps", "seed", "policy", "retries", "level", "method"):
        if key in props:
            value = props[key]
            if isinstance(value, list):
                value = ", ".join(str(v) for v in value)
            print(f"{key}: {value}")
    for note in rec.notes:
        print(f"note: {note}")
    print()
    print_steps(rec.report)
    print_timing(rec.report)
    return 0


def _quote(text: str) -> str:
    import shlex
    return shlex.quote(text)
