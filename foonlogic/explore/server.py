"""Serving the explorer: bind first, print the URL at once, run until Ctrl-C or SIGTERM.

The socket is bound before the server starts, so that ``--port 0`` (a
free port) prints the port really used and a busy port is one clear
error (:class:`ServeError`), not a traceback.  uvicorn runs the app on
the socket in this thread and stops cleanly on SIGINT, SIGTERM and SIGHUP
(open connections are closed, the socket is released, exit status 0).
"""

from __future__ import annotations

import contextlib
import errno
import ipaddress
import signal
import socket
import sys
import threading
from typing import TextIO

__all__ = ["bind", "announce", "serve", "url_of", "is_loopback", "ServeError"]


class ServeError(Exception):
    """The server cannot listen where it was asked to."""


def is_loopback(host: str) -> bool:
    """Whether ``host`` is this machine only (127.0.0.0/8, ::1 or ``localhost``)."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def bind(host: str, port: int) -> socket.socket:
    """A listening TCP socket on ``host``:``port`` (0: a free port).

    Raises
    ------
    ServeError
        If the port is taken, the address is not this machine's, or the
        name does not resolve.
    """
    try:
        infos = socket.getaddrinfo(
            host.strip("[]"), port, type=socket.SOCK_STREAM, flags=socket.AI_PASSIVE
        )
    except socket.gaierror as exc:
        raise ServeError(f"cannot listen on {host}: {exc.strerror}") from None
    family, _, _, _, address = infos[0]
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind(address)
        sock.listen(128)
    except OSError as exc:
        sock.close()
        if exc.errno == errno.EADDRINUSE:
            raise ServeError(
                f"port {port} on {host} is in use by another program; choose "
                f"another with --port N, or --port 0 for a free one"
            ) from None
        if exc.errno == errno.EADDRNOTAVAIL:
            raise ServeError(f"cannot listen on {host}: not an address of this machine") from None
        if exc.errno == errno.EACCES:
            raise ServeError(
                f"cannot listen on port {port}: permission denied (ports below 1024 need root)"
            ) from None
        raise ServeError(f"cannot listen on {host}:{port}: {exc.strerror}") from None
    sock.set_inheritable(True)
    return sock


def url_of(sock: socket.socket) -> str:
    """The ``http://`` URL of a bound socket."""
    host, port = sock.getsockname()[:2]
    if ":" in host:
        host = f"[{host}]"
    return f"http://{host}:{port}/"


def announce(sock: socket.socket, out: TextIO | None = None) -> None:
    """Print the URL of ``sock`` (and flush): requests made from now on wait, then get answered."""
    print(
        f"foonlogic explore: {url_of(sock)}  (Ctrl-C to stop)", file=out or sys.stdout, flush=True
    )


def serve(app, sock: socket.socket, *, out: TextIO | None = None, quiet: bool = False) -> None:
    """Serve ``app`` on the bound socket ``sock`` until SIGINT or SIGTERM.

    Call :func:`announce` first, as soon as the socket is bound: a browser
    opened on the URL waits in the socket's backlog until the app is ready.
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
    server = _Server(config)
    try:
        server.run(sockets=[sock])
    finally:
        sock.close()
    print(
        f"foonlogic explore: stopped ({server.stopped_by or 'server exit'})", file=out, flush=True
    )


def _server_class():
    import uvicorn

    class Server(uvicorn.Server):
        """uvicorn's server, stopping on SIGINT/SIGTERM without re-raising the signal.

        uvicorn re-delivers the signal after its shutdown, which would end
        the process with it (status 143, or a KeyboardInterrupt); the
        explorer says it stopped and exits with status 0 instead.
        """

        stopped_by: str | None = None

        @contextlib.contextmanager
        def capture_signals(self):
            if threading.current_thread() is not threading.main_thread():
                yield
                return
            previous = {sig: signal.signal(sig, self._stop) for sig in _SIGNALS}
            try:
                yield
            finally:
                for sig, handler in previous.items():
                    signal.signal(sig, handler)

        def _stop(self, sig, frame) -> None:
            self.stopped_by = signal.Signals(sig).name
            if self.should_exit and sig == signal.SIGINT:
                self.force_exit = True  # a second Ctrl-C: stop waiting for connections
            self.should_exit = True

    return Server


def _Server(config):
    return _server_class()(config)


_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
