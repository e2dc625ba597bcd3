"""Test data: an FMI 2.0 FMU of the paper's pendulum (eq. 24 with the Stribeck hinge friction of eq. 25).

``build_pendulum_fmu(out_dir)`` writes ``<out_dir>/<name>.fmu`` with a ``modelDescription.xml``, the C
source and the binary for this platform compiled with the system C compiler against the FMI headers
that fmpy ships. One binary offers both interfaces the description declares:

- model exchange: continuous states ``phi`` (rad) and ``omega`` (rad/s), their derivatives
  ``der(phi)`` and ``der(omega)``, inputs ``F`` (the cart force, N) and ``d`` (an angular
  acceleration added to omega', rad/s^2), the parameters mc, mp, l, g, fc, fv, fs, vs;
- co-simulation: ``fmi2DoStep`` integrates the same right-hand side over the communication step with
  ``substeps`` fixed RK4 steps on the held inputs (the core loop's RK4, stage for stage).

The right-hand side is written in the core's order of operations (crates/core/src/plant/pendulum.rs
and friction.rs), so that x' agrees with the native pendulum's to the last bit or so. The FMU is
test data for the FMU plant (adaptfuzz.interop.fmu); it is not shipped with the package.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import fmpy

from adaptfuzz.export.fmu import platform_folder, shared_flags

#: The paper experiment's pendulum (Table 2) and hinge friction (eq. 25), as in experiments/paper.toml.
PAPER = {"mc": 1.0, "mp": 0.1, "l": 0.5, "g": 9.8, "fc": 0.01, "fv": 0.005, "fs": 0.005, "vs": 0.1}
_UNITS = {"mc": "kg", "mp": "kg", "l": "m", "g": "m/s2", "fc": "N.m", "fv": "N.m.s/rad", "fs": "N.m", "vs": "rad/s"}
_DESCRIPTIONS = {"mc": "cart mass", "mp": "pole mass", "l": "pole half-length", "g": "gravity",
                 "fc": "hinge friction: Coulomb level", "fv": "hinge friction: viscous coefficient",
                 "fs": "hinge friction: static excess at breakaway", "vs": "hinge friction: Stribeck velocity"}
GUID = "{8c4e810f-3df3-4a00-8276-176fa3c9ca02}"

_C = r"""/* FMI 2.0 model exchange and co-simulation of the inverted pendulum, eq. (24), with Stribeck
 * hinge friction, eq. (25). Real value references: 0 phi, 1 omega, 2 der(phi), 3 der(omega), 4 F,
 * 5 d, 6.. the parameters; Integer 0: substeps (RK4 steps per co-simulation step). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

enum { PHI, OMEGA, DPHI, DOMEGA, F_IN, D_IN, MC, MP, L, G, FC, FV, FS, VS, NV };
#define NX 2
#define NZ @NZ@

typedef struct {
    double v[NV];
    int substeps;
    double time;
    fmi2CallbackFunctions cb;
} model;

static const double start[NV] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, @PARAMS@};

/* x' = f(x, u, d) in the order of operations of the core's Pendulum::derivative */
static void rhs(const double *p, const double *x, double u, double d, double *dx)
{
    double x1 = x[0], x2 = x[1];
    double inv_m = 1.0 / (p[MC] + p[MP]);
    double mpl = p[MP] * p[L];
    double a = mpl * inv_m, inv_mpl = 1.0 / mpl, l43 = 4.0 / 3.0 * p[L];
    double s = sin(x1), c = cos(x1);
    double sg = x2 > 0.0 ? 1.0 : (x2 < 0.0 ? -1.0 : 0.0);
    double r = x2 * (1.0 / p[VS]);
    double tau = p[FC] * sg + p[FV] * x2 + p[FS] * sg * exp(-(r * r));
    double num = p[G] * s - a * x2 * x2 * c * s - tau * inv_mpl + c * inv_m * u;
    dx[0] = x2;
    dx[1] = num / (l43 - a * c * c) + d;
}

static void update(model *m)
{
    double dx[NX];
    rhs(m->v, &m->v[PHI], m->v[F_IN], m->v[D_IN], dx);
    m->v[DPHI] = dx[0];
    m->v[DOMEGA] = dx[1];
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[])
{
    (void)c; (void)on; (void)n; (void)cat;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible, fmi2Boolean logging)
{
    model *m;
    (void)name; (void)type; (void)resources; (void)visible; (void)logging;
    if (guid == NULL || strcmp(guid, "@GUID@") != 0) {
        return NULL;
    }
    m = (model *)calloc(1, sizeof(model));
    if (m == NULL) {
        return NULL;
    }
    memcpy(m->v, start, sizeof(start));
    m->substeps = 1;
    if (functions != NULL) {
        m->cb = *functions;
    }
    update(m);
    return m;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDefined, fmi2Real tol, fmi2Real t0, fmi2Boolean stopDefined, fmi2Real stop)
{
    (void)tolDefined; (void)tol; (void)stopDefined; (void)stop;
    ((model *)c)->time = t0;
    return fmi2OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { update((model *)c); return fmi2OK; }
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c)
{
    model *m = (model *)c;
    memcpy(m->v, start, sizeof(start));
    m->substeps = 1;
    update(m);
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[])
{
    model *m = (model *)c;
    size_t i;
    update(m);
    for (i = 0; i < n; ++i) {
        if (vr[i] >= NV) {
            return fmi2Error;
        }
        value[i] = m->v[vr[i]];
    }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[])
{
    model *m = (model *)c;
    size_t i;
    for (i = 0; i < n; ++i) {
        if (vr[i] >= NV || vr[i] == DPHI || vr[i] == DOMEGA) {
            return fmi2Error;
        }
        m->v[vr[i]] = value[i];
    }
    return fmi2OK;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer value[])
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (vr[i] != 0) {
            return fmi2Error;
        }
        value[i] = ((model *)c)->substeps;
    }
    return fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer value[])
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (vr[i] != 0 || value[i] < 1) {
            return fmi2Error;
        }
        ((model *)c)->substeps = value[i];
    }
    return fmi2OK;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean value[])
{
    (void)c; (void)vr; (void)value;
    return n == 0 ? fmi2OK : fmi2Error;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean value[])
{
    (void)c; (void)vr; (void)value;
    return n == 0 ? fmi2OK : fmi2Error;
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String value[])
{
    (void)c; (void)vr; (void)value;
    return n == 0 ? fmi2OK : fmi2Error;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String value[])
{
    (void)c; (void)vr; (void)value;
    return n == 0 ? fmi2OK : fmi2Error;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)c; (void)s; return fmi2Error; }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { (void)c; (void)s; return fmi2Error; }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)c; (void)s; return fmi2Error; }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) { (void)c; (void)s; (void)n; return fmi2Error; }
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) { (void)c; (void)s; (void)b; (void)n; return fmi2Error; }
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) { (void)c; (void)b; (void)n; (void)s; return fmi2Error; }
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu, const fmi2ValueReference z[], size_t nz,
                                        const fmi2Real dv[], fmi2Real dz[])
{
    (void)c; (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz;
    return fmi2Error;
}

/* model exchange */
fmi2Status fmi2EnterEventMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info)
{
    (void)c;
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = fmi2False;
    info->nextEventTimeDefined = fmi2False;
    info->nextEventTime = 0.0;
    return fmi2OK;
}
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noPrior, fmi2Boolean *enterEvent, fmi2Boolean *terminate)
{
    (void)c; (void)noPrior;
    *enterEvent = fmi2False;
    *terminate = fmi2False;
    return fmi2OK;
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) { ((model *)c)->time = t; return fmi2OK; }
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx)
{
    model *m = (model *)c;
    if (nx != NX) {
        return fmi2Error;
    }
    m->v[PHI] = x[0];
    m->v[OMEGA] = x[1];
    return fmi2OK;
}
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t nx)
{
    model *m = (model *)c;
    if (nx != NX) {
        return fmi2Error;
    }
    rhs(m->v, &m->v[PHI], m->v[F_IN], m->v[D_IN], dx);
    return fmi2OK;
}
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t nz)
{
    /* with NZ = 1: the hinge velocity, whose sign switches the Coulomb friction */
    if (nz != NZ) {
        return fmi2Error;
    }
    if (nz > 0) {
        z[0] = ((model *)c)->v[OMEGA];
    }
    return fmi2OK;
}
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx)
{
    model *m = (model *)c;
    if (nx != NX) {
        return fmi2Error;
    }
    x[0] = m->v[PHI];
    x[1] = m->v[OMEGA];
    return fmi2OK;
}
fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x[], size_t nx)
{
    (void)c;
    if (nx != NX) {
        return fmi2Error;
    }
    x[0] = 1.0;
    x[1] = 1.0;
    return fmi2OK;
}

/* co-simulation: `substeps` RK4 steps over [t, t + h] with F and d held, as the core loop integrates */
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer order[], const fmi2Real v[])
{
    (void)c; (void)vr; (void)n; (void)order; (void)v;
    return fmi2Error;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer order[], fmi2Real v[])
{
    (void)c; (void)vr; (void)n; (void)order; (void)v;
    return fmi2Error;
}
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noPrior)
{
    model *m = (model *)c;
    double *x = &m->v[PHI], u = m->v[F_IN], d = m->v[D_IN];
    double k1[NX], k2[NX], k3[NX], k4[NX], zs[NX];
    double hs = h / m->substeps;
    int s, i;
    (void)noPrior;
    for (s = 0; s < m->substeps; ++s) {
        rhs(m->v, x, u, d, k1);
        for (i = 0; i < NX; ++i) zs[i] = x[i] + 0.5 * hs * k1[i];
        rhs(m->v, zs, u, d, k2);
        for (i = 0; i < NX; ++i) zs[i] = x[i] + 0.5 * hs * k2[i];
        rhs(m->v, zs, u, d, k3);
        for (i = 0; i < NX; ++i) zs[i] = x[i] + hs * k3[i];
        rhs(m->v, zs, u, d, k4);
        for (i = 0; i < NX; ++i) x[i] += hs / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
    m->time = t + h;
    update(m);
    return fmi2OK;
}
fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind k, fmi2Status *v) { (void)c; (void)k; (void)v; return fmi2Discard; }
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real *v)
{
    if (k != fmi2LastSuccessfulTime) {
        return fmi2Discard;
    }
    *v = ((model *)c)->time;
    return fmi2OK;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind k, fmi2Integer *v) { (void)c; (void)k; (void)v; return fmi2Discard; }
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v) { (void)c; (void)k; (void)v; return fmi2Discard; }
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind k, fmi2String *v) { (void)c; (void)k; (void)v; return fmi2Discard; }
"""


def _num(x: float) -> str:
    return f"{float(x):.17g}"


def model_description(name: str, params: dict, interfaces, event_indicators: int) -> str:
    """The modelDescription.xml of the pendulum FMU."""
    heads = {"model-exchange": f'  <ModelExchange modelIdentifier="{name}"/>',
             "co-simulation": f'  <CoSimulation modelIdentifier="{name}" canHandleVariableCommunicationStepSize="true"/>'}
    units = ["rad", "rad/s", "rad/s2", "N", *sorted(set(_UNITS.values()))]
    rows = [  # name, vr, causality, variability, initial, unit, start, description, derivative-of index
        ("phi", 0, "output", "continuous", "exact", "rad", 0.0, "pole angle from upright", None),
        ("omega", 1, "output", "continuous", "exact", "rad/s", 0.0, "angular velocity", None),
        ("der(phi)", 2, "local", "continuous", "calculated", "rad/s", None, "", 1),
        ("der(omega)", 3, "local", "continuous", "calculated", "rad/s2", None, "", 2),
        ("F", 4, "input", "continuous", None, "N", 0.0, "force on the cart", None),
        ("d", 5, "input", "continuous", None, "rad/s2", 0.0, "angular acceleration disturbance", None),
    ] + [(k, 6 + i, "parameter", "fixed", "exact", _UNITS[k], params[k], _DESCRIPTIONS[k], None)
         for i, k in enumerate(PAPER)]
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<fmiModelDescription fmiVersion="2.0" modelName="{name}" guid="{GUID}" generationTool="adaptfuzz tests"',
             f'  variableNamingConvention="structured" numberOfEventIndicators="{event_indicators}">',
             *(heads[i] for i in interfaces),
             '  <UnitDefinitions>', *(f'    <Unit name="{u}"/>' for u in dict.fromkeys(units)), '  </UnitDefinitions>',
             '  <DefaultExperiment startTime="0.0" stopTime="20.0" stepSize="0.001"/>', '  <ModelVariables>']
    for nm, vr, caus, var, init, unit, st, desc, der in rows:
        attrs = f'name="{nm}" valueReference="{vr}" causality="{caus}" variability="{var}"'
        attrs += f' initial="{init}"' if init else ""
        attrs += f' description="{desc}"' if desc else ""
        real = f'unit="{unit}"' + (f' start="{_num(st)}"' if st is not None else "") + (f' derivative="{der}"' if der else "")
        lines += [f'    <ScalarVariable {attrs}>', f'      <Real {real}/>', '    </ScalarVariable>']
    lines += ['    <ScalarVariable name="substeps" valueReference="0" causality="parameter" variability="fixed" initial="exact"'
              ' description="co-simulation: RK4 steps per communication step">', '      <Integer start="1"/>',
              '    </ScalarVariable>', '  </ModelVariables>', '  <ModelStructure>',
              '    <Outputs>', '      <Unknown index="1" dependencies=""/>', '      <Unknown index="2" dependencies=""/>',
              '    </Outputs>', '    <Derivatives>', '      <Unknown index="3" dependencies="2"/>',
              '      <Unknown index="4" dependencies="1 2 5 6"/>', '    </Derivatives>', '    <InitialUnknowns>',
              '      <Unknown index="3" dependencies="2"/>', '      <Unknown index="4" dependencies="1 2 5 6"/>',
              '    </InitialUnknowns>', '  </ModelStructure>', '</fmiModelDescription>', '']
    return "\n".join(lines)


def build_pendulum_fmu(out_dir, *, name: str = "pendulum", interfaces=("model-exchange", "co-simulation"),
                       params: dict | None = None, event_indicators: int = 0) -> Path:
    """Write ``<out_dir>/<name>.fmu``: the pendulum with the given interfaces and parameter start values
    (default the paper's); ``event_indicators = 1`` declares the hinge velocity as an event indicator."""
    params = {**PAPER, **(params or {})}
    out = Path(out_dir)
    root = out / f"{name}.unzipped"
    if root.exists():
        shutil.rmtree(root)
    src = root / "sources"
    src.mkdir(parents=True)
    c = (_C.replace("@PARAMS@", ", ".join(_num(params[k]) for k in PAPER)).replace("@GUID@", GUID)
         .replace("@NZ@", str(event_indicators)))
    (src / f"{name}.c").write_text(c)
    (root / "modelDescription.xml").write_text(model_description(name, params, interfaces, event_indicators))
    folder, suffix = platform_folder("2")
    bdir = root / "binaries" / folder
    bdir.mkdir(parents=True)
    cc = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
    headers = Path(fmpy.__file__).parent / "c-code"
    cmd = [*cc.split(), *shared_flags(suffix), "-Wall", "-Werror", f"-I{headers}", f"{name}.c",
           "-o", str((bdir / f"{name}{suffix}").resolve()), "-lm"]
    subprocess.run(cmd, check=True, cwd=src, capture_output=True, text=True)
    fmu = out / f"{name}.fmu"
    with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as z:
        for p in sorted(root.rglob("*")):
            if p.is_file():
                z.write(p, p.relative_to(root).as_posix())
    shutil.rmtree(root)
    return fmu
