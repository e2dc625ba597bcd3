"""Every command, option and positional of the command line explains itself."""

import argparse
import subprocess
import sys

import pytest

from adaptfuzz.cli import build_parser, main
from adaptfuzz.version import __version__


def _walk(parser, path=()):
    """(command path, parser) for the parser and every sub-parser below it."""
    yield path, parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from _walk(sub, (*path, name))


PARSERS = list(_walk(build_parser()))


def test_the_walk_reaches_every_command():
    names = {" ".join(p) for p, _ in PARSERS}
    for cmd in ("run", "config show", "config list", "config check", "study gamma", "compare", "fis show", "fis eval",
                "fis convert", "fis plot", "fis fit", "export c", "export fmu", "montecarlo", "tune", "app"):
        assert cmd in names, cmd


@pytest.mark.parametrize("path,parser", PARSERS, ids=[" ".join(p) or "adaptfuzz" for p, _ in PARSERS])
def test_every_option_and_positional_has_help(path, parser):
    assert parser.description, f"{' '.join(path)}: no description"
    for action in parser._actions:
        name = "/".join(action.option_strings) or action.dest
        assert action.help and action.help != argparse.SUPPRESS and len(action.help) > 8, \
            f"adaptfuzz {' '.join(path)}: {name} has no help text"
        if isinstance(action, argparse._SubParsersAction):
            helps = {a.dest: a.help for a in action._choices_actions}
            for cmd in action.choices:
                assert helps.get(cmd), f"adaptfuzz {' '.join((*path, cmd))}: no one-line help in the list of commands"


@pytest.mark.parametrize("path,parser", PARSERS, ids=[" ".join(p) or "adaptfuzz" for p, _ in PARSERS])
def test_every_out_has_a_default_and_force(path, parser):
    opts = {o: a for a in parser._actions for o in a.option_strings}
    if "--out" not in opts or path in (("fis", "eval"), ("fis", "fit")):   # those two write one file, not a folder
        return
    assert not opts["--out"].required, f"{' '.join(path)}: --out is required"
    assert "default: runs/NAME" in opts["--out"].help, f"{' '.join(path)}: --out's help names no default"
    assert "--force" in opts, f"{' '.join(path)}: --out without --force"


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.strip() == f"adaptfuzz {__version__}"


def test_run_help_lists_every_output():
    r = subprocess.run([sys.executable, "-m", "adaptfuzz", "run", "--help"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    text = " ".join(r.stdout.split())
    for name in ("metrics.json", "trajectory.csv", "fig6.png", "membership.png", "friction.png", "theta.png",
                 "lyapunov.png", "frames.png", "estimates.png", "excitation.png"):
        assert name in text, name
