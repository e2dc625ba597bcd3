"""``adaptfuzz config show | list | check | schema | reference``: experiment and study files."""

from __future__ import annotations

import sys
from pathlib import Path

from ..config import ConfigError, Experiment, packaged_experiments, packaged_text
from .common import add_set, experiment_of

__all__ = ["add_parser"]


def cmd_show(args) -> int:
    from importlib import resources

    from ..config.studyfile import packaged_studies

    name = args.experiment
    if name in packaged_experiments():
        sys.stdout.write(packaged_text(name))
        return 0
    if name in packaged_studies():
        sys.stdout.write(resources.files("adaptfuzz").joinpath("experiments", "studies", f"{name}.toml").read_text())
        return 0
    path = Path(name)
    if path.exists():
        Experiment.load(path)  # validates
        sys.stdout.write(path.read_text())
        return 0
    raise ConfigError("", f"no packaged experiment, packaged study or file named {name!r}; packaged: "
                          f"{', '.join(packaged_experiments() + packaged_studies())}")


def cmd_list(args) -> int:
    from ..config.studyfile import packaged_studies, read_document

    print("experiments (adaptfuzz run NAME):")
    for name in packaged_experiments():
        exp = Experiment.load(name)
        print(f"  {name:<20} {exp.config.get('description', '')}")
    print("studies (adaptfuzz montecarlo NAME, adaptfuzz tune NAME):")
    for name in packaged_studies():
        cfg = read_document(name)[0]
        kind = "tune" if "tune" in cfg else "montecarlo"
        about = cfg.get("description") or cfg.get(kind, {}).get("description", "")
        print(f"  {name:<20} [{kind}] {about}".rstrip())
    return 0


def cmd_check(args) -> int:
    exp = experiment_of(args)
    print(f"{exp.source}: ok")
    return 0


def cmd_schema(args) -> int:
    import json

    from ..config.documents import json_schema

    sys.stdout.write(json.dumps(json_schema(study=args.study), indent=2) + "\n")
    return 0


def cmd_reference(args) -> int:
    from ..config.documents import reference

    sys.stdout.write(reference(study=args.study))
    return 0


def add_parser(sub) -> None:
    c = sub.add_parser("config", help="show, list or check experiment files", description="Experiment files.")
    csub = c.add_subparsers(dest="config_command", required=True, metavar="ACTION", help="what to do with the experiment")
    cs = csub.add_parser("show", help="print an experiment's TOML (a start for your own)", description="Print an experiment's TOML.")
    cs.add_argument("experiment", help="packaged experiment or study name (see config list), or TOML path")
    cs.set_defaults(func=cmd_show)
    cl = csub.add_parser("list", help="list the packaged experiments and studies",
                         description="List the packaged experiments and the packaged studies (Monte Carlo, tuning).")
    cl.set_defaults(func=cmd_list)
    cc = csub.add_parser("check", help="validate an experiment without running it", description="Validate an experiment.")
    cc.add_argument("experiment", help="packaged name or TOML path")
    add_set(cc)
    cc.set_defaults(func=cmd_check)
    cj = csub.add_parser("schema", help="print the JSON Schema of the experiment file (or of the study file)",
                         description="Print the JSON Schema (draft 2020-12) of the experiment file, for editors and checkers.")
    cj.add_argument("--study", action="store_true", help="the study file's schema")
    cj.set_defaults(func=cmd_schema)
    cr = csub.add_parser("reference", help="print the Markdown reference of the experiment file (or of the study file)",
                         description="Print the reference of every key: type, unit, default, range, description.")
    cr.add_argument("--study", action="store_true", help="the study file's reference")
    cr.set_defaults(func=cmd_reference)
