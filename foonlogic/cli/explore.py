"""``foonlogic explore``: the FOON explorer, a local web app over the knowledge base."""

from __future__ import annotations

import sys
from pathlib import Path

from ..serving import DEFAULT_BIND
from .argtypes import bind_address, port_number
from .common import CommandError, add_foon_option, open_kb

__all__ = ["register", "DEFAULT_PORT"]

DEFAULT_PORT = 8765
"""The port ``explore`` listens on by default."""


def register(sub) -> None:
    p = sub.add_parser(
        "explore",
        help="browse the FOON, ask for task trees and watch runs in a web browser",
        description="Load the FOON once and serve the explorer, a web page over it: search "
        "objects by label, see an object's neighbourhood (the units that make it "
        "and use it) as a graph at hierarchy level 1, 2 or 3 with each unit's "
        "provenance, retrieve a task tree from a bundled or uploaded kitchen "
        "(graph coloured by performer, steps, success table over the number of "
        "human steps, or what the kitchen lacks), open the run recordings of "
        "logs/, and export graphs as SVG/PNG and trees as DOT/JSON. The JSON API "
        "under the page is documented in docs/explore.md. The URL is printed at "
        "once; Ctrl-C or SIGTERM stops the server.",
        epilog="Nothing is fetched from the internet: the page and its graph library "
        "(Cytoscape.js) are served from the package.",
    )
    add_foon_option(p)
    p.add_argument(
        "--bind",
        "--host",
        dest="bind",
        type=bind_address,
        default=DEFAULT_BIND,
        metavar="ADDRESS",
        help="the IP address to listen on (default: 127.0.0.1, this machine only; "
        "0.0.0.0 lets every machine that reaches this one in; --host is the same option)",
    )
    p.add_argument(
        "--port",
        type=port_number,
        default=DEFAULT_PORT,
        metavar="N",
        help=f"the port (default: {DEFAULT_PORT}; 0: a free one, printed)",
    )
    p.add_argument(
        "--kitchen",
        action="append",
        default=[],
        metavar="FILE",
        help="also offer this kitchen file on the page (repeat for several; the "
        "bundled kitchens of kb/examples are always offered)",
    )
    p.add_argument(
        "--robot",
        action="append",
        default=[],
        metavar="PROFILE",
        help="also offer this robot profile (a file of motion success rates; "
        "repeat for several; the bundled profiles such as nao are always "
        "offered)",
    )
    p.add_argument(
        "--logs",
        type=Path,
        default=Path("logs"),
        metavar="DIR",
        help="the folder of run recordings (.rrd) the page can open (default: logs)",
    )
    p.add_argument("--quiet", action="store_true", help="print only the URL (no request log)")
    p.set_defaults(func=cmd_explore)


def cmd_explore(args) -> int:
    from ..explore.api import Explorer, bundled_kitchens, bundled_robots, create_app
    from ..objects_io import read_objects
    from ..serving import ServeError, http_url, is_loopback, listen_socket, serve_app
    from ..weights import profile_path

    kitchens = bundled_kitchens()
    for k in args.kitchen:
        path = Path(k)
        if not path.is_file():
            raise CommandError(f"no such kitchen file: {k}")
        read_objects(path)  # a damaged file fails now, naming its line
        kitchens[path.stem] = path
    robots = bundled_robots()
    for r in args.robot:
        path = profile_path(r)
        robots[path.stem] = path
    try:
        sock = listen_socket(args.bind, args.port)  # before loading: a busy port fails at once
    except ServeError as exc:
        raise CommandError(str(exc)) from None
    url = http_url(args.bind, sock.getsockname()[1])
    print(f"foonlogic explore: {url}  (Ctrl-C to stop)", flush=True)
    local = is_loopback(args.bind)
    try:
        if not local:
            print(
                f"foonlogic: warning: listening on {args.bind}: anyone who can reach this "
                f"machine can use the explorer",
                file=sys.stderr,
            )
        kb = open_kb(args.foon, args.cache_dir, args.strict)
        explorer = Explorer(kb, kitchens=kitchens, robots=robots, logs=args.logs)
        app = create_app(explorer, local_only=local)
    except BaseException:
        sock.close()
        raise
    serve_app(app, sock, name="foonlogic explore", quiet=args.quiet)
    return 0
