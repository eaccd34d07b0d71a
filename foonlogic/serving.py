"""Serving over the network: bind addresses, ports, URLs, the rerun server and web apps.

Every foonlogic server follows one rule: it listens on ``127.0.0.1``
(this machine only) unless told otherwise (``--bind ADDRESS``), checks
its ports before any work starts (a busy port is one clear error, never
a traceback), prints its URL as soon as it listens, and stops cleanly on
Ctrl-C, SIGTERM or SIGHUP.  The helpers here are what commands use to
keep that rule:

- :func:`bind_address` checks an address given by a user, and
  :func:`is_loopback` says whether it is this machine only;
- :func:`listen_port` checks that a port is free there (or picks one);
  :func:`listen_socket` binds it and keeps it, for a server in this
  process;
- :func:`url_host` and :func:`http_url` make the address people open;
- :func:`serve_app` serves a web app (ASGI, with uvicorn) on such a
  socket until Ctrl-C, SIGTERM or SIGHUP (``explore``);
- :func:`serve_recording` serves a recording file with the rerun
  executable until Ctrl-C, SIGTERM or SIGHUP (``replay --serve`` and the
  end of ``run --serve``); :func:`start_web_viewer` starts only the web
  viewer for a live gRPC server (``run --serve`` while the run goes on);
- :func:`viewer_listens` probes a rerun viewer's address (``--connect``);
- :func:`die_with_parent` makes a child process die with this one.

Examples
--------
>>> bind_address("localhost"), bind_address("::1")
('127.0.0.1', '::1')
>>> url_host("0.0.0.0"), url_host("::1")
('127.0.0.1', '[::1]')
>>> http_url("127.0.0.1", 9090, "/")
'http://127.0.0.1:9090/'
>>> bind_address("example.org")
Traceback (most recent call last):
...
foonlogic.serving.ServeError: not an IP address to listen on: 'example.org'
(give e.g. 127.0.0.1, or 0.0.0.0 for every interface)
"""

from __future__ import annotations

import contextlib
import ipaddress
import os
import shlex
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import TextIO
from urllib.parse import quote

from .errors import FoonError

__all__ = [
    "DEFAULT_BIND",
    "ServeError",
    "bind_address",
    "is_loopback",
    "listen_port",
    "listen_socket",
    "serve_app",
    "url_host",
    "http_url",
    "grpc_url",
    "web_viewer_url",
    "viewer_command",
    "serve_command",
    "rerun_binary",
    "die_with_parent",
    "start_web_viewer",
    "stop_process",
    "serve_recording",
    "signals_as_interrupt",
    "Stopped",
    "DEFAULT_VIEWER_URL",
    "viewer_listens",
]

DEFAULT_BIND = "127.0.0.1"
"""The address every foonlogic server listens on unless told otherwise (this machine only)."""


class ServeError(FoonError):
    """A server cannot start: a bad address, a busy port, no rerun executable."""


class Stopped(KeyboardInterrupt):
    """SIGTERM or SIGHUP arrived (see :func:`signals_as_interrupt`); ``signum`` says which.

    It is a :class:`KeyboardInterrupt`, so that code which ends cleanly on
    Ctrl-C (closing files, recordings, servers) ends the same way on them.
    """

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum

    @property
    def name(self) -> str:
        """The signal's name, e.g. ``SIGTERM``."""
        return signal.Signals(self.signum).name

    def __str__(self) -> str:
        return f"stopped by {self.name}"


def bind_address(text: str) -> str:
    """The IP address ``text`` names, to listen on (``localhost`` is ``127.0.0.1``).

    Raises
    ------
    ServeError
        If ``text`` is not an IPv4 or IPv6 address.
    """
    if text.strip().lower() == "localhost":
        return DEFAULT_BIND
    try:
        return str(ipaddress.ip_address(text.strip().strip("[]")))
    except ValueError:
        raise ServeError(
            f"not an IP address to listen on: {text!r} (give e.g. 127.0.0.1, or "
            "0.0.0.0 for every interface)"
        ) from None


def is_loopback(bind: str) -> bool:
    """Whether a server bound to ``bind`` is reached from this machine only.

    >>> is_loopback("127.0.0.1"), is_loopback("::1"), is_loopback("0.0.0.0")
    (True, True, False)
    """
    try:
        return ipaddress.ip_address(bind_address(bind)).is_loopback
    except (ServeError, ValueError):
        return False


def listen_socket(bind: str, port: int, what: str = "--port") -> socket.socket:
    """A TCP socket listening on ``bind``:``port`` (0: a free port), for a server here.

    Bound before the server starts, so that the URL printed at once is the
    one served (``--port 0`` names the port really taken), and a browser
    opened on it waits in the socket's backlog until the server answers.
    ``bind`` is an IP address (:func:`bind_address`).

    Raises
    ------
    ServeError
        If the port is taken, or the address is not one of this machine;
        ``what`` names the option that gives the port.
    """
    family = socket.AF_INET6 if ":" in bind else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    try:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind((bind, port))
        sock.listen(128)
    except OSError as exc:
        sock.close()
        reason = exc.strerror or str(exc)
        if port == 0:
            raise ServeError(f"cannot listen on {bind} ({reason})") from None
        raise ServeError(
            f"cannot listen on {bind} port {port} ({reason}); give another "
            f"{what}, or 0 for a free one"
        ) from None
    return sock


def listen_port(bind: str, port: int, what: str = "port") -> int:
    """``port`` if it is free on ``bind``; for 0, a free port chosen now.

    The port is bound for a moment and released (for a server in another
    process, such as rerun's), so another process may take it before the
    server does; the server's own error is then reported as a
    :class:`ServeError` too.

    Raises
    ------
    ServeError
        If the port is taken (or the address is not one of this machine).
    """
    with listen_socket(bind, port, what) as sock:
        return sock.getsockname()[1]


def url_host(bind: str) -> str:
    """The host to put in a URL for a server bound to ``bind`` (``0.0.0.0``: this machine)."""
    host = {"0.0.0.0": "127.0.0.1", "::": "::1", "": "127.0.0.1"}.get(bind, bind)
    return f"[{host}]" if ":" in host else host


def http_url(bind: str, port: int, path: str = "/") -> str:
    """``http://HOST:PORT/PATH`` for a server bound to ``bind``."""
    return f"http://{url_host(bind)}:{port}{path}"


def grpc_url(bind: str, port: int) -> str:
    """The rerun gRPC address of a server bound to ``bind`` (for ``rerun --connect``)."""
    return f"rerun+http://{url_host(bind)}:{port}/proxy"


def web_viewer_url(bind: str, web_port: int, grpc: str) -> str:
    """The web viewer's address that shows what the gRPC server at ``grpc`` streams."""
    return http_url(bind, web_port, f"/?url={quote(grpc, safe='')}")


DEFAULT_VIEWER_URL = "rerun+http://127.0.0.1:9876/proxy"
"""Where ``--connect`` streams without ``--url`` (rerun's default)."""


def viewer_listens(url: str, timeout: float = 1.0) -> bool:
    """Whether something accepts TCP connections at the host and port of the rerun ``url``.

    Raises
    ------
    ServeError
        If ``url`` is not a rerun gRPC address (``rerun[+http|+https]://HOST[:PORT]/proxy``).
    """
    from urllib.parse import urlsplit

    try:
        parts = urlsplit(url)
        port = parts.port
    except ValueError as exc:
        raise ServeError(f"not a rerun address: {url} ({exc})") from None
    if parts.scheme not in ("rerun", "rerun+http", "rerun+https") or not parts.hostname:
        raise ServeError(f"not a rerun address: {url} (expected e.g. {DEFAULT_VIEWER_URL})")
    if port is None:
        port = 80 if parts.scheme == "rerun+http" else 443
    try:
        with socket.create_connection((parts.hostname, port), timeout=timeout):
            return True
    except OSError:
        return False


def viewer_command(path: os.PathLike | str, web: bool = False) -> list[str]:
    """The command that opens ``path`` in the rerun viewer (the ``rerun`` of this Python)."""
    rerun = shutil.which("rerun", path=str(Path(sys.executable).parent)) or shutil.which("rerun")
    base = [rerun] if rerun else [sys.executable, "-m", "rerun"]
    return [*base, *(["--web-viewer"] if web else []), str(path)]


def serve_command(
    path: os.PathLike | str,
    port: int,
    web_port: int,
    bind: str = DEFAULT_BIND,
    *,
    direct: bool = False,
) -> list[str]:
    """The command that serves ``path`` over gRPC on ``port`` and the web viewer on ``web_port``.

    It opens no viewer and no browser (``rerun --serve-web``).  With
    ``direct``, the command runs the rerun binary itself rather than the
    ``rerun`` wrapper script (which runs it as a child of its own), when the
    binary is found: then a signal sent to the command reaches the server.
    """
    binary = rerun_binary() if direct else None
    base = [binary] if binary else viewer_command(path)[:-1]
    return [
        *base,
        "--serve-web",
        "--bind",
        bind,
        "--port",
        str(port),
        "--web-viewer-port",
        str(web_port),
        str(path),
    ]


def rerun_binary() -> str | None:
    """The rerun executable the ``rerun`` wrapper of the SDK runs, if it is there."""
    if os.environ.get("RERUN_CLI_PATH"):
        return os.environ["RERUN_CLI_PATH"]
    try:
        import rerun_cli
    except ImportError:
        return None
    binary = Path(rerun_cli.__file__).parent / ("rerun.exe" if os.name == "nt" else "rerun")
    return str(binary) if binary.is_file() and os.access(binary, os.X_OK) else None


def die_with_parent() -> Callable[[], None] | None:
    """A ``preexec_fn`` that has Linux kill the child when this process dies, else None.

    ``prctl(PR_SET_PDEATHSIG, SIGKILL)``: even a SIGKILLed foonlogic leaves no
    server behind.  The C library is looked up here, before the fork.
    """
    if not sys.platform.startswith("linux"):
        return None
    import ctypes

    try:
        prctl = ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return None
    parent = os.getpid()

    def preexec() -> None:
        prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG
        if os.getppid() != parent:  # the parent died before the call
            os._exit(1)

    return preexec


def _spawn(command: list[str]) -> subprocess.Popen:
    """``command`` in a process group of its own that dies with this process."""
    env = {**os.environ, "RUST_LOG": os.environ.get("RUST_LOG", "warn")}
    try:
        return subprocess.Popen(
            command,
            stdin=subprocess.DEVNULL,
            env=env,
            start_new_session=hasattr(os, "killpg"),
            preexec_fn=die_with_parent(),
        )
    except (OSError, subprocess.SubprocessError) as exc:
        raise ServeError(
            f"cannot start rerun ({exc}); try: {' '.join(shlex.quote(c) for c in command)}"
        ) from None


def stop_process(proc: subprocess.Popen, timeout: float = 10.0) -> None:
    """Stop ``proc`` and its process group: SIGINT, then SIGKILL after ``timeout`` s."""
    group = hasattr(os, "killpg")

    def send(sig) -> None:
        try:
            os.killpg(proc.pid, sig) if group else proc.send_signal(sig)
        except (ProcessLookupError, PermissionError):
            pass

    if proc.poll() is None:
        send(signal.SIGINT)
        try:
            proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            pass
    send(signal.SIGKILL if group else signal.SIGTERM)  # what is left of the group
    proc.wait()


def start_web_viewer(grpc: str, bind: str, web_port: int) -> subprocess.Popen:
    """Start the rerun web viewer on ``bind:web_port`` for the gRPC server at ``grpc``.

    Only the web viewer is served (HTML and Wasm; no gRPC server of its
    own, no browser opened).  Stop it with :func:`stop_process`; it dies
    with this process in any case on Linux.

    Raises
    ------
    ServeError
        If there is no rerun executable or it cannot start.
    """
    binary = rerun_binary()
    base = [binary] if binary else viewer_command("")[:-1]
    return _spawn([*base, "--serve-web", "--bind", bind, "--web-viewer-port", str(web_port), grpc])


class signals_as_interrupt:
    """Within ``with``, SIGTERM and SIGHUP raise :class:`Stopped` (a KeyboardInterrupt).

    By default either signal ends the process at once, without ``finally``
    blocks: files half written, recordings without their end, servers left
    behind.  Raised as an exception, they end the work as Ctrl-C does.  A
    second signal while the first is handled is ignored.  Outside the main
    thread this does nothing (Python delivers signals only there).
    """

    NAMES = ("SIGTERM", "SIGHUP")

    def __init__(self) -> None:
        self._previous: dict[int, object] = {}
        self._raised = False

    def _handler(self, signum, _frame) -> None:
        if not self._raised:
            self._raised = True
            raise Stopped(signum)

    def __enter__(self) -> signals_as_interrupt:
        if threading.current_thread() is threading.main_thread():
            for name in self.NAMES:
                if hasattr(signal, name):
                    sig = getattr(signal, name)
                    self._previous[sig] = signal.signal(sig, self._handler)
        return self

    def __exit__(self, *exc) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)  # type: ignore[arg-type]
        self._previous.clear()


def serve_recording(
    path: os.PathLike | str,
    *,
    bind: str = DEFAULT_BIND,
    port: int = 9876,
    web_port: int = 9090,
    out=None,
    wait_for_ports: float = 0.0,
) -> int:
    """Serve the recording ``path`` (gRPC and the web viewer) until Ctrl-C, SIGTERM or SIGHUP.

    The ports are checked first (0: a free one); the addresses are printed
    on ``out`` (stdout) as soon as the server starts.  No viewer and no
    browser opens.  The server is the rerun binary in a process group of
    its own, stopped with this process (on Linux even by SIGKILL).

    Parameters
    ----------
    wait_for_ports : float
        Seconds to wait for busy ports to become free (a server that just
        stopped releases them a moment later).

    Returns
    -------
    int
        0 once stopped by a signal.

    Raises
    ------
    ServeError
        If a port is busy, the rerun executable cannot start or stops with
        an error.
    """
    out = out or sys.stdout
    bind = bind_address(bind)
    deadline = time.monotonic() + wait_for_ports
    while True:
        try:
            port = listen_port(bind, port, "--port")
            web_port = listen_port(bind, web_port, "--web-port")
            break
        except ServeError:
            if time.monotonic() >= deadline:
                raise
            time.sleep(0.2)
    if port == web_port:
        web_port = listen_port(bind, 0, "--web-port")
    grpc = grpc_url(bind, port)
    with signals_as_interrupt():
        proc = _spawn(serve_command(path, port, web_port, bind, direct=True))
        try:
            print(
                f"serving {path} (Ctrl-C or SIGTERM stops)\n"
                f"  web viewer: {web_viewer_url(bind, web_port, grpc)}\n"
                f"  gRPC:       {grpc}   (rerun --connect {grpc})",
                file=out,
                flush=True,
            )
            status = proc.wait()
        except KeyboardInterrupt:
            stop_process(proc)
            print("stopped serving", file=sys.stderr)
            return 0
        finally:
            if proc.poll() is None:  # any other exception: never leave the server behind
                stop_process(proc, timeout=0)
    if status != 0:
        raise ServeError(f"the rerun server stopped with exit status {status}")
    return 0


def serve_app(
    app, sock: socket.socket, *, name: str, out: TextIO | None = None, quiet: bool = False
) -> None:
    """Serve the ASGI ``app`` on the listening ``sock`` until Ctrl-C, SIGTERM or SIGHUP.

    Print the URL (``NAME: http://...``) before calling this, as soon as
    the socket is bound (:func:`listen_socket`, :func:`http_url`).  On a
    signal, open connections are closed, the socket is released and
    ``NAME: stopped (SIGTERM)`` is printed on ``out`` (stdout); the
    caller then exits with status 0, as ``replay --serve`` does.  With
    ``quiet`` there is no request log.
    """
    import uvicorn

    out = out or sys.stdout
    config = uvicorn.Config(
        app,
        log_level="warning" if quiet else "info",
        access_log=not quiet,
        lifespan="off",
        timeout_graceful_shutdown=3,
        limit_concurrency=64,
        h11_max_incomplete_event_size=64 * 1024,
    )
    server = _app_server_class()(config)
    try:
        server.run(sockets=[sock])
    finally:
        sock.close()
    print(f"{name}: stopped ({server.stopped_by or 'server exit'})", file=out, flush=True)


_STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


def _app_server_class():
    import uvicorn

    class Server(uvicorn.Server):
        """uvicorn's server, stopping on SIGINT/SIGTERM/SIGHUP without re-raising the signal.

        uvicorn re-delivers the signal after its shutdown, which would end
        the process with it (status 143, or a KeyboardInterrupt); the
        server says it stopped and returns instead.  A second Ctrl-C stops
        waiting for open connections.
        """

        stopped_by: str | None = None

        @contextlib.contextmanager
        def capture_signals(self):
            if threading.current_thread() is not threading.main_thread():
                yield
                return
            previous = {sig: signal.signal(sig, self._stop) for sig in _STOP_SIGNALS}
            try:
                yield
            finally:
                for sig, handler in previous.items():
                    signal.signal(sig, handler)

        def _stop(self, sig, frame) -> None:
            self.stopped_by = signal.Signals(sig).name
            if self.should_exit and sig == signal.SIGINT:
                self.force_exit = True
            self.should_exit = True

    return Server
