"""Commands that look at run recordings: replay and log summary.

``replay`` opens a recording in the rerun viewer (or, with ``--serve``,
serves it over gRPC and the web viewer, opening nothing: the server is
:func:`foonlogic.serving.serve_recording`); ``log summary`` reads one back
(:func:`foonlogic.recordings.read_recording`) and prints its step table.
"""

from __future__ import annotations

import os
import shlex
import subprocess
import sys
from pathlib import Path

from ..log_files import check_recording_file
from ..serving import DEFAULT_BIND, serve_command, serve_recording, viewer_command
from .argtypes import bind_address, port_number
from .common import CommandError, print_json
from .parallel import print_timing
from .recorded_runs import print_steps

__all__ = ["register"]


def register(sub) -> None:
    p = sub.add_parser(
        "replay",
        help="open a run recording in the rerun viewer",
        description="Open FILE.rrd in the rerun viewer. Where there is no display (no DISPLAY "
        "or WAYLAND_DISPLAY on Linux), print how to look at it instead. With "
        "--serve, open no viewer: serve the recording from this machine (a gRPC "
        "server and the web viewer over HTTP) until Ctrl-C, SIGTERM or SIGHUP. A "
        "file that is not a rerun recording is refused.",
    )
    p.add_argument("file", metavar="FILE.rrd", help="the recording to open")
    how = p.add_mutually_exclusive_group()
    how.add_argument(
        "--web",
        action="store_true",
        help="serve the web viewer and open it in a browser instead of the native viewer",
    )
    how.add_argument(
        "--serve",
        action="store_true",
        help="open no viewer and no browser: serve the recording over gRPC (for "
        "`rerun --connect URL` elsewhere) and the web viewer over HTTP, print "
        "both addresses, and run until Ctrl-C, SIGTERM or SIGHUP, which stop "
        "the server too (works without a display)",
    )
    p.add_argument(
        "--port",
        type=port_number,
        default=9876,
        metavar="N",
        help="--serve: the gRPC port (default: 9876; 0: a free one)",
    )
    p.add_argument(
        "--web-port",
        type=port_number,
        default=9090,
        metavar="N",
        help="--serve: the web viewer's HTTP port (default: 9090; 0: a free one)",
    )
    p.add_argument(
        "--bind",
        type=bind_address,
        default=DEFAULT_BIND,
        metavar="ADDRESS",
        help="--serve: the address to listen on (default: 127.0.0.1, this machine "
        "only; 0.0.0.0 for every interface)",
    )
    p.add_argument(
        "--print-command",
        action="store_true",
        help="only print the command that opens the viewer (or, with --serve, serves)",
    )
    p.set_defaults(func=cmd_replay)

    p = sub.add_parser(
        "log",
        help="read run recordings back",
        description="Read run recordings (.rrd) back with the rerun SDK.",
    )
    logs = p.add_subparsers(dest="log_command", metavar="SUBCOMMAND")
    logs.required = True
    q = logs.add_parser(
        "summary",
        help="print a recording's step table and final result",
        description="Read FILE.rrd back with the rerun SDK (no side file) and print the run's "
        "settings, its step table (step, motion, performer, attempts, outcome), "
        "the policy decisions and the final result.",
    )
    q.add_argument("file", metavar="FILE.rrd", help="the recording to read")
    q.add_argument(
        "--json",
        action="store_true",
        help="print the result as JSON, in the shape of `foonlogic execute --json`",
    )
    q.set_defaults(func=cmd_log_summary)


def cmd_replay(args) -> int:
    path = Path(args.file)
    check_recording_file(path)
    if args.serve:
        if args.print_command:
            print(
                " ".join(
                    shlex.quote(c) for c in serve_command(path, args.port, args.web_port, args.bind)
                )
            )
            return 0
        return serve_recording(path, bind=args.bind, port=args.port, web_port=args.web_port)
    command = viewer_command(path, args.web)
    shown = " ".join(shlex.quote(c) for c in command)
    if args.print_command:
        print(shown)
        return 0
    if not args.web and not _has_display():
        print(
            f"no display here (DISPLAY and WAYLAND_DISPLAY are unset), so no viewer can open.\n"
            f"To look at {path}:\n"
            f"  - on a machine with a display:  rerun {shlex.quote(str(path))}\n"
            f"  - in a browser, served from here:  "
            f"{' '.join(shlex.quote(c) for c in viewer_command(path, True))}\n"
            f"  - as text:  foonlogic log summary {shlex.quote(str(path))}"
        )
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


def _has_display() -> bool:
    if sys.platform.startswith(("win", "darwin")):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
