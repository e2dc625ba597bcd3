"""The app's server: a Bokeh server on 127.0.0.1 with one page per browser tab and two download
routes, stopped cleanly by Ctrl-C (SIGINT) or SIGTERM.

Many users: a request for the page (``/``) is answered with a small fixed HTML page whose script
asks the Bokeh application (``/app``) for a session; the session's document is a placeholder, and
the page (its widgets, figures and first run) is built when the browser has rendered that
placeholder and says so over its websocket (Bokeh's ``document_ready`` event). So requests that
never run the page's script (a script, a crawler, a flood of them) cost the server a few bytes
written, no session and no simulation. At most ``ADAPTFUZZ_MAX_SESSIONS`` pages
(32 by default) are built at once; a browser beyond them gets a page that says so. Each page
queues its own runs, one at a time, a newer change replacing a waiting one (`AppView.request`),
so the worker threads' queue holds at most one run per page.
"""

from __future__ import annotations

import errno
import html
import signal
import sys
from concurrent.futures import ThreadPoolExecutor

from bokeh.application import Application
from bokeh.application.handlers.function import FunctionHandler
from bokeh.embed import server_document
from bokeh.events import DocumentReady
from bokeh.models import Div
from bokeh.server.server import Server
from tornado.web import HTTPError, RequestHandler

from ..config import Experiment
from ..config.budgets import MAX_SESSIONS, limit
from ..errors import ConfigError
from .view import AppView

__all__ = ["serve", "make_server", "Pages"]


class Pages:
    """The pages of a server: a placeholder for each request, the page built once its browser has
    rendered the placeholder, at most ``cap`` pages at a time.

    Parameters
    ----------
    experiment : Experiment
        The experiment every page starts from.
    executor : concurrent.futures.Executor
        Where the pages' runs are simulated.
    views : dict
        Token to page (`AppView`), shared with the download routes; a page leaves it when its
        session ends.
    cap : int
        The most pages built at once.
    """

    def __init__(self, experiment: Experiment, executor, views: dict, cap: int):
        self.experiment = experiment
        self.executor = executor
        self.views = views
        self.cap = cap
        #: Pages refused because the cap was reached (for the server's log and the tests).
        self.refused = 0

    def placeholder(self, doc) -> None:
        """The document of a new session: a line of text, and the page built when it is shown.

        Parameters
        ----------
        doc : bokeh.document.Document
            The session's document.
        """
        doc.title = f"adaptfuzz app: {self.experiment.name}"
        doc.add_root(Div(text="loading the app…", name="placeholder"))
        doc.on_event(DocumentReady, lambda event: self.open(doc))

    def open(self, doc) -> None:
        """Build the page in ``doc``, or say that the server serves its most pages already.

        Parameters
        ----------
        doc : bokeh.document.Document
            A document made by `placeholder`, whose browser has shown it (a second call for the
            same document changes nothing).
        """
        if doc.select_one({"name": "placeholder"}) is None:
            return  # built already (a reload of the same session)
        doc.clear()
        if len(self.views) >= self.cap:
            self.refused += 1
            doc.title = "adaptfuzz app: busy"
            doc.add_root(Div(name="busy", text=(
                f"<h2>adaptfuzz app: {html.escape(self.experiment.name)}</h2><p>The app serves {self.cap} pages at "
                "once, its limit, and all are open. Close one of its tabs, or reload this page in a minute. "
                "(The limit is ADAPTFUZZ_MAX_SESSIONS, read when the app starts.)</p>")))
            return
        AppView(doc, self.experiment, self.executor, self.views)


class _PageHandler(RequestHandler):
    """GET /: the app's page, a fixed HTML text whose script opens a session of ``/app``."""

    def initialize(self, html_text: str):
        self.html_text = html_text

    def get(self):
        self.set_header("Content-Type", "text/html; charset=utf-8")
        self.write(self.html_text)


def page_html(title: str, app_url: str) -> str:
    """The HTML of the app's page: its title and the script that embeds the application.

    Parameters
    ----------
    title : str
        The page's title.
    app_url : str
        The Bokeh application's URL (``http://127.0.0.1:PORT/app``), embedded by Bokeh's
        ``server_document``.

    Returns
    -------
    str
        The page, the same for every request.
    """
    return (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{html.escape(title)}</title></head>"
            f"<body>{server_document(app_url)}</body></html>\n")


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

    Each browser tab gets its own page (an `AppView` with its own edits), built when the browser
    has shown the placeholder a request gets, at most ``ADAPTFUZZ_MAX_SESSIONS`` at once (`Pages`); the routes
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
        When the port is in use (keyed ``--port``), or ``ADAPTFUZZ_MAX_SESSIONS`` is not a
        positive number.
    OSError
        When the port cannot be bound for another reason (a privileged port, say).
    """
    views: dict[str, AppView] = {}
    cap = int(limit("ADAPTFUZZ_MAX_SESSIONS", MAX_SESSIONS))
    pages = Pages(experiment, executor, views, cap)
    app = Application(FunctionHandler(pages.placeholder))
    origins = [f"127.0.0.1:{port}", f"localhost:{port}"]
    try:
        text = page_html(f"adaptfuzz app: {experiment.name}", f"http://127.0.0.1:{port}/app")
        return Server({"/app": app}, address="127.0.0.1", port=port, allow_websocket_origin=origins,
                      extra_patterns=[(r"/", _PageHandler, {"html_text": text}),
                                      (r"/download/(experiment\.toml|trajectory\.csv)", _DownloadHandler, {"views": views})])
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
