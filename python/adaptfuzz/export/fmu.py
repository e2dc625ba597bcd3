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
from pathlib import Path

from ..errors import ExportError
from .c import check_prefix, controller_of, export_c
from .fmu_variables import state_names, variables
from .fmu_xml import build_description3, model_description2, model_description3
from .render import render

__all__ = ["export_fmu", "INPUTS", "FMI_VERSIONS", "platform_folder", "find_compiler", "shared_flags"]

#: What the FMU's real inputs are: the measured tracked states and the reference on them, the errors, or
#: the measured position and the reference on it alone (a controller that estimates e_2 .. e_n).
INPUTS = ("state", "error", "position")
#: The FMI versions the export writes.
FMI_VERSIONS = ("2", "3")
_INPUT_WORDS = {"state": "x and xref", "error": "e", "position": "x1 and xref1 (e2 .. en estimated)"}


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
        n = int(c.fls.n_inputs)
        blocks = variables(n, ts, inputs, state_names(built, n), c, fmi, estimates)
        wrapper = f"{name}_fmi{fmi}.c"
        (src / wrapper).write_text(_fmu_source(name, n, inputs, [int(j) for j in built.plant.wrap], blocks, fmi, estimates))
        sources = [f"{name}.c", wrapper]
        token = "{" + str(uuid.uuid5(uuid.NAMESPACE_URL, "adaptfuzz:" + hashlib.sha256(
            b"".join(p.read_bytes() for p in sorted(src.iterdir()))).hexdigest())) + "}"
        t_end = float(built.settings.t_end)
        desc = (f"adaptive fuzzy controller of experiment {experiment.name!r} (Chaoui & Gualous, eq. 14 and 16, "
                f"sampled-data), inputs {_INPUT_WORDS[inputs]}, {real}")
        write = model_description2 if fmi == "2" else model_description3
        (root / "modelDescription.xml").write_text(write(name, token, desc, ts, t_end, blocks, sources))
        if fmi == "3":
            (src / "buildDescription.xml").write_text(build_description3(name, sources))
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


def _fmu_source(name, n, inputs, wrap, blocks, fmi, estimates=False) -> str:
    """The FMI functions around ``<name>.c`` (C99): templates/fmi/fmi2.c or fmi3.c."""
    return render(f"fmi/fmi{fmi}.c", pfx=name, PFX=name.upper(), fmi=fmi, version="2.0" if fmi == "2" else "3.0",
                  inputs=inputs, n=n, n_in={"state": 2 * n, "error": n, "position": 2}[inputs], wrap=list(wrap),
                  estimates=estimates, blocks=blocks, counts=[b.count for b in blocks], firsts=[b.first for b in blocks])
