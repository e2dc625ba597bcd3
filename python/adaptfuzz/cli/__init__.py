"""The ``adaptfuzz`` command line: one module per command group (run, config, study, compare,
fis, export, montecarlo, tune, app), each adding its parser with ``add_parser(sub)``.

The command groups are imported when the parser is built. A command line that will draw a run's
figures (``run`` without ``--no-figures``) starts the processes that draw them before that, once
numpy and the classes of a run are imported (both processes need them): they import matplotlib
while this process imports scipy and the command, loads the experiment and simulates
(`adaptfuzz.plotting.parallel`).
"""

from __future__ import annotations

import argparse
import contextlib
import sys

from ..errors import AdaptfuzzError

__all__ = ["main", "build_parser"]


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr, "adaptfuzz: error: ...", exit status 2
    (argparse's own print the usage first)."""

    def error(self, message: str):
        self.exit(2, f"adaptfuzz: error: {' '.join(message.split())} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    p = Parser(prog="adaptfuzz", description="Lyapunov-based adaptive fuzzy control: design, simulate, verify.")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    from . import app, compare, config, export, fis, montecarlo, run, study, tune

    for group in (run, config, study, compare, fis, export, montecarlo, tune, app):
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


def _figures_ahead(argv: list[str]):
    """Processes started to draw a run's figures when the command line reads as one that draws
    them (``run``, no ``--no-figures``, no help), else nothing; ended on leaving the block
    (`adaptfuzz.cli.run.cmd_run` ends them at once when the parsed arguments want no figures)."""
    if argv[:1] != ["run"] or any(a in ("--no-figures", "-h", "--help") for a in argv):
        return contextlib.nullcontext()
    from .. import simulation  # noqa: F401  (numpy and the run's classes, which both processes need)
    from ..plotting.parallel import FigureProcesses

    return FigureProcesses()


def _one_line(text: str) -> str:
    """A message on one line (a reader's message may quote a line break of the input)."""
    return " ".join(text.split())
