"""The ``adaptfuzz`` command line: one module per command group (run, config, study, compare,
fis, export, montecarlo, benchmark, tune, app), each adding its parser with ``add_parser(sub)``.

The command groups are imported when the parser is built. A command line that will draw a run's
figures (``run`` without ``--no-figures``) starts the processes that draw them before that, before
numpy is imported: they import numpy and matplotlib while this process imports numpy, scipy and the
command, loads the experiment and simulates (`adaptfuzz.plotting.parallel`). Both import numpy, so
forking once it is imported would spare 0.06 s of CPU, but the drawing process, whose matplotlib
import is the longer of the two, would start 0.1 s later (measured on 2 idle cores: 0.92 s against
0.97 s end to end).

`entry` is the command itself (the ``adaptfuzz`` script and ``python -m adaptfuzz``): before
anything imports numpy it asks BLAS for one thread, unless the environment names a number; and
``run``, once its files are written, ends its process without tearing down the interpreter.
"""

from __future__ import annotations

import argparse
import atexit
import contextlib
import os
import sys

from ..errors import AdaptfuzzError

__all__ = ["main", "entry", "build_parser"]

#: The variables OpenBLAS reads for its number of threads, the first set winning.
BLAS_THREADS = ("OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS")


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr, "adaptfuzz: error: ...", exit status 2
    (argparse's own print the usage first)."""

    def error(self, message: str):
        self.exit(2, f"adaptfuzz: error: {' '.join(message.split())} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    from ..version import __version__

    p = Parser(prog="adaptfuzz", description="Lyapunov-based adaptive fuzzy control: design, simulate, verify. "
                                             "Every command writes into --out, by default runs/NAME (NAME: the file's "
                                             "stem, or the packaged name), and refuses a folder that holds another "
                                             "experiment's outputs unless --force is given.")
    p.add_argument("--version", action="version", version=f"adaptfuzz {__version__}",
                   help="print the version and exit")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND", help="the command (adaptfuzz COMMAND --help for its options)")
    from . import app, benchmark, compare, config, export, fis, montecarlo, run, study, tune

    for group in (run, config, study, compare, fis, export, montecarlo, benchmark, tune, app):
        group.add_parser(sub)
    return p


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        with _figures_ahead(argv) as drawing:
            args = build_parser().parse_args(argv)
            if drawing is not None and args.command == "run":
                args.figure_processes = drawing
            return args.func(args)
    except AdaptfuzzError as exc:
        print(f"adaptfuzz: error: {_one_line(str(exc))}", file=sys.stderr)
        return 2
    except OSError as exc:
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"adaptfuzz: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("adaptfuzz: interrupted", file=sys.stderr)
        return 130


def entry() -> None:
    """The ``adaptfuzz`` command: `main` on ``sys.argv``, then the process's exit with its status.

    BLAS gets one thread (``OPENBLAS_NUM_THREADS=1``) unless one of `BLAS_THREADS` is set: the
    commands' linear algebra is the design's small matrices, and the threads of a BLAS pool spin
    on the cores after each call, beside the core's own threads and the figure processes
    (measured on `adaptfuzz run paper --no-figures`, 2 cores: 0.1 s less CPU and wall time).

    ``run`` ends its process at once when it returns, its output flushed and the exit handlers
    run (multiprocessing's among them): its files are written and closed by then, and tearing
    down the interpreter with numpy, scipy and the extension loaded costs 50-80 ms (measured,
    against 5-12 ms for the exit itself) of a command that takes about a second.
    """
    if not any(os.environ.get(name) for name in BLAS_THREADS):
        os.environ["OPENBLAS_NUM_THREADS"] = "1"
    code = main()
    if sys.argv[1:2] == ["run"]:
        _end_now(code)
    sys.exit(code)


def _end_now(code: int) -> None:
    """End the process with status ``code`` now: output flushed, exit handlers run, modules left as they are."""
    for stream in (sys.stdout, sys.stderr):
        try:
            if stream is not None:
                stream.flush()
        except (OSError, ValueError):   # a closed pipe or stream: nothing more reaches it
            pass
    atexit._run_exitfuncs()
    os._exit(code)


def _figures_ahead(argv: list[str]):
    """Processes started to draw a run's figures when the command line reads as one that draws
    them (``run``, no ``--no-figures``, no help), else nothing; ended on leaving the block
    (`adaptfuzz.cli.run.cmd_run` ends them at once when the parsed arguments want no figures)."""
    if argv[:1] != ["run"] or any(a in ("--no-figures", "-h", "--help") for a in argv):
        return contextlib.nullcontext()
    from ..plotting.parallel import FigureProcesses

    return FigureProcesses()


def _one_line(text: str) -> str:
    """A message on one line (a reader's message may quote a line break of the input)."""
    return " ".join(text.split())
