"""Servers bind 127.0.0.1 unless told otherwise, print their URL at once, and a busy port
is one clear line (foonlogic/serving.py, `run/execute --serve`, `replay --serve`).

The bind address is checked with socket probes: the listening sockets of the
printed ports (Linux ``/proc/net/tcp``) are on 127.0.0.1 only, they accept
connections there, and they refuse them on the machine's other addresses.
"""

from __future__ import annotations

import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from foonlogic.kb import EXAMPLES
from foonlogic.recordings import read_recording
from foonlogic.serving import (
    ServeError,
    bind_address,
    grpc_url,
    listen_port,
    url_host,
    web_viewer_url,
)

sys.path.insert(0, str(Path(__file__).resolve().parent))
from test_recording import rrd_verify  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
WEIGHTED = EXAMPLES / "weighted"
needs_proc = pytest.mark.skipif(not Path("/proc/net/tcp").exists(), reason="needs Linux /proc")


def _env() -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    return {**env, "PYTHONPATH": str(ROOT), "BROWSER": "false"}


def _listening(port: int) -> set[str]:
    """The local IPv4 addresses on which a TCP socket listens on ``port`` (``/proc/net/tcp``)."""
    found = set()
    for line in Path("/proc/net/tcp").read_text().splitlines()[1:]:
        fields = line.split()
        address, hex_port = fields[1].split(":")
        if fields[3] == "0A" and int(hex_port, 16) == port:  # LISTEN
            found.add(socket.inet_ntoa(bytes.fromhex(address)[::-1]))
    return found


def _accepts(host: str, port: int) -> bool:
    with socket.socket() as sock:
        sock.settimeout(2)
        return sock.connect_ex((host, port)) == 0


def _other_addresses() -> list[str]:
    """This machine's IPv4 addresses that are not loopback (may be none in a sandbox)."""
    out = set()
    try:
        for info in socket.getaddrinfo(socket.gethostname(), None, socket.AF_INET):
            out.add(info[4][0])
    except OSError:
        pass
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        try:
            sock.connect(("192.0.2.1", 9))  # no packet is sent: only the route is chosen
            out.add(sock.getsockname()[0])
        except OSError:
            pass
    return sorted(a for a in out if not a.startswith("127."))


def test_helpers():
    assert bind_address("localhost") == "127.0.0.1" and bind_address("0.0.0.0") == "0.0.0.0"
    assert url_host("::") == "[::1]" and grpc_url("0.0.0.0", 5) == "rerun+http://127.0.0.1:5/proxy"
    assert web_viewer_url("127.0.0.1", 9, "rerun+http://127.0.0.1:5/proxy") == (
        "http://127.0.0.1:9/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A5%2Fproxy"
    )
    with pytest.raises(ServeError, match="not an IP address"):
        bind_address("example.org")


def test_listen_port_on_a_busy_port_is_a_serve_error():
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        with pytest.raises(
            ServeError,
            match=f"cannot listen on 127.0.0.1 port {port} .*give "
            "another --port, or 0 for a free one",
        ):
            listen_port("127.0.0.1", port, "--port")
    assert listen_port("127.0.0.1", 0) > 0


@needs_proc
def test_execute_serve_binds_localhost_prints_urls_at_once_and_stops_on_sigterm(tmp_path):
    log = tmp_path / "live.rrd"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "foonlogic",
            "execute",
            "--foon",
            str(WEIGHTED),
            "--goal",
            str(WEIGHTED / "mashed_potato_goal.json"),
            "--kitchen",
            str(WEIGHTED / "mashed_potato_kitchen.json"),
            "--human-steps",
            "2",
            "--interactive",
            "--seed",
            "1",
            "--serve",
            "--port",
            "0",
            "--web-port",
            "0",
            "--log",
            str(log),
        ],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=_env(),
        cwd=tmp_path,
        start_new_session=True,
    )
    seen = bytearray()

    def pump() -> None:
        while chunk := proc.stdout.read1(4096):
            seen.extend(chunk)

    threading.Thread(target=pump, daemon=True).start()
    try:
        deadline = time.monotonic() + 300
        while b"done / failed / skip" not in seen:  # waits for the human at step 2
            assert proc.poll() is None, proc.stderr.read().decode()
            assert time.monotonic() < deadline, bytes(seen)
            time.sleep(0.05)
        text = seen.decode()
        web = re.search(r"web viewer: http://127\.0\.0\.1:(\d+)/\?url=\S+", text)
        grpc = re.search(r"gRPC: +rerun\+http://127\.0\.0\.1:(\d+)/proxy", text)
        assert web and grpc, text
        # printed before the first step, not at the end
        assert text.index("serving the run live") < text.index("Please do step 2")
        for port in (int(web.group(1)), int(grpc.group(1))):
            for _ in range(100):  # the web viewer takes a moment
                if _listening(port):
                    break
                time.sleep(0.1)
            assert _listening(port) == {"127.0.0.1"}, port
            assert _accepts("127.0.0.1", port)
            for other in _other_addresses():
                assert not _accepts(other, port), (other, port)
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(timeout=120) == 128 + signal.SIGTERM
        err = proc.stderr.read().decode()
        assert "stopped by SIGTERM" in err and "Traceback" not in err
        for port in (int(web.group(1)), int(grpc.group(1))):
            for _ in range(100):
                if not _listening(port):
                    break
                time.sleep(0.1)
            assert not _listening(port), f"a server still listens on {port}"
        assert rrd_verify(log).returncode == 0
        assert read_recording(log).report.status == "interrupted"
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def test_run_serve_on_a_busy_port_is_one_line_and_records_nothing(tmp_path):
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        run = subprocess.run(
            [sys.executable, "-m", "foonlogic", "run", "--serve", "--port", str(port)],
            capture_output=True,
            text=True,
            env=_env(),
            cwd=tmp_path,
            timeout=300,
            stdin=subprocess.DEVNULL,
        )
    assert run.returncode == 1
    assert run.stderr.strip().splitlines() == [
        f"foonlogic: error: cannot listen on 127.0.0.1 port {port} (Address already in use); "
        "give another --port, or 0 for a free one"
    ]
    assert not (tmp_path / "logs").exists() or not list((tmp_path / "logs").iterdir())


@pytest.mark.parametrize("command", [["run"], ["replay", "x.rrd"]])
def test_bind_must_be_an_ip_address(command, tmp_path):
    run = subprocess.run(
        [sys.executable, "-m", "foonlogic", *command, "--serve", "--bind", "example.org"],
        capture_output=True,
        text=True,
        env=_env(),
        cwd=tmp_path,
        timeout=300,
    )
    assert run.returncode == 2 and "not an IP address to listen on: 'example.org'" in run.stderr
