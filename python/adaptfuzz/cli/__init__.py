"""The ``adaptfuzz`` command line: one module per command group (run, config, study, compare,
fis, export, montecarlo, tune, app), each adding its parser with ``add_parser(sub)``."""

from __future__ import annotations

import argparse
import sys

from ..errors import AdaptfuzzError
from . import app, compare, config, export, fis, montecarlo, run, study, tune

__all__ = ["main", "build_parser"]


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr, "adaptfuzz: error: ...", exit status 2
    (argparse's own print the usage first)."""

    def error(self, message: str):
        self.exit(2, f"adaptfuzz: error: {' '.join(message.split())} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    p = Parser(prog="adaptfuzz", description="Lyapunov-based adaptive fuzzy control: design, simulate, verify.")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for group in (run, config, study, compare, fis, export, montecarlo, tune, app):
        group.add_parser(sub)
    return p


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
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


def _one_line(text: str) -> str:
    """A message on one line (a reader's message may quote a line break of the input)."""
    return " ".join(text.split())
