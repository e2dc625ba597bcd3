"""A run's figures drawn side by side, by processes started before the run exists.

A command that will draw a run's figures creates `FigureProcesses` first. It forks one process
that imports matplotlib and the figure modules while the command loads its experiment and
simulates (the command itself never imports matplotlib). The command then
`~FigureProcesses.submit` s the run (pickled through a pipe, in a thread, so that it writes its
other files meanwhile); the process forks helpers, which share what it imported and the run, and
each of them draws the figures of `adaptfuzz.plotting.experiment.run_figures` in turn, the
costliest first, until none is left. `~FigureProcesses.wait` returns their files in the order
`adaptfuzz.plotting.experiment.write_run` writes them, or raises what a drawing raised.

The files are those `write_run` writes, byte for byte. Without ``fork`` (only Linux forks here:
macOS's system libraries are not safe to fork), with one usable core (`default_processes`), or
when the environment variable ``ADAPTFUZZ_FIGURE_PROCESSES`` is 1, the figures are drawn in the calling process.
"""

from __future__ import annotations

import gc
import multiprocessing
import os
import pickle
import signal
import sys
import threading
import traceback
from multiprocessing.util import Finalize
from pathlib import Path

from ..errors import ConfigError

__all__ = ["FigureProcesses", "default_processes", "COST"]

#: Relative time to draw each figure (measured on the paper's run), so that the costliest start first.
COST = {"fig6.png": 8.0, "lyapunov.png": 5.0, "theta.png": 4.0, "excitation.png": 4.0, "frames.png": 4.0,
        "membership.png": 3.0, "estimates.png": 3.0, "friction.png": 2.0}

#: Most processes drawing one run's figures.
MAX_PROCESSES = 4


def default_processes() -> int:
    """The processes that draw a run's figures: ``ADAPTFUZZ_FIGURE_PROCESSES`` when set, else one
    and one more for each core the machine's load leaves idle (cores minus the 1-minute load
    average, a core counted from half of it idle), at least two when two cores are usable, at
    most the usable cores and `MAX_PROCESSES`. Two draw even when the machine's other work holds
    every core: the command's own process waits for them, and each figure is drawn once, so the
    second costs little (measured on 2 cores at a load average of 1.3-3.0, 5 runs each:
    `adaptfuzz run paper` 1.22 s with two processes, 1.77 s with one, 1.64 s of CPU against
    1.57 s). The 1-minute load average counts the previous runs of the command itself.

    Returns
    -------
    int
        At least 1 (1: in the calling process).

    Raises
    ------
    ConfigError
        When ``ADAPTFUZZ_FIGURE_PROCESSES`` is not a whole number >= 1.
    """
    given = os.environ.get("ADAPTFUZZ_FIGURE_PROCESSES", "").strip()
    if given:
        try:
            n = int(given)
        except ValueError:
            n = 0
        if n < 1:
            raise ConfigError("ADAPTFUZZ_FIGURE_PROCESSES", f"must be a whole number >= 1, got {given!r}")
        return n
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:   # not on Linux
        cores = os.cpu_count() or 1
    try:
        idle = int(cores - os.getloadavg()[0] + 0.5)
    except (AttributeError, OSError):   # no load average here
        idle = cores
    return max(1, min(cores, max(1 + idle, 2), MAX_PROCESSES))


class FigureProcesses:
    """Processes that draw a run's figures while the caller does the rest of its work.

    Parameters
    ----------
    processes : int, optional
        How many draw at once (default `default_processes`); 1 draws in the calling process, at
        `wait`.

    Examples
    --------
    >>> import adaptfuzz, tempfile
    >>> from adaptfuzz.plotting.parallel import FigureProcesses
    >>> with FigureProcesses() as drawing:
    ...     result = adaptfuzz.simulate("paper")
    ...     drawing.submit(result, tempfile.mkdtemp())
    ...     files = drawing.wait()
    >>> [p.name for p in files][:2]
    ['fig6.png', 'membership.png']
    """

    def __init__(self, processes: int | None = None):
        self.processes = default_processes() if processes is None else max(1, int(processes))
        self._process = None
        self._conn = None
        self._sender = None
        self._submitted = None
        if self.processes > 1 and sys.platform.startswith("linux"):
            ctx = multiprocessing.get_context("fork")
            self._conn, child = ctx.Pipe()
            for stream in (sys.stdout, sys.stderr):   # a forked child must not write the caller's buffered output again
                if stream is not None:
                    stream.flush()
            self._process = ctx.Process(target=_serve, args=(child, self.processes), name="adaptfuzz-figures")
            self._process.start()
            child.close()
            # ended when this object goes, or at exit before multiprocessing waits for its children
            self._finalizer = Finalize(self, _end, args=(self._conn, self._process), exitpriority=10)

    def submit(self, result, out) -> None:
        """Hand over a run whose figures go to ``out``.

        Parameters
        ----------
        result : Result
            The run.
        out : str or Path
            The folder (it must exist).
        """
        self._submitted = (result, Path(out))
        if self._process is not None:
            payload = pickle.dumps(self._submitted, protocol=pickle.HIGHEST_PROTOCOL)
            self._sender = threading.Thread(target=self._send, args=(payload,), daemon=True)
            self._sender.start()

    def _send(self, payload: bytes) -> None:
        try:
            self._conn.send_bytes(payload)
        except OSError:   # the process has ended: wait() says how
            pass

    def wait(self) -> list[Path]:
        """The figures of the submitted run, once drawn.

        Returns
        -------
        list of Path
            The files, in the order `adaptfuzz.plotting.experiment.write_run` writes them.

        Raises
        ------
        ChildProcessError
            When the drawing process ended without an answer (it was killed).
        """
        if self._submitted is None:
            raise RuntimeError("FigureProcesses.wait: no run was submitted")
        if self._process is None:
            from .experiment import write_run

            return write_run(*self._submitted)
        self._sender.join()
        try:
            status, value = self._conn.recv()
        except (EOFError, OSError):
            self._process.join(5)
            raise ChildProcessError(f"the process drawing the figures ended with status {self._process.exitcode} "
                                    "before drawing them") from None
        self._process.join()
        if status == "error":
            raise value
        return value

    def close(self) -> None:
        """End the drawing process (at once, when no run was submitted or the figures were not awaited)."""
        if self._process is not None:
            self._finalizer()
            self._process = None

    def __enter__(self) -> "FigureProcesses":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _end(conn, process) -> None:
    conn.close()
    if process.is_alive():
        process.terminate()
    process.join()


def _prepare() -> None:
    """What every drawing needs first, done once before the helpers are forked: matplotlib and
    the figure modules imported, and the modules of a run's classes, which reading the run needs
    (this process may have been forked before the caller imported them). Nothing is drawn ahead:
    a first small figure drawn here (fonts loaded, caches filled) took 0.03 s and spared each
    figure process 0.005 s (measured)."""
    from .. import simulation  # noqa: F401  (the Result class and the experiment's, unpickled)
    from . import experiment, stability, swingup  # noqa: F401  (imported for the helpers)


def _serve(conn, processes: int) -> None:
    """The drawing process: prepare, wait for a run, draw its figures with helpers, answer."""
    helpers = []

    def ended(signum, frame):   # the caller ends this process: its helpers end with it
        for h in helpers:
            h.terminate()
        os._exit(128 + signum)

    signal.signal(signal.SIGTERM, ended)
    signal.signal(signal.SIGINT, signal.SIG_IGN)   # Ctrl-C reaches the caller, which ends this process
    try:
        _prepare()
        # what is imported lives as long as the process: the collector leaves it alone from here
        # on, in this process and in the helpers forked from it (2 % fewer instructions drawing
        # the paper run's figures, counted by callgrind)
        gc.freeze()
        try:
            result, out = pickle.loads(conn.recv_bytes())
        except (EOFError, OSError):   # the caller ended without a run
            return
        from .experiment import run_figures

        jobs = run_figures(result, out)
        order = sorted(range(len(jobs)), key=lambda i: -COST.get(jobs[i][0].name, 1.0))
        ctx = multiprocessing.get_context("fork")
        counter = ctx.Value("i", 0)
        answers = []
        for _ in range(min(processes, len(jobs)) - 1):
            mine, theirs = ctx.Pipe(duplex=False)
            h = ctx.Process(target=_help, args=(jobs, order, counter, theirs), name="adaptfuzz-figures", daemon=True)
            h.start()
            theirs.close()
            helpers.append(h)
            answers.append(mine)
        drawn = dict(_draw(jobs, order, counter))
        for h, a in zip(helpers, answers):
            try:
                status, value = a.recv()
            except EOFError:
                raise ChildProcessError(f"a process drawing the figures ended with status {h.exitcode}") from None
            h.join()
            if status == "error":
                raise value
            drawn.update(value)
        _answer(conn, ("ok", [drawn[i] for i in range(len(jobs))]))
    except BaseException as exc:
        for h in helpers:
            h.terminate()
        _answer(conn, ("error", _portable(exc)))
    finally:
        conn.close()


def _help(jobs, order, counter, conn) -> None:
    """A helper: draw figures until none is left, answer with their files."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    try:
        answer = ("ok", _draw(jobs, order, counter))
    except BaseException as exc:
        answer = ("error", _portable(exc))
    _answer(conn, answer)
    conn.close()


def _answer(conn, answer) -> None:
    try:
        conn.send(answer)
    except OSError:   # the asker has gone
        pass


def _draw(jobs, order, counter) -> list[tuple[int, Path]]:
    """Take the next figure not yet taken (the shared counter), draw it, until none is left."""
    drawn = []
    while True:
        with counter.get_lock():
            k = counter.value
            counter.value = k + 1
        if k >= len(order):
            return drawn
        i = order[k]
        drawn.append((i, jobs[i][1]()))


def _portable(exc: BaseException) -> BaseException:
    """The exception itself when it survives pickling, else a RuntimeError with its traceback."""
    try:
        pickle.loads(pickle.dumps(exc))
        return exc
    except Exception:
        text = "".join(traceback.format_exception(exc)).strip()
        return RuntimeError(f"drawing the figures failed: {text}")
