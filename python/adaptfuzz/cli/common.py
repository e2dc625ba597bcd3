"""What several commands share: the experiment named on the command line and its ``--set``, and
the output folder of a command (``--out``, its default and its owner).

Every command that writes files writes them into one folder, ``--out``, by default
``runs/NAME`` where NAME is the file's stem for a file (``mine.toml`` -> ``mine``) and the
packaged name for a packaged experiment or study, followed for the commands other than ``run`` by
what they make (``runs/paper-compare``, ``runs/paper-c``). The folder keeps a marker file,
`MARKER`, naming the command and the source that wrote it; a command refuses a folder whose
marker names another source or another command unless ``--force`` is given, so that no run
overwrites another experiment's outputs.
"""

from __future__ import annotations

import json
from pathlib import Path

from ..config import Experiment
from ..config.paths import folder
from ..errors import ConfigError

__all__ = ["experiment_of", "add_set", "add_out", "name_of", "source_of", "output_folder", "MARKER"]

#: The marker file of an output folder: JSON ``{"command": ..., "source": ...}``.
MARKER = ".adaptfuzz-output.json"


def experiment_of(args) -> Experiment:
    """The experiment named on the command line, with its --set overrides."""
    exp = Experiment.load(args.experiment)
    return exp.with_overrides(args.set) if args.set else exp


def add_set(parser) -> None:
    parser.add_argument("--set", action="append", metavar="KEY=VALUE",
                        help="override a key, e.g. --set controller.gamma=500 or --set controller.design.q[0]=50 (repeatable)")


def add_out(parser, default: str, what: str = "output folder") -> None:
    """``--out DIR`` (default ``default``, e.g. ``runs/NAME-compare``) and ``--force``."""
    parser.add_argument("--out", metavar="DIR", help=f"{what} (default: {default}, NAME the file's stem or the "
                                                     "packaged name)")
    parser.add_argument("--force", action="store_true",
                        help="write into --out even when it holds the outputs of another experiment or command")


def _packaged(name: str) -> bool:
    from ..config import packaged_experiments

    if name in packaged_experiments():
        return True
    if Path(name).is_file():     # a file is named by its stem (and `run` needs no studies module)
        return False
    from ..studies.montecarlo import packaged_studies

    return name in packaged_studies()


def name_of(ref: str | Path) -> str:
    """NAME of a command line's experiment, study or file: the packaged name, or the file's stem."""
    s = str(ref)
    return s if _packaged(s) else Path(s).stem


def source_of(ref: str | Path) -> str:
    """What the marker names: ``packaged:NAME`` for a packaged experiment or study, else the file's absolute path."""
    s = str(ref)
    return f"packaged:{s}" if _packaged(s) else str(Path(s).resolve())


def output_folder(args, default_name: str, command: str, source: str) -> Path:
    """The output folder of a command, created: ``args.out`` or ``runs/default_name``.

    Parameters
    ----------
    args : argparse.Namespace
        With ``out`` (a path or None) and ``force``.
    default_name : str
        The folder below ``runs/`` when ``--out`` is not given.
    command : str
        The command that writes there ("run", "compare", ...).
    source : str
        What the outputs are made from (`source_of`; a study joins its experiment's and its own).

    Returns
    -------
    Path
        The folder, its marker written.

    Raises
    ------
    ConfigError
        Naming ``--out``, when the folder's marker names another command or source and ``--force``
        is not given, or when the folder cannot be made.
    """
    out = folder(Path(args.out) if getattr(args, "out", None) else Path("runs") / default_name, "--out")
    marker = out / MARKER
    mine = {"command": command, "source": source}
    if marker.is_file() and not getattr(args, "force", False):
        try:
            theirs = json.loads(marker.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, ValueError):
            theirs = None
        if not isinstance(theirs, dict) or {k: theirs.get(k) for k in mine} != mine:
            who = (f"`{theirs.get('command')}` of {theirs.get('source')}" if isinstance(theirs, dict)
                   else f"an unreadable {MARKER}")
            raise ConfigError("--out", f"{out} holds the outputs of {who}, not of `{command}` of {source}: "
                                       "choose another --out, or give --force to write there")
    try:
        marker.write_text(json.dumps(mine) + "\n", encoding="utf-8")
    except OSError as exc:
        raise ConfigError("--out", f"cannot write {marker}: {exc.strerror or exc}") from None
    return out


def study_output(args, command: str) -> tuple[str, str]:
    """NAME and source of a study command's (``montecarlo``, ``tune``) output folder.

    NAME is the study's own NAME when the positional is a study (a packaged study, or a file with
    no ``[plant]`` table), ``EXPERIMENT-STUDY`` with ``--study``, and ``EXPERIMENT-COMMAND`` for an
    experiment that holds its own table: a study of an own file never takes the packaged study's
    folder. The source joins the experiment's and the study's (`source_of`).
    """
    from ..studies.montecarlo import read_document

    pos, study = args.experiment, getattr(args, "study", None)
    if study is not None:
        return f"{name_of(pos)}-{name_of(study)}", f"{source_of(pos)} with study {source_of(study)}"
    cfg = read_document(pos)[0]
    return (name_of(pos) if "plant" not in cfg else f"{name_of(pos)}-{command}"), source_of(pos)
