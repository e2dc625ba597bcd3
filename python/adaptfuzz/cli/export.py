"""``adaptfuzz export c|fmu EXPERIMENT --out DIR [--prefix NAME] [--set key=value ...]`` (docs/export.md)."""

from __future__ import annotations

import argparse
import sys

from ..errors import ExportError
from .common import add_set, experiment_of

__all__ = ["add_parser"]


def _export(args, write) -> int:
    """Load the experiment (with ``--set``), call ``write(exp)`` and print the paths it returns."""
    exp = experiment_of(args)
    try:
        paths = write(exp)
    except ExportError as exc:
        where = f"{exp.source}: " if exp.source and exc.key.startswith("controller") else ""
        print(f"adaptfuzz: error: {where}{exc}", file=sys.stderr)
        return 2
    for p in paths:
        print(p)
    return 0


def cmd_export_c(args) -> int:
    from ..export.c import export_c

    from ..config.paths import folder

    return _export(args, lambda exp: export_c(exp, folder(args.out, "--out"), prefix=args.prefix, real=args.real))


def cmd_export_fmu(args) -> int:
    from ..export.fmu import export_fmu

    from ..config.paths import folder

    return _export(args, lambda exp: [export_fmu(exp, folder(args.out, "--out"), name=args.prefix, inputs=args.inputs, fmi=args.fmi, real=args.real)])


def add_parser(sub) -> argparse.ArgumentParser:
    """Add the ``export`` command (``export c``, ``export fmu``) to ``sub``, the subparsers of the main parser."""
    e = sub.add_parser("export", help="export a controller as embedded code or an FMU", description="Export an experiment's controller.")
    esub = e.add_subparsers(dest="export_command", required=True, metavar="TARGET")
    c = esub.add_parser("c", help="C99 source and header of the adaptive fuzzy controller",
                        description="Write PREFIX.h and PREFIX.c: the experiment's adaptive fuzzy controller in C99, no allocation, "
                                    "Theta-hat in a state struct the caller owns (docs/export.md).")
    c.add_argument("experiment", help="packaged name or TOML path")
    c.add_argument("--out", required=True, help="output folder")
    c.add_argument("--prefix", default="afz", help="C identifier prefixed to every exported name (default afz)")
    c.add_argument("--real", default="double", choices=["double", "float"], help="floating type (default double: exact)")
    add_set(c)
    c.set_defaults(func=cmd_export_c)
    f = esub.add_parser("fmu", help="co-simulation FMU (FMI 2.0 or 3.0) of the adaptive fuzzy controller",
                        description="Write DIR/NAME.fmu: the experiment's adaptive fuzzy controller as a co-simulation FMU "
                                    "(C sources inside, binary for this platform built with the system C compiler; docs/export.md).")
    f.add_argument("experiment", help="packaged name or TOML path")
    f.add_argument("--out", required=True, help="output folder")
    f.add_argument("--prefix", default=None, help="model identifier and C prefix (default: the experiment's name)")
    f.add_argument("--fmi", default="2", choices=["2", "3"], help="FMI version: 2 (2.0, the default) or 3 (3.0)")
    f.add_argument("--inputs", default="state", choices=["state", "error", "position"],
                   help="real inputs: measured states x1..xn and reference xref1..xrefn (default), the errors e1..en, "
                        "or x1 and xref1 alone (position: a controller with [controller.estimator])")
    f.add_argument("--real", default="double", choices=["double", "float"], help="floating type inside (default double: exact)")
    add_set(f)
    f.set_defaults(func=cmd_export_fmu)
    return e
