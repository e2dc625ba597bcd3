"""``adaptfuzz export c|fmu EXPERIMENT [--out DIR] [--prefix NAME] [--set key=value ...]`` (docs/export.md)."""

from __future__ import annotations

import argparse
import re
import sys

from ..errors import ExportError
from .common import add_out, add_set, experiment_of, name_of, output_folder, source_of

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


def c_name(name: str) -> str:
    """``name`` as a C identifier: every character that is not a letter, digit or ``_`` made ``_``,
    and ``_`` before a leading digit (``paper-encoder`` -> ``paper_encoder``)."""
    ident = re.sub(r"[^A-Za-z0-9_]", "_", name) or "controller"
    return "_" + ident if ident[0].isdigit() else ident


def _out_and_prefix(args, target: str):
    name = name_of(args.experiment)
    out = output_folder(args, f"{name}-{target}", f"export {target}", source_of(args.experiment))
    return out, args.prefix if args.prefix is not None else c_name(name)


def cmd_export_c(args) -> int:
    from ..export.c import export_c

    def write(exp):
        out, prefix = _out_and_prefix(args, "c")
        return export_c(exp, out, prefix=prefix, real=args.real)

    return _export(args, write)


def cmd_export_fmu(args) -> int:
    from ..export.fmu import export_fmu

    def write(exp):
        out, prefix = _out_and_prefix(args, "fmu")
        return [export_fmu(exp, out, name=prefix, inputs=args.inputs, fmi=args.fmi, real=args.real)]

    return _export(args, write)


def add_parser(sub) -> argparse.ArgumentParser:
    """Add the ``export`` command (``export c``, ``export fmu``) to ``sub``, the subparsers of the main parser."""
    e = sub.add_parser("export", help="export a controller as embedded code or an FMU", description="Export an experiment's controller.")
    esub = e.add_subparsers(dest="export_command", required=True, metavar="TARGET", help="what to write: C sources or an FMU")
    c = esub.add_parser("c", help="C99 source and header of the adaptive fuzzy controller",
                        description="Write PREFIX.h and PREFIX.c: the experiment's adaptive fuzzy controller in C99, no allocation, "
                                    "Theta-hat in a state struct the caller owns (docs/export.md).")
    c.add_argument("experiment", help="packaged name or TOML path")
    add_out(c, "runs/NAME-c")
    c.add_argument("--prefix", default=None, help="C identifier prefixed to every exported name (default: NAME as a "
                                                  "C identifier, e.g. paper_encoder)")
    c.add_argument("--real", default="double", choices=["double", "float"], help="floating type (default double: exact)")
    add_set(c)
    c.set_defaults(func=cmd_export_c)
    f = esub.add_parser("fmu", help="co-simulation FMU (FMI 2.0 or 3.0) of the adaptive fuzzy controller",
                        description="Write DIR/NAME.fmu: the experiment's adaptive fuzzy controller as a co-simulation FMU "
                                    "(C sources inside, binary for this platform built with the system C compiler; docs/export.md).")
    f.add_argument("experiment", help="packaged name or TOML path")
    add_out(f, "runs/NAME-fmu")
    f.add_argument("--prefix", default=None, help="model identifier and C prefix (default: NAME as a C identifier, "
                                                  "e.g. paper_encoder)")
    f.add_argument("--fmi", default="2", choices=["2", "3"], help="FMI version: 2 (2.0, the default) or 3 (3.0)")
    f.add_argument("--inputs", default="state", choices=["state", "error", "position"],
                   help="real inputs: measured states x1..xn and reference xref1..xrefn (default), the errors e1..en, "
                        "or x1 and xref1 alone (position: a controller with [controller.estimator])")
    f.add_argument("--real", default="double", choices=["double", "float"], help="floating type inside (default double: exact)")
    add_set(f)
    f.set_defaults(func=cmd_export_fmu)
    return e
