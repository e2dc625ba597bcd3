"""Co-simulation FMU (FMI 2.0 or 3.0) of the adaptive fuzzy controller (docs/export.md).

``export_fmu(experiment, out_dir, name=None)`` writes ``<out_dir>/<name>.fmu``: a zip with
``modelDescription.xml``, ``sources/`` (the controller from `adaptfuzz.export.c.export_c` with
its parameters in the state struct, and ``<name>_fmi2.c`` or ``<name>_fmi3.c``, the FMI functions
around it) and the binary for this platform, built from those sources with the system C compiler.

The FMU samples its inputs at the start of each communication step and runs one controller period
(``<name>_step``, Ts) at every sample instant t0 + k Ts inside [t, t + h): with h = Ts (the default
step) each ``DoStep`` is one period, a larger h runs several periods on the held inputs. Its inputs
are the measured tracked states x1 .. xn and the reference on them xref1 .. xrefn (xref_i the
(i-1)-th derivative of the reference), the tracking errors e1 .. en, or, for a controller that
estimates the error's derivatives (``[controller.estimator]``), the position x1 and its reference
xref1 alone; its output is u; b_hat,
gamma and the modification's settings are tunable parameters; Theta-hat is internal (``theta``,
local) and is saved, restored and serialized with the FMU state.
"""

from __future__ import annotations

import hashlib
import os
import platform
import re
import shutil
import subprocess
import tempfile
import uuid
import zipfile
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from ..errors import ExportError
from .c import TUNABLE, check_prefix, controller_of, export_c

__all__ = ["export_fmu", "INPUTS", "FMI_VERSIONS", "platform_folder", "find_compiler", "shared_flags"]

#: What the FMU's real inputs are: the measured tracked states and the reference on them, the errors, or
#: the measured position and the reference on it alone (a controller that estimates e_2 .. e_n).
INPUTS = ("state", "error", "position")
#: The FMI versions the export writes.
FMI_VERSIONS = ("2", "3")
_INPUT_WORDS = {"state": "x and xref", "error": "e", "position": "x1 and xref1 (e2 .. en estimated)"}
_PER_RULE = ("gamma", "lower", "upper")
_CHECKS = {  # the core's checks of each tunable value (crates/core/src/control/adaptation.rs)
    "b_hat": "v != 0.0", "gamma": "v > 0.0", "radius": "v > 0.0", "threshold": "v > 0.0",
    "sigma": "v >= 0.0", "nu": "v >= 0.0", "width": "v >= 0.0", "lower": None, "upper": None,
}
_DESCRIPTIONS = {
    "b_hat": "estimate of the input gain: E1 = b_hat (last row of P) . e",
    "gamma": "adaptation gain Gamma (eq. 16), one value for every rule",
    "radius": "projection: radius of the ball ||Theta-hat|| <= radius",
    "lower": "box projection: lower bound of Theta-hat",
    "upper": "box projection: upper bound of Theta-hat",
    "sigma": "sigma-modification: leakage",
    "threshold": "switching sigma: ||Theta-hat|| where the leakage starts",
    "nu": "e-modification: leakage per |E1|",
    "width": "dead zone on E1: half-width",
}


@dataclass
class _Block:
    """One variable of the FMU: a scalar, or an array of ``count`` elements (``theta``, ``gamma``).

    FMI 2.0 gives each element a value reference (``first`` .. ``first + count - 1``, named
    ``name[1]`` ..); FMI 3.0 gives the block one (its position) and an array dimension.
    """

    name: str
    count: int
    array: bool
    causality: str
    variability: str
    initial: str | None
    start: list | None
    description: str
    get: str             # C expression of element i (an int) of the instance data d
    set: str | None      # C statement storing v (double) into element i, or None when read-only
    check: str | None = None
    first: int = 0

    def names(self):
        return [f"{self.name}[{i + 1}]" for i in range(self.count)] if self.array else [self.name]


def platform_folder(fmi: str = "2") -> tuple[str, str]:
    """The FMU's binaries folder of this machine, and the shared-library suffix.

    Parameters
    ----------
    fmi : str, default "2"
        The FMI version, "2" or "3" (their folder names differ).

    Returns
    -------
    folder : str
        The platform folder ("linux64" for FMI 2.0, "x86_64-linux" for FMI 3.0).
    suffix : str
        ".so", ".dylib" or ".dll".

    Raises
    ------
    ExportError
        On a system with no FMI binaries folder.
    """
    system, bits = platform.system(), (64 if platform.architecture()[0] == "64bit" else 32)
    suffix = {"Linux": ".so", "Darwin": ".dylib", "Windows": ".dll"}.get(system)
    if suffix is None:
        raise ExportError("platform", f"no FMI binaries folder for {system}: build the FMU's sources/ on a supported platform")
    if str(fmi) == "2":
        return {"Linux": f"linux{bits}", "Darwin": "darwin64", "Windows": f"win{bits}"}[system], suffix
    machine = platform.machine().lower()
    arch = {"amd64": "x86_64", "x86_64": "x86_64", "arm64": "aarch64", "aarch64": "aarch64",
            "i386": "x86", "i686": "x86", "x86": "x86"}.get(machine, machine)
    return f"{arch}-{system.lower()}", suffix


def find_compiler() -> str:
    """The C compiler that builds the FMU's binary.

    Returns
    -------
    str
        ``$CC`` if set, else the first of ``cc``, ``gcc`` and ``clang`` on the PATH.

    Raises
    ------
    ExportError
        When ``$CC`` names no program, or none is found.
    """
    cc = os.environ.get("CC")
    if cc:
        if shutil.which(cc.split()[0]) is None:
            raise ExportError("CC", f"the C compiler {cc!r} named by $CC is not found")
        return cc
    for name in ("cc", "gcc", "clang"):
        if shutil.which(name):
            return name
    raise ExportError("cc", "no C compiler found (set CC or install cc, gcc or clang; on Debian: apt-get install gcc) "
                            "to build the FMU's binary")


def shared_flags(suffix: str) -> list[str]:
    """Compiler flags of a shared library (C99, ``-O2``, hidden symbols but the FMI functions).

    Parameters
    ----------
    suffix : str
        The library's suffix: ".so", ".dylib" or ".dll".

    Returns
    -------
    list of str
        The flags.
    """
    base = ["-std=c99", "-O2"]
    if suffix == ".dylib":
        return base + ["-dynamiclib", "-fvisibility=hidden"]
    if suffix == ".dll":
        return base + ["-shared"]
    return base + ["-shared", "-fPIC", "-fvisibility=hidden"]


def _name_of(obj, name) -> str:
    if name is not None:
        return check_prefix(name)
    ident = re.sub(r"[^A-Za-z0-9_]", "_", getattr(obj, "name", None) or "controller")
    if not re.match(r"[A-Za-z]", ident):
        ident = "fmu_" + ident
    return check_prefix(ident)


def export_fmu(experiment, out_dir, name: str | None = None, *, inputs: str = "state", fmi: str = "2",
               real: str = "double", build: bool = True) -> Path:
    """Write ``<out_dir>/<name>.fmu``, a co-simulation FMU of the experiment's controller.

    Parameters
    ----------
    experiment : Experiment
        A built experiment with an adaptive fuzzy controller; its Ts is the controller period and
        the default communication step, its t_end the default stop time.
    out_dir : path
        Created if missing.
    name : str, optional
        The FMU's model identifier and the C prefix of its sources (a C identifier); default the
        experiment's name with every character that is not a letter, digit or ``_`` made ``_``.
    inputs : {"state", "error"}
        "state": real inputs x1 .. xn (the measured tracked states) and xref1 .. xrefn (the
        reference and its derivatives), e = x - xref computed inside (angles wrapped as in the
        experiment); "error": real inputs e1 .. en, the tracking error as the core's controller
        takes it; "position": real inputs x1 and xref1 only, for a controller with an error
        estimator (it estimates e_2 .. e_n from e1 = x1 - xref1; with "state" or "error" its
        inputs beyond the first are not read either).
    fmi : {"2", "3"}
        The FMI version: 2.0 (the default, the most widely imported) or 3.0.
    real : {"double", "float"}
        The floating type of the controller inside (the FMI interface is double either way); only
        "double" reproduces the core bit for bit.
    build : bool
        Compile the binary for this platform (True), or ship sources only (False).

    Returns
    -------
    Path
        The ``.fmu`` file.

    Raises
    ------
    ExportError
        What `adaptfuzz.export.c.export_c` refuses, an unknown ``inputs`` or ``fmi``, "position"
        for a controller without an estimator, no C compiler, or a compiler error.
    """
    fmi = str(fmi)
    if fmi not in FMI_VERSIONS:
        raise ExportError("fmi", f"FMI version {fmi!r} is not written; supported: {', '.join(FMI_VERSIONS)}")
    if inputs not in INPUTS:
        raise ExportError("inputs", f"must be one of {', '.join(INPUTS)}, got {inputs!r}")
    built = getattr(experiment, "built", None)
    if built is None:
        raise ExportError("experiment", "the FMU export takes an Experiment (its Ts and tracked states), not a bare controller")
    name = _name_of(experiment, name)
    c, ts, _ = controller_of(experiment)
    estimates = getattr(c, "estimator", None) is not None
    if inputs == "position" and not estimates:
        raise ExportError("inputs", "'position' needs a controller that estimates e_2 .. e_n: give the experiment a "
                                    "[controller.estimator] table")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="adaptfuzz-fmu-") as tmp:
        root = Path(tmp)
        src = root / "sources"
        export_c(experiment, src, prefix=name, real=real, tunable=True)
        n, n_rules = int(c.fls.n_inputs), int(c.fls.n_rules)
        kind, settings = c.modification.kind, dict(c.modification.settings)
        blocks = _blocks(name, n, n_rules, ts, inputs, _state_names(built, n), c, kind, settings, fmi, estimates)
        wrapper = f"{name}_fmi{fmi}.c"
        (src / wrapper).write_text(_fmu_source(name, n, inputs, [int(j) for j in built.plant.wrap], blocks, fmi, estimates))
        sources = [f"{name}.c", wrapper]
        token = "{" + str(uuid.uuid5(uuid.NAMESPACE_URL, "adaptfuzz:" + hashlib.sha256(
            b"".join(p.read_bytes() for p in sorted(src.iterdir()))).hexdigest())) + "}"
        t_end = float(built.settings.t_end)
        desc = (f"adaptive fuzzy controller of experiment {experiment.name!r} (Chaoui & Gualous, eq. 14 and 16, "
                f"sampled-data), inputs {_INPUT_WORDS[inputs]}, {real}")
        write = _model_description2 if fmi == "2" else _model_description3
        (root / "modelDescription.xml").write_text(write(name, token, desc, ts, t_end, blocks, sources))
        if fmi == "3":
            (src / "buildDescription.xml").write_text(_build_description3(name, sources))
        if build:
            folder, suffix = platform_folder(fmi)
            bdir = root / "binaries" / folder
            bdir.mkdir(parents=True)
            _compile(src, sources, bdir / f"{name}{suffix}", shared_flags(suffix))
        fmu = out / f"{name}.fmu"
        with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as z:
            for p in sorted(root.rglob("*")):
                if p.is_file():  # fixed time stamps: the same experiment gives the same archive
                    info = zipfile.ZipInfo(p.relative_to(root).as_posix(), date_time=(1980, 1, 1, 0, 0, 0))
                    info.compress_type = zipfile.ZIP_DEFLATED
                    info.external_attr = 0o644 << 16
                    z.writestr(info, p.read_bytes())
    return fmu


def _compile(src: Path, sources, target: Path, flags) -> None:
    cc = find_compiler()
    # run in sources/ with relative names, so that no temporary path ends up in the binary
    cmd = [*cc.split(), *flags, "-I.", *sources, "-o", str(target.resolve()), "-lm"]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, cwd=src)
    except OSError as exc:
        raise ExportError("cc", f"cannot run the C compiler {cc!r}: {exc}") from None
    if r.returncode != 0:
        first = (r.stderr.strip().splitlines() or ["(no message)"])[0]
        raise ExportError("cc", f"the C compiler failed building {target.name}: {first}")


def _state_names(built, n) -> list[str]:
    """Descriptions of the tracked states x1 .. xn: the plant's state names and units."""
    pb = built.plant
    out = []
    for j in range(n):
        i = pb.tracked[j]
        un = pb.state_units[i] if i < len(pb.state_units) else ""
        out.append(f"{pb.state_names[i]} ({un})" if un else pb.state_names[i])
    return out


def _blocks(name, n, n_rules, ts, inputs, state_names, c, kind, settings, fmi, estimates=False) -> list[_Block]:
    ordinal = lambda i: "the reference" if i == 0 else f"derivative {i} of the reference"  # noqa: E731
    rules = f"{name.upper()}_N_RULES"
    b: list[_Block] = [_Block("u", 1, False, "output", "discrete", "calculated", None,
                              "control input u of the last controller period (held between periods)",
                              "d->phase == PHASE_INIT ? pfx_first_u(d) : d->u", None)]
    unread = lambda j: " (not read: the controller estimates it)" if estimates and j > 0 else ""  # noqa: E731
    if inputs in ("state", "position"):
        m = n if inputs == "state" else 1
        for j in range(m):
            b.append(_Block(f"x{j + 1}", 1, False, "input", "continuous", None, [0.0],
                            f"measured tracked state {j + 1}: {state_names[j]}{unread(j)}", f"d->in[{j}]", f"d->in[{j}] = v;"))
        for j in range(m):
            b.append(_Block(f"xref{j + 1}", 1, False, "input", "continuous", None, [0.0],
                            f"reference on x{j + 1}: {ordinal(j)}{unread(j)}", f"d->in[{m + j}]", f"d->in[{m + j}] = v;"))
    else:
        for j in range(n):
            b.append(_Block(f"e{j + 1}", 1, False, "input", "continuous", None, [0.0],
                            f"tracking error e{j + 1} = x{j + 1} - xref{j + 1}{unread(j)}", f"d->in[{j}]", f"d->in[{j}] = v;"))
    b.append(_Block("Ts", 1, False, "parameter", "fixed", "exact", [ts],
                    "controller period (s): one adaptation step every Ts", "d->ts", "d->ts = v;", "v > 0.0"))
    b.append(_Block("b_hat", 1, False, "parameter", "tunable", "exact", [float(c.b_hat)], _DESCRIPTIONS["b_hat"],
                    "(double)d->ctl.b_hat", f"d->ctl.b_hat = ({name}_real)v;", _CHECKS["b_hat"]))
    gamma = np.asarray(c.gamma, dtype=float)
    if np.all(gamma == gamma[0]):
        b.append(_Block("gamma", 1, False, "parameter", "tunable", "exact", [float(gamma[0])], _DESCRIPTIONS["gamma"],
                        "(double)d->ctl.gamma[0]",
                        f"{{\n            int l;\n            for (l = 0; l < {rules}; ++l) {{\n"
                        f"                d->ctl.gamma[l] = ({name}_real)v;\n            }}\n        }}", _CHECKS["gamma"]))
    else:
        b.append(_Block("gamma", n_rules, True, "parameter", "tunable", "exact", gamma.tolist(),
                        "adaptation gain Gamma (eq. 16) of each rule", "(double)d->ctl.gamma[i]",
                        f"d->ctl.gamma[i] = ({name}_real)v;", _CHECKS["gamma"]))
    for m in TUNABLE[kind]:
        per = m in _PER_RULE
        vals = np.asarray(settings[m], dtype=float).ravel().tolist()
        if not np.all(np.isfinite(vals)):
            continue  # an infinite box bound stays as exported (no finite start value to give)
        idx = "[i]" if per else ""
        b.append(_Block(m, n_rules if per else 1, per, "parameter", "tunable", "exact", vals, _DESCRIPTIONS[m],
                        f"(double)d->ctl.{m}{idx}", f"d->ctl.{m}{idx} = ({name}_real)v;", _CHECKS[m]))
    b.append(_Block("theta", n_rules, True, "local", "discrete", "exact", np.asarray(c.theta0, dtype=float).tolist(),
                    "Theta-hat: consequent of each rule (C order of the set indices, input 1 slowest)",
                    "(double)d->ctl.theta[i]", None))
    vr = 0
    for blk in b:
        blk.first = vr
        vr += blk.count if fmi == "2" else 1
    return b


def _num(x) -> str:
    return f"{float(x):.17g}"


def _head(lines, ts, t_end):
    lines += ['  <LogCategories>', '    <Category name="logStatusError" description="errors of the FMI calls"/>',
              '  </LogCategories>',
              f'  <DefaultExperiment startTime="0.0" stopTime="{_num(t_end)}" stepSize="{_num(ts)}"/>',
              '  <ModelVariables>']


def _model_description2(name, token, desc, ts, t_end, blocks, sources) -> str:
    from ..version import __version__ as version  # noqa: PLC0415
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<fmiModelDescription fmiVersion="2.0" modelName={quoteattr(name)} guid="{token}" description={quoteattr(desc)}',
             f'  generationTool="adaptfuzz {version}" variableNamingConvention="structured" numberOfEventIndicators="0">',
             f'  <CoSimulation modelIdentifier="{name}" canHandleVariableCommunicationStepSize="true"'
             ' canGetAndSetFMUstate="true" canSerializeFMUstate="true" canInterpolateInputs="false"'
             ' maxOutputDerivativeOrder="0" providesDirectionalDerivative="false">',
             '    <SourceFiles>', *(f'      <File name="{s}"/>' for s in sources), '    </SourceFiles>',
             '  </CoSimulation>']
    _head(lines, ts, t_end)
    index, input_idx, output_idx = 0, [], []
    for blk in blocks:
        for i, nm in enumerate(blk.names()):
            index += 1
            (input_idx if blk.causality == "input" else output_idx if blk.causality == "output" else []).append(index)
            init = f' initial="{blk.initial}"' if blk.initial else ""
            start = f' start="{_num(blk.start[i])}"' if blk.start is not None else ""
            lines += [f'    <!-- index {index} -->',
                      f'    <ScalarVariable name={quoteattr(nm)} valueReference="{blk.first + i}" causality="{blk.causality}"'
                      f' variability="{blk.variability}"{init} description={quoteattr(blk.description)}>',
                      f'      <Real{start}/>', '    </ScalarVariable>']
    deps = " ".join(map(str, input_idx))
    lines += ['  </ModelVariables>', '  <ModelStructure>', '    <Outputs>',
              *(f'      <Unknown index="{k}" dependencies=""/>' for k in output_idx), '    </Outputs>',
              '    <InitialUnknowns>', *(f'      <Unknown index="{k}" dependencies="{deps}"/>' for k in output_idx),
              '    </InitialUnknowns>', '  </ModelStructure>', '</fmiModelDescription>', '']
    return "\n".join(lines)


def _model_description3(name, token, desc, ts, t_end, blocks, sources) -> str:
    from ..version import __version__ as version  # noqa: PLC0415
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<fmiModelDescription fmiVersion="3.0" modelName={quoteattr(name)} instantiationToken="{token}"',
             f'  description={quoteattr(desc)} generationTool="adaptfuzz {version}" variableNamingConvention="structured">',
             f'  <CoSimulation modelIdentifier="{name}" canHandleVariableCommunicationStepSize="true"'
             ' canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false"'
             ' providesIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>']
    _head(lines, ts, t_end)
    time_vr = len(blocks)
    lines.append(f'    <Float64 name="time" valueReference="{time_vr}" causality="independent" variability="continuous"'
                 ' description="simulation time (s)"/>')
    for blk in blocks:
        init = f' initial="{blk.initial}"' if blk.initial else ""
        start = f' start="{" ".join(_num(v) for v in blk.start)}"' if blk.start is not None else ""
        attrs = (f'name={quoteattr(blk.name)} valueReference="{blk.first}" causality="{blk.causality}"'
                 f' variability="{blk.variability}"{init}{start} description={quoteattr(blk.description)}')
        if blk.array:
            lines += [f'    <Float64 {attrs}>', f'      <Dimension start="{blk.count}"/>', '    </Float64>']
        else:
            lines.append(f'    <Float64 {attrs}/>')
    deps = " ".join(str(blk.first) for blk in blocks if blk.causality == "input")
    outs = [blk.first for blk in blocks if blk.causality == "output"]
    lines += ['  </ModelVariables>', '  <ModelStructure>',
              *(f'    <Output valueReference="{k}" dependencies=""/>' for k in outs),
              *(f'    <InitialUnknown valueReference="{k}" dependencies="{deps}"/>' for k in outs),
              '  </ModelStructure>', '</fmiModelDescription>', '']
    return "\n".join(lines)


def _build_description3(name, sources) -> str:
    return "\n".join(['<?xml version="1.0" encoding="UTF-8"?>', '<fmiBuildDescription fmiVersion="3.0">',
                      f'  <BuildConfiguration modelIdentifier="{name}">', '    <SourceFileSet language="C99">',
                      *(f'      <SourceFile name="{s}"/>' for s in sources), '    </SourceFileSet>',
                      '  </BuildConfiguration>', '</fmiBuildDescription>', ''])


def _fmu_source(name, n, inputs, wrap, blocks, fmi, estimates=False) -> str:
    """The FMI functions around ``<name>.c`` (C99): the shared core, then the version's interface."""
    n_in = {"state": 2 * n, "error": n, "position": 2}[inputs]
    get_cases, set_cases = [], []
    for b, blk in enumerate(blocks):
        get_cases.append(f"    case {b}:\n        *v = {blk.get};\n        return 0;\n")
        if blk.set is None:
            set_cases.append(f"    case {b}:\n        return -2; /* {blk.name}: not settable */\n")
            continue
        fixed = "        if (d->phase > PHASE_INIT) {\n            return -3;\n        }\n" if blk.variability == "fixed" else ""
        check = f"isfinite(v) && {blk.check}" if blk.check else "isfinite(v)"
        set_cases.append(f"    case {b}:\n{fixed}        if (!({check})) {{\n            return -4;\n        }}\n"
                         f"        {blk.set}\n        return 0;\n")
    if inputs == "state":
        wrap_lines = "".join(f"    d_e[{j}] = atan2(sin(d_e[{j}]), cos(d_e[{j}])); /* an angle: wrapped into (-pi, pi] */\n"
                             for j in wrap)
        error_body = (f"    double d_e[{n}];\n    int j;\n    for (j = 0; j < {n}; ++j) {{\n"
                      f"        d_e[j] = d->in[j] - d->in[{n} + j]; /* e = x - xref */\n    }}\n{wrap_lines}"
                      f"    for (j = 0; j < {n}; ++j) {{\n        e[j] = (pfx_real)d_e[j];\n    }}\n")
    elif inputs == "position":
        wrap_line = "    d_e = atan2(sin(d_e), cos(d_e)); /* an angle: wrapped into (-pi, pi] */\n" if 0 in wrap else ""
        error_body = (f"    double d_e = d->in[0] - d->in[1]; /* e1 = x1 - xref1 */\n    int j;\n{wrap_line}"
                      f"    e[0] = (pfx_real)d_e;\n    for (j = 1; j < {n}; ++j) {{\n        e[j] = 0; /* estimated inside the step */\n    }}\n")
    else:
        error_body = f"    int j;\n    for (j = 0; j < {n}; ++j) {{\n        e[j] = (pfx_real)d->in[j];\n    }}\n"
    if estimates and inputs != "position":
        # the step reads e1 only and its first period estimates no derivative: the initialisation
        # mode's u (pfx_output) must see the same
        error_body += f"    for (j = 1; j < {n}; ++j) {{\n        e[j] = 0; /* estimated inside the step */\n    }}\n"
    ints = lambda v: ", ".join(str(int(x)) for x in v)  # noqa: E731
    interface = _FMI2_TEMPLATE.replace("@NO_VARIABLES@", _no_variables2()) if fmi == "2" else \
        _FMI3_TEMPLATE.replace("@NOT_PROVIDED@", _not_provided3())
    return ((_CORE_TEMPLATE + interface)
            .replace("@VERSION@", "2.0" if fmi == "2" else "3.0")
            .replace("@GET_CASES@", "".join(get_cases))
            .replace("@SET_CASES@", "".join(set_cases))
            .replace("@ERROR_NOTE@", "The tracking error handed to the controller, from the inputs (the controller reads e1 only\n"
                     " * and estimates e2 .. en inside its step)." if estimates else
                     "The tracking error the controller sees, from the inputs (the place where an estimator of the\n"
                     " * error's derivatives would enter).")
            .replace("@ERROR_BODY@", error_body)
            .replace("@N_IN@", str(n_in))
            .replace("@N_BLOCKS@", str(len(blocks)))
            .replace("@FIRST@", ints(blk.first for blk in blocks))
            .replace("@COUNT@", ints(blk.count for blk in blocks))
            .replace("@INPUTS@", inputs)
            .replace("@FMI@", fmi)
            .replace("PFX_", name.upper() + "_")
            .replace("pfx", name))


def _no_variables2() -> str:
    """FMI 2.0 Get/Set of the variable types the FMU has none of: OK for an empty list only."""
    out = []
    for kind in ("Integer", "Boolean", "String"):
        for verb, const in (("Get", ""), ("Set", "const ")):
            out.append(f"""PFX_EXPORT fmi2Status fmi2{verb}{kind}(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, {const}fmi2{kind} value[])
{{
    (void)vr;
    (void)value;
    return (c != NULL && nvr == 0) ? fmi2OK : fmi2Error; /* no {kind} variables */
}}

""")
    return "".join(out)


# FMI 3.0 functions this FMU does not provide (no such variables, no events, no clocks, no
# derivatives): (name, parameters after the instance). Each returns fmi3OK for an empty request
# where the standard allows one, else fmi3Error.
_FMI3_TYPES = ("Float32", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64", "Boolean", "String")
_VR = "const fmi3ValueReference valueReferences[], size_t nValueReferences"
_FMI3_ABSENT = [
    *((f"fmi3Get{t}", f"{_VR}, fmi3{t} values[], size_t nValues") for t in _FMI3_TYPES),
    *((f"fmi3Set{t}", f"{_VR}, const fmi3{t} values[], size_t nValues") for t in _FMI3_TYPES),
    ("fmi3GetBinary", f"{_VR}, size_t valueSizes[], fmi3Binary values[], size_t nValues"),
    ("fmi3SetBinary", f"{_VR}, const size_t valueSizes[], const fmi3Binary values[], size_t nValues"),
    ("fmi3GetClock", f"{_VR}, fmi3Clock values[]"),
    ("fmi3SetClock", f"{_VR}, const fmi3Clock values[]"),
    ("fmi3GetIntervalDecimal", f"{_VR}, fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[]"),
    ("fmi3GetIntervalFraction", f"{_VR}, fmi3UInt64 counters[], fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[]"),
    ("fmi3GetShiftDecimal", f"{_VR}, fmi3Float64 shifts[]"),
    ("fmi3GetShiftFraction", f"{_VR}, fmi3UInt64 counters[], fmi3UInt64 resolutions[]"),
    ("fmi3SetIntervalDecimal", f"{_VR}, const fmi3Float64 intervals[]"),
    ("fmi3SetIntervalFraction", f"{_VR}, const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]"),
    ("fmi3SetShiftDecimal", f"{_VR}, const fmi3Float64 shifts[]"),
    ("fmi3SetShiftFraction", f"{_VR}, const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]"),
    ("fmi3GetOutputDerivatives", f"{_VR}, const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues"),
    ("fmi3GetDirectionalDerivative", "const fmi3ValueReference unknowns[], size_t nUnknowns, const fmi3ValueReference knowns[], "
                                     "size_t nKnowns, const fmi3Float64 seed[], size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity"),
    ("fmi3GetAdjointDerivative", "const fmi3ValueReference unknowns[], size_t nUnknowns, const fmi3ValueReference knowns[], "
                                 "size_t nKnowns, const fmi3Float64 seed[], size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity"),
    ("fmi3EnterEventMode", ""),
    ("fmi3EnterConfigurationMode", ""),
    ("fmi3ExitConfigurationMode", ""),
    ("fmi3EvaluateDiscreteStates", ""),
    ("fmi3UpdateDiscreteStates", "fmi3Boolean *discreteStatesNeedUpdate, fmi3Boolean *terminateSimulation, "
                                 "fmi3Boolean *nominalsOfContinuousStatesChanged, fmi3Boolean *valuesOfContinuousStatesChanged, "
                                 "fmi3Boolean *nextEventTimeDefined, fmi3Float64 *nextEventTime"),
    # model exchange and scheduled execution: instantiation refuses them, the functions exist
    ("fmi3EnterContinuousTimeMode", ""),
    ("fmi3CompletedIntegratorStep", "fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *enterEventMode, "
                                    "fmi3Boolean *terminateSimulation"),
    ("fmi3SetTime", "fmi3Float64 time"),
    ("fmi3SetContinuousStates", "const fmi3Float64 continuousStates[], size_t nContinuousStates"),
    ("fmi3GetContinuousStateDerivatives", "fmi3Float64 derivatives[], size_t nContinuousStates"),
    ("fmi3GetEventIndicators", "fmi3Float64 eventIndicators[], size_t nEventIndicators"),
    ("fmi3GetContinuousStates", "fmi3Float64 continuousStates[], size_t nContinuousStates"),
    ("fmi3GetNominalsOfContinuousStates", "fmi3Float64 nominals[], size_t nContinuousStates"),
    ("fmi3GetNumberOfEventIndicators", "size_t *nEventIndicators"),
    ("fmi3GetNumberOfContinuousStates", "size_t *nContinuousStates"),
    ("fmi3ActivateModelPartition", "fmi3ValueReference clockReference, fmi3Float64 activationTime"),
]


def _not_provided3() -> str:
    out = []
    for fname, params in _FMI3_ABSENT:
        names = [re.sub(r"\[\]$", "", p.split()[-1]).lstrip("*") for p in params.split(", ")] if params else []
        voids = "".join(f"    (void){nm};\n" for nm in names)
        empty = "nValueReferences == 0" if "nValueReferences" in names else None
        ret = f"return (instance != NULL && {empty}) ? fmi3OK : fmi3Error;" if empty else "return fmi3Error;"
        if not empty:
            voids += f'    if (instance != NULL) {{\n        pfx_log((pfx_instance *)instance, "{fname}: not provided");\n    }}\n'
        out.append(f"PFX_EXPORT fmi3Status {fname}(fmi3Instance instance{', ' + params if params else ''})\n"
                   f"{{\n{voids}    {ret}\n}}\n\n")
    return "".join(out)


# The part both interfaces share: the instance data (the FMU state), the error from the inputs,
# variable access by block, the sampled-data advance and the state's byte form.
_CORE_TEMPLATE = r"""/* pfx_fmi@FMI@.c: FMI @VERSION@ co-simulation interface of the controller in pfx.c (inputs: @INPUTS@),
 * generated by adaptfuzz. Build: cc -std=c99 -O2 -shared -fPIC pfx.c pfx_fmi@FMI@.c -o pfx.so -lm */
#include "pfx.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define PFX_N_IN @N_IN@
#define PFX_N_BLOCKS @N_BLOCKS@
#define PFX_STATE_MAGIC 0x415a4631u /* "AFZ1": a serialized state of this FMU */

enum { PHASE_INSTANTIATED, PHASE_INIT, PHASE_STEPPING, PHASE_TERMINATED };

/* Everything that makes one instance's behaviour: the FMU state is a copy of this. */
typedef struct {
    pfx_state ctl;            /* Theta-hat and the tunable parameters */
    double in[PFX_N_IN];      /* the inputs as last set */
    double u;                 /* the last controller period's u (held) */
    double ts;                /* controller period */
    double t0;                /* start time: samples at t0 + k Ts */
    double t;                 /* current communication point */
    unsigned long k;          /* samples taken so far */
    int phase;
} pfx_data;

typedef struct {
    unsigned int magic;
    unsigned int size;
    pfx_data d;
} pfx_saved;

/* The variables: block b has count[b] elements (FMI 2.0: element i has the value reference
 * first[b] + i; FMI 3.0: the block has the value reference b). */
static const int pfx_count[PFX_N_BLOCKS] = {@COUNT@};

static void pfx_defaults(pfx_data *d)
{
    memset(d, 0, sizeof *d);
    pfx_init(&d->ctl);
    d->ts = PFX_TS;
    d->phase = PHASE_INSTANTIATED;
}

/* @ERROR_NOTE@ */
static void pfx_error(const pfx_data *d, pfx_real e[PFX_N_INPUTS])
{
@ERROR_BODY@}

/* u in initialisation mode: what the first period will return from the inputs set so far. */
static double pfx_first_u(const pfx_data *d)
{
    pfx_real e[PFX_N_INPUTS];
    pfx_error(d, e);
    return (double)pfx_output(&d->ctl, e);
}

static int pfx_get(const pfx_data *d, int b, int i, double *v)
{
    (void)i;
    switch (b) {
@GET_CASES@    default:
        return -1;
    }
}

/* 0, or -1 unknown variable, -2 not settable, -3 fixed after initialisation, -4 value out of range */
static int pfx_set(pfx_data *d, int b, int i, double v)
{
    (void)i;
    switch (b) {
@SET_CASES@    default:
        return -1;
    }
}

static const char *pfx_set_message(int code)
{
    switch (code) {
    case -2:
        return "the output u and Theta-hat (theta) are not settable";
    case -3:
        return "Ts is fixed after initialisation";
    case -4:
        return "value out of range (Ts, gamma, radius, threshold > 0; b_hat nonzero; sigma, nu, width >= 0; finite)";
    default:
        return "unknown value reference";
    }
}

/* One communication step: a controller period at every sample instant t0 + k Ts in [t, t + h),
 * on the inputs as set before the call (instants within 1e-6 Ts of t + h belong to the next step). */
static void pfx_advance(pfx_data *d, double t, double h)
{
    const double end = t + h - 1e-6 * d->ts;
    while (d->t0 + (double)d->k * d->ts < end) {
        pfx_real e[PFX_N_INPUTS];
        pfx_error(d, e);
        d->u = (double)pfx_step(&d->ctl, e, (pfx_real)d->ts);
        d->k += 1;
    }
    d->t = t + h;
}

static void pfx_pack(const pfx_data *d, unsigned char *out)
{
    pfx_saved saved;
    memset(&saved, 0, sizeof saved);
    saved.magic = PFX_STATE_MAGIC;
    saved.size = (unsigned int)sizeof saved;
    memcpy(&saved.d, d, sizeof saved.d);
    memcpy(out, &saved, sizeof saved);
}

/* 0, or -1 when the bytes are not a state of this FMU */
static int pfx_unpack(const unsigned char *in, size_t size, pfx_data *d)
{
    pfx_saved saved;
    if (size != sizeof saved) {
        return -1;
    }
    memcpy(&saved, in, sizeof saved);
    if (saved.magic != PFX_STATE_MAGIC || saved.size != (unsigned int)sizeof saved) {
        return -1;
    }
    memcpy(d, &saved.d, sizeof *d);
    return 0;
}

#if defined(_WIN32)
#define PFX_EXPORT __declspec(dllexport)
#elif defined(__GNUC__)
#define PFX_EXPORT __attribute__((visibility("default")))
#else
#define PFX_EXPORT
#endif
"""


# The FMI 2.0 functions. The FMI types and prototypes are declared here as the standard defines
# them (fmi2TypesPlatform.h, fmi2FunctionTypes.h, fmi2Functions.h); compiled with
# -DPFX_FMI_HEADERS the file includes the standard's headers instead, so that the compiler checks
# every definition against them.
_FMI2_TEMPLATE = r"""
#ifdef PFX_FMI_HEADERS
#include "fmi2Functions.h"
#else
typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;
#define fmi2True 1
#define fmi2False 0
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated } fmi2StatusKind;
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
typedef void *(*fmi2CallbackAllocateMemory)(size_t, size_t);
typedef void (*fmi2CallbackFreeMemory)(void *);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment, fmi2Status);
typedef struct {
    const fmi2CallbackLogger logger;
    const fmi2CallbackAllocateMemory allocateMemory;
    const fmi2CallbackFreeMemory freeMemory;
    const fmi2StepFinished stepFinished;
    const fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;
#endif

typedef struct {
    pfx_data d;
    fmi2CallbackFunctions cb;
    int logging;
    char instance[64];
} pfx_instance;

static void pfx_log(const pfx_instance *c, const char *message)
{
    if (c->cb.logger != NULL) {
        c->cb.logger(c->cb.componentEnvironment, c->instance, fmi2Error, "logStatusError", "%s", message);
    }
}

static const unsigned int pfx_first[PFX_N_BLOCKS] = {@FIRST@};

/* the block and element of an FMI 2.0 value reference; 0, or -1 when there is none */
static int pfx_find(fmi2ValueReference vr, int *b, int *i)
{
    int k;
    for (k = 0; k < PFX_N_BLOCKS; ++k) {
        if (vr >= pfx_first[k] && vr < pfx_first[k] + (unsigned int)pfx_count[k]) {
            *b = k;
            *i = (int)(vr - pfx_first[k]);
            return 0;
        }
    }
    return -1;
}

PFX_EXPORT const char *fmi2GetTypesPlatform(void)
{
    return "default";
}

PFX_EXPORT const char *fmi2GetVersion(void)
{
    return "2.0";
}

PFX_EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories, const fmi2String categories[])
{
    (void)nCategories;
    (void)categories;
    if (c == NULL) {
        return fmi2Error;
    }
    ((pfx_instance *)c)->logging = loggingOn ? 1 : 0;
    return fmi2OK;
}

PFX_EXPORT fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                                         fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                                         fmi2Boolean visible, fmi2Boolean loggingOn)
{
    pfx_instance *c;
    (void)fmuGUID;
    (void)fmuResourceLocation;
    (void)visible;
    if (functions == NULL || functions->allocateMemory == NULL || functions->freeMemory == NULL || fmuType != fmi2CoSimulation) {
        if (functions != NULL && functions->logger != NULL) {
            functions->logger(functions->componentEnvironment, instanceName, fmi2Error, "logStatusError",
                              "pfx: co-simulation only, with allocateMemory and freeMemory callbacks");
        }
        return NULL;
    }
    c = (pfx_instance *)functions->allocateMemory(1, sizeof(pfx_instance));
    if (c == NULL) {
        return NULL;
    }
    memcpy((void *)&c->cb, functions, sizeof c->cb);
    c->logging = loggingOn ? 1 : 0;
    if (instanceName != NULL) {
        strncpy(c->instance, instanceName, sizeof c->instance - 1);
    }
    c->instance[sizeof c->instance - 1] = '\0';
    pfx_defaults(&c->d);
    return c;
}

PFX_EXPORT void fmi2FreeInstance(fmi2Component c)
{
    if (c != NULL) {
        ((pfx_instance *)c)->cb.freeMemory(c);
    }
}

PFX_EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                                          fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    pfx_instance *x = (pfx_instance *)c;
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    if (x == NULL || x->d.phase != PHASE_INSTANTIATED) {
        return fmi2Error;
    }
    x->d.t0 = startTime;
    x->d.t = startTime;
    return fmi2OK;
}

PFX_EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    pfx_instance *x = (pfx_instance *)c;
    if (x == NULL || x->d.phase != PHASE_INSTANTIATED) {
        return fmi2Error;
    }
    x->d.phase = PHASE_INIT;
    return fmi2OK;
}

PFX_EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    pfx_instance *x = (pfx_instance *)c;
    if (x == NULL || x->d.phase != PHASE_INIT) {
        return fmi2Error;
    }
    x->d.u = pfx_first_u(&x->d);
    x->d.phase = PHASE_STEPPING;
    return fmi2OK;
}

PFX_EXPORT fmi2Status fmi2Terminate(fmi2Component c)
{
    if (c == NULL) {
        return fmi2Error;
    }
    ((pfx_instance *)c)->d.phase = PHASE_TERMINATED;
    return fmi2OK;
}

PFX_EXPORT fmi2Status fmi2Reset(fmi2Component c)
{
    if (c == NULL) {
        return fmi2Error;
    }
    pfx_defaults(&((pfx_instance *)c)->d);
    return fmi2OK;
}

PFX_EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    pfx_instance *x = (pfx_instance *)c;
    size_t k;
    int b, i;
    if (x == NULL || (nvr > 0 && (vr == NULL || value == NULL))) {
        return fmi2Error;
    }
    for (k = 0; k < nvr; ++k) {
        if (pfx_find(vr[k], &b, &i) != 0 || pfx_get(&x->d, b, i, &value[k]) != 0) {
            pfx_log(x, "fmi2GetReal: unknown value reference");
            return fmi2Error;
        }
    }
    return fmi2OK;
}

PFX_EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[])
{
    pfx_instance *x = (pfx_instance *)c;
    size_t k;
    int b, i, code;
    if (x == NULL || (nvr > 0 && (vr == NULL || value == NULL))) {
        return fmi2Error;
    }
    for (k = 0; k < nvr; ++k) {
        code = pfx_find(vr[k], &b, &i) != 0 ? -1 : pfx_set(&x->d, b, i, value[k]);
        if (code != 0) {
            pfx_log(x, pfx_set_message(code));
            return fmi2Error;
        }
    }
    return fmi2OK;
}

@NO_VARIABLES@PFX_EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    pfx_instance *x = (pfx_instance *)c;
    pfx_data *s;
    if (x == NULL || FMUstate == NULL) {
        return fmi2Error;
    }
    s = (pfx_data *)*FMUstate;
    if (s == NULL) {
        s = (pfx_data *)x->cb.allocateMemory(1, sizeof(pfx_data));
        if (s == NULL) {
            pfx_log(x, "fmi2GetFMUstate: out of memory");
            return fmi2Error;
        }
    }
    memcpy(s, &x->d, sizeof *s);
    *FMUstate = s;
    return fmi2OK;
}

PFX_EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    pfx_instance *x = (pfx_instance *)c;
    if (x == NULL || FMUstate == NULL) {
        return fmi2Error;
    }
    memcpy(&x->d, FMUstate, sizeof x->d);
    return fmi2OK;
}

PFX_EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    pfx_instance *x = (pfx_instance *)c;
    if (x == NULL || FMUstate == NULL) {
        return fmi2Error;
    }
    if (*FMUstate != NULL) {
        x->cb.freeMemory(*FMUstate);
        *FMUstate = NULL;
    }
    return fmi2OK;
}

PFX_EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size)
{
    (void)FMUstate;
    if (c == NULL || size == NULL) {
        return fmi2Error;
    }
    *size = sizeof(pfx_saved);
    return fmi2OK;
}

PFX_EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size)
{
    if (c == NULL || FMUstate == NULL || serializedState == NULL || size < sizeof(pfx_saved)) {
        return fmi2Error;
    }
    pfx_pack((const pfx_data *)FMUstate, (unsigned char *)serializedState);
    return fmi2OK;
}

PFX_EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size, fmi2FMUstate *FMUstate)
{
    pfx_instance *x = (pfx_instance *)c;
    pfx_data d, *s;
    if (x == NULL || serializedState == NULL || FMUstate == NULL) {
        return fmi2Error;
    }
    if (pfx_unpack((const unsigned char *)serializedState, size, &d) != 0) {
        pfx_log(x, "fmi2DeSerializeFMUstate: not a state of this FMU");
        return fmi2Error;
    }
    s = (pfx_data *)*FMUstate;
    if (s == NULL) {
        s = (pfx_data *)x->cb.allocateMemory(1, sizeof(pfx_data));
        if (s == NULL) {
            return fmi2Error;
        }
    }
    memcpy(s, &d, sizeof *s);
    *FMUstate = s;
    return fmi2OK;
}

PFX_EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                                   const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                                   const fmi2Real dvKnown[], fmi2Real dvUnknown[])
{
    (void)vUnknown_ref;
    (void)nUnknown;
    (void)vKnown_ref;
    (void)nKnown;
    (void)dvKnown;
    (void)dvUnknown;
    if (c != NULL) {
        pfx_log((pfx_instance *)c, "fmi2GetDirectionalDerivative: not provided");
    }
    return fmi2Error;
}

PFX_EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                                  const fmi2Integer order[], const fmi2Real value[])
{
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    if (c != NULL) {
        pfx_log((pfx_instance *)c, "fmi2SetRealInputDerivatives: inputs are sampled, not interpolated");
    }
    return fmi2Error;
}

PFX_EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                                   const fmi2Integer order[], fmi2Real value[])
{
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    if (c != NULL) {
        pfx_log((pfx_instance *)c, "fmi2GetRealOutputDerivatives: u is piecewise constant");
    }
    return fmi2Error;
}

PFX_EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                                 fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    pfx_instance *x = (pfx_instance *)c;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (x == NULL || x->d.phase != PHASE_STEPPING || !(communicationStepSize >= 0.0)) {
        if (x != NULL) {
            pfx_log(x, "fmi2DoStep: not initialised, or a negative step");
        }
        return fmi2Error;
    }
    pfx_advance(&x->d, currentCommunicationPoint, communicationStepSize);
    return fmi2OK;
}

PFX_EXPORT fmi2Status fmi2CancelStep(fmi2Component c)
{
    (void)c;
    return fmi2Error; /* fmi2DoStep always completes */
}

PFX_EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    if (c == NULL || value == NULL || s != fmi2DoStepStatus) {
        return fmi2Discard;
    }
    *value = fmi2OK;
    return fmi2OK;
}

PFX_EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    if (c == NULL || value == NULL || s != fmi2LastSuccessfulTime) {
        return fmi2Discard;
    }
    *value = ((pfx_instance *)c)->d.t;
    return fmi2OK;
}

PFX_EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    (void)c;
    (void)s;
    (void)value;
    return fmi2Discard;
}

PFX_EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    if (c == NULL || value == NULL || s != fmi2Terminated) {
        return fmi2Discard;
    }
    *value = ((pfx_instance *)c)->d.phase == PHASE_TERMINATED ? fmi2True : fmi2False;
    return fmi2OK;
}

PFX_EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    (void)c;
    (void)s;
    (void)value;
    return fmi2Discard;
}
"""


# The FMI 3.0 functions (co-simulation, no event mode), with the types declared as the standard
# defines them (fmi3PlatformTypes.h, fmi3FunctionTypes.h) unless -DPFX_FMI_HEADERS includes the
# standard's fmi3Functions.h. Memory: FMI 3.0 has no allocation callbacks, so instances and saved
# states come from calloc.
_FMI3_TEMPLATE = r"""
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>

#ifdef PFX_FMI_HEADERS
#include "fmi3Functions.h"
#else
typedef void *fmi3Instance;
typedef void *fmi3InstanceEnvironment;
typedef void *fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef float fmi3Float32;
typedef double fmi3Float64;
typedef int8_t fmi3Int8;
typedef uint8_t fmi3UInt8;
typedef int16_t fmi3Int16;
typedef uint16_t fmi3UInt16;
typedef int32_t fmi3Int32;
typedef uint32_t fmi3UInt32;
typedef int64_t fmi3Int64;
typedef uint64_t fmi3UInt64;
typedef bool fmi3Boolean;
typedef char fmi3Char;
typedef const fmi3Char *fmi3String;
typedef uint8_t fmi3Byte;
typedef const fmi3Byte *fmi3Binary;
typedef bool fmi3Clock;
typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef enum { fmi3Independent, fmi3Constant, fmi3Fixed, fmi3Tunable, fmi3Discrete, fmi3Dependent } fmi3DependencyKind;
typedef enum { fmi3IntervalNotYetKnown, fmi3IntervalUnchanged, fmi3IntervalChanged } fmi3IntervalQualifier;
typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String);
typedef void (*fmi3IntermediateUpdateCallback)(fmi3InstanceEnvironment, fmi3Float64, fmi3Boolean, fmi3Boolean, fmi3Boolean,
                                               fmi3Boolean, fmi3Boolean *, fmi3Float64 *);
typedef void (*fmi3ClockUpdateCallback)(fmi3InstanceEnvironment);
typedef void (*fmi3LockPreemptionCallback)(void);
typedef void (*fmi3UnlockPreemptionCallback)(void);
#endif

typedef struct {
    pfx_data d;
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback log;
    int logging;
} pfx_instance;

static void pfx_log(const pfx_instance *c, const char *message)
{
    if (c->log != NULL) {
        c->log(c->env, fmi3Error, "logStatusError", message);
    }
}

PFX_EXPORT const char *fmi3GetVersion(void)
{
    return "3.0";
}

PFX_EXPORT fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories, const fmi3String categories[])
{
    (void)nCategories;
    (void)categories;
    if (instance == NULL) {
        return fmi3Error;
    }
    ((pfx_instance *)instance)->logging = loggingOn ? 1 : 0;
    return fmi3OK;
}

PFX_EXPORT fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
                                                     fmi3Boolean visible, fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
                                                     fmi3LogMessageCallback logMessage)
{
    (void)instanceName;
    (void)instantiationToken;
    (void)resourcePath;
    (void)visible;
    (void)loggingOn;
    if (logMessage != NULL) {
        logMessage(instanceEnvironment, fmi3Error, "logStatusError", "pfx: co-simulation only");
    }
    return NULL;
}

PFX_EXPORT fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
                                                    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
                                                    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
                                                    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
                                                    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate)
{
    pfx_instance *c;
    (void)instanceName;
    (void)instantiationToken;
    (void)resourcePath;
    (void)visible;
    (void)earlyReturnAllowed;
    (void)requiredIntermediateVariables;
    (void)nRequiredIntermediateVariables;
    (void)intermediateUpdate;
    if (eventModeUsed) {
        if (logMessage != NULL) {
            logMessage(instanceEnvironment, fmi3Error, "logStatusError", "pfx: no event mode (hasEventMode is false)");
        }
        return NULL;
    }
    c = (pfx_instance *)calloc(1, sizeof(pfx_instance));
    if (c == NULL) {
        return NULL;
    }
    c->env = instanceEnvironment;
    c->log = logMessage;
    c->logging = loggingOn ? 1 : 0;
    pfx_defaults(&c->d);
    return c;
}

PFX_EXPORT fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
                                                          fmi3Boolean visible, fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
                                                          fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
                                                          fmi3LockPreemptionCallback lockPreemption, fmi3UnlockPreemptionCallback unlockPreemption)
{
    (void)instanceName;
    (void)instantiationToken;
    (void)resourcePath;
    (void)visible;
    (void)loggingOn;
    (void)clockUpdate;
    (void)lockPreemption;
    (void)unlockPreemption;
    if (logMessage != NULL) {
        logMessage(instanceEnvironment, fmi3Error, "logStatusError", "pfx: co-simulation only");
    }
    return NULL;
}

PFX_EXPORT void fmi3FreeInstance(fmi3Instance instance)
{
    free(instance);
}

PFX_EXPORT fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                                  fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    pfx_instance *x = (pfx_instance *)instance;
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    if (x == NULL || x->d.phase != PHASE_INSTANTIATED) {
        return fmi3Error;
    }
    x->d.t0 = startTime;
    x->d.t = startTime;
    x->d.phase = PHASE_INIT;
    return fmi3OK;
}

PFX_EXPORT fmi3Status fmi3ExitInitializationMode(fmi3Instance instance)
{
    pfx_instance *x = (pfx_instance *)instance;
    if (x == NULL || x->d.phase != PHASE_INIT) {
        return fmi3Error;
    }
    x->d.u = pfx_first_u(&x->d);
    x->d.phase = PHASE_STEPPING;
    return fmi3OK;
}

PFX_EXPORT fmi3Status fmi3EnterStepMode(fmi3Instance instance)
{
    return instance != NULL ? fmi3OK : fmi3Error; /* after initialisation the FMU is in step mode */
}

PFX_EXPORT fmi3Status fmi3Terminate(fmi3Instance instance)
{
    if (instance == NULL) {
        return fmi3Error;
    }
    ((pfx_instance *)instance)->d.phase = PHASE_TERMINATED;
    return fmi3OK;
}

PFX_EXPORT fmi3Status fmi3Reset(fmi3Instance instance)
{
    if (instance == NULL) {
        return fmi3Error;
    }
    pfx_defaults(&((pfx_instance *)instance)->d);
    return fmi3OK;
}

PFX_EXPORT fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                                     fmi3Float64 values[], size_t nValues)
{
    pfx_instance *x = (pfx_instance *)instance;
    size_t k, pos = 0;
    int i;
    if (x == NULL) {
        return fmi3Error;
    }
    for (k = 0; k < nValueReferences; ++k) {
        const fmi3ValueReference vr = valueReferences[k];
        if (vr == (fmi3ValueReference)PFX_N_BLOCKS && pos < nValues) { /* time */
            values[pos++] = x->d.t;
            continue;
        }
        if (vr >= (fmi3ValueReference)PFX_N_BLOCKS || pos + (size_t)pfx_count[vr] > nValues) {
            pfx_log(x, "fmi3GetFloat64: unknown value reference, or too few values");
            return fmi3Error;
        }
        for (i = 0; i < pfx_count[vr]; ++i) {
            (void)pfx_get(&x->d, (int)vr, i, &values[pos++]);
        }
    }
    return pos == nValues ? fmi3OK : fmi3Error;
}

PFX_EXPORT fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                                     const fmi3Float64 values[], size_t nValues)
{
    pfx_instance *x = (pfx_instance *)instance;
    size_t k, pos = 0;
    int i, code;
    if (x == NULL) {
        return fmi3Error;
    }
    for (k = 0; k < nValueReferences; ++k) {
        const fmi3ValueReference vr = valueReferences[k];
        if (vr >= (fmi3ValueReference)PFX_N_BLOCKS || pos + (size_t)pfx_count[vr] > nValues) {
            pfx_log(x, "fmi3SetFloat64: unknown value reference, or too few values");
            return fmi3Error;
        }
        for (i = 0; i < pfx_count[vr]; ++i) {
            code = pfx_set(&x->d, (int)vr, i, values[pos++]);
            if (code != 0) {
                pfx_log(x, pfx_set_message(code));
                return fmi3Error;
            }
        }
    }
    return pos == nValues ? fmi3OK : fmi3Error;
}

PFX_EXPORT fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference valueReference, size_t *nDependencies)
{
    (void)valueReference;
    if (instance == NULL || nDependencies == NULL) {
        return fmi3Error;
    }
    *nDependencies = 0; /* u depends on no input at the same instant (sampled at the step's start) */
    return fmi3OK;
}

PFX_EXPORT fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent, size_t elementIndicesOfDependent[],
                                                  fmi3ValueReference independents[], size_t elementIndicesOfIndependents[],
                                                  fmi3DependencyKind dependencyKinds[], size_t nDependencies)
{
    (void)dependent;
    (void)elementIndicesOfDependent;
    (void)independents;
    (void)elementIndicesOfIndependents;
    (void)dependencyKinds;
    return (instance != NULL && nDependencies == 0) ? fmi3OK : fmi3Error;
}

PFX_EXPORT fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    pfx_instance *x = (pfx_instance *)instance;
    pfx_data *s;
    if (x == NULL || FMUState == NULL) {
        return fmi3Error;
    }
    s = (pfx_data *)*FMUState;
    if (s == NULL) {
        s = (pfx_data *)calloc(1, sizeof(pfx_data));
        if (s == NULL) {
            pfx_log(x, "fmi3GetFMUState: out of memory");
            return fmi3Error;
        }
    }
    memcpy(s, &x->d, sizeof *s);
    *FMUState = s;
    return fmi3OK;
}

PFX_EXPORT fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState)
{
    pfx_instance *x = (pfx_instance *)instance;
    if (x == NULL || FMUState == NULL) {
        return fmi3Error;
    }
    memcpy(&x->d, FMUState, sizeof x->d);
    return fmi3OK;
}

PFX_EXPORT fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    if (instance == NULL || FMUState == NULL) {
        return fmi3Error;
    }
    free(*FMUState);
    *FMUState = NULL;
    return fmi3OK;
}

PFX_EXPORT fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size)
{
    (void)FMUState;
    if (instance == NULL || size == NULL) {
        return fmi3Error;
    }
    *size = sizeof(pfx_saved);
    return fmi3OK;
}

PFX_EXPORT fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[], size_t size)
{
    if (instance == NULL || FMUState == NULL || serializedState == NULL || size < sizeof(pfx_saved)) {
        return fmi3Error;
    }
    pfx_pack((const pfx_data *)FMUState, serializedState);
    return fmi3OK;
}

PFX_EXPORT fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size, fmi3FMUState *FMUState)
{
    pfx_instance *x = (pfx_instance *)instance;
    pfx_data d, *s;
    if (x == NULL || serializedState == NULL || FMUState == NULL) {
        return fmi3Error;
    }
    if (pfx_unpack(serializedState, size, &d) != 0) {
        pfx_log(x, "fmi3DeserializeFMUState: not a state of this FMU");
        return fmi3Error;
    }
    s = (pfx_data *)*FMUState;
    if (s == NULL) {
        s = (pfx_data *)calloc(1, sizeof(pfx_data));
        if (s == NULL) {
            return fmi3Error;
        }
    }
    memcpy(s, &d, sizeof *s);
    *FMUState = s;
    return fmi3OK;
}

PFX_EXPORT fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,
                                 fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *eventHandlingNeeded,
                                 fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    pfx_instance *x = (pfx_instance *)instance;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (x == NULL || x->d.phase != PHASE_STEPPING || !(communicationStepSize >= 0.0)) {
        if (x != NULL) {
            pfx_log(x, "fmi3DoStep: not initialised, or a negative step");
        }
        return fmi3Error;
    }
    pfx_advance(&x->d, currentCommunicationPoint, communicationStepSize);
    if (eventHandlingNeeded != NULL) {
        *eventHandlingNeeded = false;
    }
    if (terminateSimulation != NULL) {
        *terminateSimulation = false;
    }
    if (earlyReturn != NULL) {
        *earlyReturn = false;
    }
    if (lastSuccessfulTime != NULL) {
        *lastSuccessfulTime = x->d.t;
    }
    return fmi3OK;
}

@NOT_PROVIDED@"""
