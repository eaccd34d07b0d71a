"""A run's recording with live sinks: its file, a viewer streamed to, a server of its own.

:func:`open_run_recording` opens the recording stream that
:func:`foonlogic.execution.execute` logs a run to (``execute`` and
``run``): always the ``.rrd`` file, and optionally a rerun viewer it is
streamed to (``--connect``) and a gRPC server in this process with the
rerun web viewer beside it (``--serve``), whose addresses are printed as
soon as they listen.  The stream is closed with
:func:`~foonlogic.viz.rerun.close_recording`, the web viewer stopped with
:func:`~foonlogic.serving.stop_process`.
"""

from __future__ import annotations

import os
import subprocess
import sys
import uuid
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, TextIO

import rerun as rr

from ..serving import ServeError, grpc_url, start_web_viewer, web_viewer_url
from .rerun import APPLICATION_ID, default_blueprint

__all__ = ["LiveServer", "RunRecording", "open_run_recording"]


@dataclass(frozen=True)
class LiveServer:
    """Where a run is served live: a gRPC server on ``bind``:``port``, the web viewer on
    ``web_port`` (ports checked free beforehand, :func:`foonlogic.serving.listen_port`)."""

    bind: str
    port: int
    web_port: int


@dataclass
class RunRecording:
    """The stream a run is logged to, and the web viewer process serving it (if any)."""

    stream: rr.RecordingStream
    web_viewer: subprocess.Popen | None = None


def open_run_recording(
    path: os.PathLike | str,
    name: str,
    *,
    connect: str | None = None,
    serve: LiveServer | None = None,
    out: TextIO | None = None,
    lanes: Sequence[str] | None = None,
) -> RunRecording:
    """A new recording stream (not global) written to ``path``, named ``name``.

    Parameters
    ----------
    connect : str, optional
        Also stream to the rerun viewer at this gRPC address
        (``rerun+http://HOST:PORT/proxy``).
    serve : LiveServer, optional
        Also serve the run live: the gRPC server and the web viewer, both
        addresses printed on ``out`` (stdout) at once.
    lanes : sequence of str, optional
        The performers of a concurrent run: the viewer layout gets a lane
        per performer (:func:`~foonlogic.viz.rerun.default_blueprint`).

    Raises
    ------
    ServeError
        If the gRPC server cannot listen, or the web viewer cannot start.
    """
    blueprint = default_blueprint(lanes)
    stream = rr.RecordingStream(APPLICATION_ID, recording_id=uuid.uuid4())
    if not (connect or serve):
        stream.save(os.fspath(path), default_blueprint=blueprint)
        stream.send_recording_name(name)
        return RunRecording(stream)
    sinks: list[Any] = [rr.FileSink(os.fspath(path))]
    if connect:
        sinks.append(rr.GrpcSink(connect))
    web_viewer = None
    if serve is not None:
        try:
            sinks.append(rr.GrpcServerSink(bind_ip=serve.bind, port=serve.port))
            stream.set_sinks(*sinks, default_blueprint=blueprint)
        except (RuntimeError, OSError) as exc:
            raise ServeError(
                f"cannot listen on {serve.bind} port {serve.port} ({exc}); give "
                "another --port, or 0 for a free one"
            ) from None
        grpc = grpc_url(serve.bind, serve.port)
        web_viewer = start_web_viewer(grpc, serve.bind, serve.web_port)
        print(
            f"serving the run live (Ctrl-C or SIGTERM stops)\n"
            f"  web viewer: {web_viewer_url(serve.bind, serve.web_port, grpc)}\n"
            f"  gRPC:       {grpc}   (rerun --connect {grpc})",
            file=out or sys.stdout,
            flush=True,
        )
    else:
        stream.set_sinks(*sinks, default_blueprint=blueprint)
    stream.send_recording_name(name)
    return RunRecording(stream, web_viewer)
