"""Running ``foonlogic explore`` for the tests: a real server in a subprocess, and Chromium.

:func:`running_explorer` starts the command as a user would (``--port 0``),
reads the URL it prints, waits (bounded) until the API answers, and
stops it with SIGTERM at the end, checking that it stopped cleanly.
:func:`chromium` starts Debian's Chromium under Playwright with the flags
this machine needs (no network, no sandbox as root) and a fresh profile;
Playwright never downloads a browser.
"""

from __future__ import annotations

import contextlib
import json
import os
import queue
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = os.environ.get("FOONLOGIC_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
]


@dataclass
class Running:
    url: str
    proc: subprocess.Popen
    stderr: Path
    exit_status: int | None = None
    """Set when the server has stopped."""
    last_output: str = ""
    """What it printed on stdout after its URL (set when it has stopped)."""

    def get(self, path: str, headers: dict | None = None):
        return request(self.url + path.lstrip("/"), headers=headers)

    def post(self, path: str, body, headers: dict | None = None):
        data = body if isinstance(body, bytes) else json.dumps(body).encode()
        return request(
            self.url + path.lstrip("/"),
            data=data,
            headers={"Content-Type": "application/json", **(headers or {})},
        )


def request(
    url: str,
    data: bytes | None = None,
    headers: dict | None = None,
    method: str | None = None,
    timeout: float = 60,
):
    """``(status, content type, body bytes)`` of one HTTP request (errors too)."""
    req = urllib.request.Request(url, data=data, headers=headers or {}, method=method)
    try:
        with urllib.request.urlopen(req, timeout=timeout) as res:
            return res.status, res.headers.get("Content-Type", ""), res.read()
    except urllib.error.HTTPError as exc:
        return exc.code, exc.headers.get("Content-Type", ""), exc.read()


@contextlib.contextmanager
def running_explorer(*args: str, start_timeout: float = 240):
    """A ``foonlogic explore ARGS --port 0`` server; yields :class:`Running`."""
    err = Path(tempfile.mkstemp(prefix="explore-stderr-", suffix=".log")[1])
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    with open(err, "w") as err_file:
        proc = subprocess.Popen(
            [sys.executable, "-m", "foonlogic", "explore", "--port", "0", "--quiet", *args],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=err_file,
            text=True,
            env=env,
            cwd=ROOT,
        )
    lines: queue.Queue = queue.Queue()
    running = None
    reader = threading.Thread(target=lambda: [lines.put(x) for x in proc.stdout], daemon=True)
    reader.start()
    try:
        try:
            first = lines.get(timeout=start_timeout)
        except queue.Empty:
            raise AssertionError(
                f"explore printed no URL in {start_timeout} s: {err.read_text()}"
            ) from None
        assert first.startswith("foonlogic explore: http://127.0.0.1:"), first
        url = first.split()[2]
        deadline = time.monotonic() + start_timeout
        while True:  # bounded: the server is loading the FOON
            try:
                status, _, _ = request(url + "api/summary", timeout=start_timeout)
                if status == 200:
                    break
            except (urllib.error.URLError, ConnectionError, TimeoutError):
                pass
            if proc.poll() is not None or time.monotonic() > deadline:
                raise AssertionError(f"explore did not start: {err.read_text()}")
            time.sleep(0.2)
        running = Running(url, proc, err)
        yield running
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGTERM)
            try:
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(timeout=30)
        reader.join(timeout=10)
        rest = []
        while not lines.empty():
            rest.append(lines.get())
        if running is not None:
            running.exit_status, running.last_output = proc.returncode, "".join(rest)
        proc.stdout.close()
        err.unlink(missing_ok=True)


def chromium_missing() -> bool:
    """Whether the system Chromium or the playwright package is missing."""
    try:
        import playwright  # noqa: F401
    except ImportError:
        return True
    return not (os.access(CHROMIUM, os.X_OK) or shutil.which("chromium"))


def needs_chromium():
    """A mark: browser tests skip only outside CI when Chromium is missing (CI must run them)."""
    return pytest.mark.skipif(
        chromium_missing() and not os.environ.get("CI"),
        reason="Debian's chromium or the playwright package is missing "
        "(scripts/setup.sh installs both)",
    )


@contextlib.contextmanager
def chromium(**context_options):
    """A fresh Chromium context (its own empty profile folder), closed at the end."""
    from playwright.sync_api import sync_playwright

    profile = tempfile.mkdtemp(prefix="explore-chromium-")
    try:
        with sync_playwright() as pw:
            ctx = pw.chromium.launch_persistent_context(
                profile,
                executable_path=CHROMIUM
                if os.access(CHROMIUM, os.X_OK)
                else shutil.which("chromium"),
                headless=True,
                args=CHROMIUM_FLAGS,
                accept_downloads=True,
                viewport={"width": 1400, "height": 900},
                **context_options,
            )
            try:
                yield ctx
            finally:
                ctx.close()
    finally:
        shutil.rmtree(profile, ignore_errors=True)
