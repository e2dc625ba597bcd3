"""The app's server: a Bokeh server on 127.0.0.1 with one page per browser tab and two download
routes, stopped cleanly by Ctrl-C (SIGINT) or SIGTERM."""

from __future__ import annotations

import errno
import signal
import sys
from concurrent.futures import ThreadPoolExecutor

from bokeh.application import Application
from bokeh.application.handlers.function import FunctionHandler
from bokeh.server.server import Server
from tornado.web import HTTPError, RequestHandler

from ..config import Experiment
from ..errors import ConfigError
from .view import AppView

__all__ = ["serve", "make_server"]


class _DownloadHandler(RequestHandler):
    """GET /download/experiment.toml?token=T (or trajectory.csv): the plotted run of tab T."""

    def initialize(self, views: dict):
        self.views = views

    def get(self, file: str):
        view = self.views.get(self.get_argument("token", ""))
        if view is None:
            raise HTTPError(404, "no such page (reload the app)")
        try:
            name, ctype, body = view.download(file)
        except LookupError as exc:
            raise HTTPError(404, str(exc)) from None
        self.set_header("Content-Type", f"{ctype}; charset=utf-8")
        self.set_header("Content-Disposition", f'attachment; filename="{name}"')
        self.write(body)


def make_server(experiment: Experiment, port: int, executor: ThreadPoolExecutor) -> Server:
    """A Bokeh server for an experiment on 127.0.0.1, bound to its port but not yet started.

    Each browser tab gets its own page (an `AppView` with its own edits); the routes
    ``/download/experiment.toml`` and ``/download/trajectory.csv`` serve the plotted run of the
    tab whose token they are given. Only pages from 127.0.0.1 and localhost on this port may
    open its websocket. Call ``start()`` and run its ``io_loop`` to serve, as `serve` does.

    Parameters
    ----------
    experiment : Experiment
        The experiment every page starts from.
    port : int
        The TCP port on 127.0.0.1.
    executor : concurrent.futures.ThreadPoolExecutor
        The worker threads the pages' runs go to (the caller shuts it down).

    Returns
    -------
    bokeh.server.server.Server
        The server.

    Raises
    ------
    ConfigError
        When the port is in use (keyed ``--port``).
    OSError
        When the port cannot be bound for another reason (a privileged port, say).
    """
    views: dict[str, AppView] = {}

    def page(doc):
        AppView(doc, experiment, executor, views)

    app = Application(FunctionHandler(page))
    origins = [f"127.0.0.1:{port}", f"localhost:{port}"]
    try:
        return Server({"/": app}, address="127.0.0.1", port=port, allow_websocket_origin=origins,
                      extra_patterns=[(r"/download/(experiment\.toml|trajectory\.csv)", _DownloadHandler, {"views": views})])
    except OSError as exc:
        if exc.errno == errno.EADDRINUSE:
            raise ConfigError("--port", f"127.0.0.1:{port} is in use; choose another port with --port N") from None
        raise


def serve(experiment: Experiment | str, port: int = 5006, open_browser: bool = True, out=sys.stdout) -> int:
    """Serve the app for an experiment on http://127.0.0.1:PORT/ until Ctrl-C or SIGTERM.

    This is ``adaptfuzz app``. It blocks: a line on ``out`` says where the page is, SIGINT or
    SIGTERM stops the server (the previous signal handlers are restored, running simulations
    are let finish and waiting ones cancelled), and a last line says it stopped.

    Parameters
    ----------
    experiment : Experiment or str
        The experiment, or a packaged name or TOML path to load.
    port : int, default 5006
        The TCP port on 127.0.0.1 (the app listens on the loopback interface only).
    open_browser : bool, default True
        Open the page in the default browser once the server runs.
    out : file-like, default sys.stdout
        Where the two status lines are written.

    Returns
    -------
    int
        0, the exit code of a clean stop.

    Raises
    ------
    ConfigError
        When the experiment cannot be loaded, or the port is in use.
    """
    exp = experiment if isinstance(experiment, Experiment) else Experiment.load(experiment)
    executor = ThreadPoolExecutor(max_workers=2, thread_name_prefix="adaptfuzz-app")
    server = make_server(exp, port, executor)
    server.start()
    loop = server.io_loop

    def stop(signum, frame):
        loop.add_callback_from_signal(loop.stop)

    previous = {s: signal.signal(s, stop) for s in (signal.SIGINT, signal.SIGTERM)}
    print(f"adaptfuzz app: {exp.name} on http://127.0.0.1:{port}/ (Ctrl-C stops)", file=out, flush=True)
    if open_browser:
        loop.add_callback(server.show, "/")
    try:
        loop.start()
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
        server.stop()
        executor.shutdown(wait=True, cancel_futures=True)
    print("adaptfuzz app: stopped", file=out, flush=True)
    return 0
