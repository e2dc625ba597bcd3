"""Embedded C export of the adaptive fuzzy controller (docs/export.md).

``export_c(experiment_or_controller, out_dir, prefix="afz")`` writes ``<prefix>.h`` and
``<prefix>.c``: C99, no allocation, no globals but ``static const`` tables, a state struct the caller
owns (Theta-hat), and three functions that reproduce the core's sampled-data step
(crates/core/src/control/adaptive_fuzzy.rs ``step``) operation for operation, so that a C compiler
without floating-point contraction (the default of ``-std=c99``) gives the core's numbers bit for bit.

Every number comes from the core objects' getters (``controller.fls.partitions[i].breakpoints``,
``controller.p``, ``b_hat``, ``gamma``, ``theta0``, ``modification``); this module only prints them.
"""

from __future__ import annotations

import keyword
import math
import re
from pathlib import Path

import numpy as np

__all__ = ["export_c", "ExportError", "TNORMS", "MODIFICATIONS", "TUNABLE", "check_prefix", "controller_of", "estimator_of"]

# C expressions of the t-norms of crates/core/src/fuzzy/norm.rs, in a and b (the same operations).
_TNORM_C = {
    "minimum": "a < b ? a : b",
    "bounded_difference": "(a + b - ONE) > ZERO ? (a + b - ONE) : ZERO",
    "drastic_product": "((a > b ? a : b) == ONE) ? (a < b ? a : b) : ZERO",
    "einstein_product": "(a * b) / (TWO - (a + b - a * b))",
    "hamacher_product": "(a + b == ZERO) ? ZERO : (a * b) / (a + b - a * b)",
    "nilpotent_minimum": "(a + b > ONE) ? (a < b ? a : b) : ZERO",
}
#: The t-norms the export supports (every t-norm of ``GridFls``).
TNORMS = ("product", *_TNORM_C)
#: The modifications of the adaptation law the export supports (the filtered dead zone, tau_f > 0, is refused).
MODIFICATIONS = ("none", "projection", "box", "sigma", "switching-sigma", "e-modification", "dead-zone")
#: Settings of each modification that ``tunable=True`` moves into the state struct (``lower`` and ``upper``
#: hold one value per rule, the others one value).
TUNABLE = {"none": (), "projection": ("radius",), "box": ("lower", "upper"), "sigma": ("sigma",),
           "switching-sigma": ("sigma", "threshold"), "e-modification": ("nu",), "dead-zone": ("width",)}

_C_KEYWORDS = set("""auto break case char const continue default do double else enum extern float for goto if inline int
long register restrict return short signed sizeof static struct switch typedef union unsigned void volatile while _Bool
_Complex _Imaginary""".split())


from ..errors import ExportError


def check_prefix(prefix) -> str:
    """Check the name prefix of the generated C.

    Parameters
    ----------
    prefix : str
        The prefix of every generated name.

    Returns
    -------
    str
        ``prefix``, when it is a C identifier that is neither a keyword nor reserved.

    Raises
    ------
    ExportError
        Otherwise.
    """
    if not isinstance(prefix, str) or not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", prefix):
        raise ExportError("prefix", f"{prefix!r} is not a C identifier (letters, digits and _, not starting with a digit)")
    if prefix in _C_KEYWORDS or prefix.startswith("__") or re.match(r"_[A-Z]", prefix):
        raise ExportError("prefix", f"{prefix!r} is a C keyword or a name reserved to the implementation")
    return prefix


class _Real:
    """Literals and maths functions of the chosen floating type."""

    def __init__(self, real: str):
        if real not in ("double", "float"):
            raise ExportError("real", f"must be 'double' or 'float', got {real!r}")
        self.name = real
        self.f = "f" if real == "float" else ""

    def lit(self, x: float) -> str:
        x = float(x)
        if math.isinf(x):
            return ("-" if x < 0 else "") + ("HUGE_VALF" if self.f else "HUGE_VAL")
        if math.isnan(x):
            raise ExportError("constant", "a constant is NaN")
        s = f"{x:.9g}" if self.f else f"{x:.17g}"
        if not any(ch in s for ch in ".e"):
            s += ".0"
        return s + self.f

    def rows(self, rows) -> str:
        """One line per row (the breakpoints of one input)."""
        lines = [", ".join(self.lit(v) for v in np.asarray(row, dtype=float)) for row in rows]
        return "{\n    " + ",\n    ".join(lines) + "\n}"

    def table(self, values, per_line: int = 4) -> str:
        items = [self.lit(v) for v in np.asarray(values, dtype=float).ravel()]
        lines = [", ".join(items[i:i + per_line]) for i in range(0, len(items), per_line)]
        return "{\n    " + ",\n    ".join(lines) + "\n}"


def controller_of(obj):
    """The controller to export, and what is known of it.

    Parameters
    ----------
    obj : Experiment or AdaptiveFuzzyController
        An experiment (its controller and control period) or a controller.

    Returns
    -------
    controller : AdaptiveFuzzyController
        The controller.
    ts : float or None
        The control period, s (None for a bare controller).
    source : str
        A description of where it came from, for the generated comment.
    """
    built = getattr(obj, "built", None)
    if built is not None:
        c = built.controller.controller
        return c, float(built.settings.ts), f"experiment {obj.name!r} ({obj.source or 'Python'})"
    return obj, None, "a controller object"


def _modification(c):
    m = c.modification
    kind, settings = m.kind, dict(m.settings)
    if kind == "dead-zone" and settings["tau_f"] > 0:
        raise ExportError("controller.modification", f"the filtered dead zone (dead-zone with tau_f = {settings['tau_f']:g} > 0) is not "
                                                     f"supported by the C export; supported: {', '.join(MODIFICATIONS)} (dead-zone with tau_f = 0)")
    if kind not in MODIFICATIONS:
        raise ExportError("controller.modification", f"{kind!r} is not supported by the C export; supported: {', '.join(MODIFICATIONS)}")
    return kind, settings


def estimator_of(c):
    """The controller's error estimator as the export prints it.

    A high-gain observer's condition Ts < epsilon is checked by the generated step, as by the
    core's (an experiment file is refused earlier, when it is read).

    Parameters
    ----------
    c : AdaptiveFuzzyController
        The controller.

    Returns
    -------
    tuple or None
        None without an estimator; ``("difference", tau)`` or ``("high-gain", epsilon, gains)``
        with the observer's gains alpha_i / epsilon^i as the core computed them.
    """
    est = getattr(c, "estimator", None)
    if est is None:
        return None
    settings = dict(est.settings)
    if est.kind == "difference":
        return ("difference", float(settings["tau"]))
    return ("high-gain", float(settings["epsilon"]), [float(g) for g in np.asarray(c.estimator_gains, dtype=float)])


def export_c(experiment_or_controller, out_dir, prefix: str = "afz", *, real: str = "double", tunable: bool = False) -> list[Path]:
    """Write ``<prefix>.h`` and ``<prefix>.c`` for the adaptive fuzzy controller into ``out_dir``.

    Parameters
    ----------
    experiment_or_controller : Experiment or AdaptiveFuzzyController
        A built experiment (its controller and control period Ts) or the controller itself.
    out_dir : path
        Created if missing.
    prefix : str
        A C identifier prefixed to every exported name (``<prefix>_step``, ``<prefix>_state``,
        ``<PREFIX>_N_RULES``) so that several exported controllers link into one program.
    real : {"double", "float"}
        The floating type of the generated code; only "double" reproduces the core exactly.
    tunable : bool
        False (the default): b_hat, Gamma and the modification's settings are ``static const``.
        True: they are fields of ``<prefix>_state`` (``b_hat``, ``gamma[]`` and the names of
        ``TUNABLE[kind]``), set to the design's values by ``<prefix>_init`` and changeable between
        steps; the arithmetic is the same, so the numbers are too.

    Returns
    -------
    list of Path
        The header and the source file.

    Raises
    ------
    ExportError
        A controller other than the adaptive fuzzy one, an unsupported modification (the filtered
        dead zone), a prefix that is not a C identifier, or a bad ``real``.
    """
    prefix = check_prefix(prefix)
    r = _Real(real)
    c, ts, origin = controller_of(experiment_or_controller)
    if type(c).__name__ != "AdaptiveFuzzyController":
        raise ExportError("controller", f"the C export takes the adaptive fuzzy controller (type = \"adaptive-fuzzy\"), got {type(c).__name__}")
    fls = c.fls
    tnorm = fls.tnorm
    if tnorm not in TNORMS:
        raise ExportError("controller.fuzzy.tnorm", f"{tnorm!r} is not supported by the C export; supported: {', '.join(TNORMS)}")
    kind, settings = _modification(c)
    n, n_rules = int(fls.n_inputs), int(fls.n_rules)
    if n_rules >= 2**31:
        raise ExportError("controller.fuzzy", f"{n_rules} rules do not fit the generated code's int indices")
    parts = fls.partitions
    bps = [np.asarray(p.breakpoints, dtype=float) for p in parts]
    first = np.cumsum([0] + [len(b) for b in bps[:-1]]).tolist()
    unif = [p.uniform_cell for p in parts]
    strides = [1] * n
    for k in range(n - 2, -1, -1):
        strides[k] = strides[k + 1] * len(bps[k + 1])
    p_mat = np.asarray(c.p, dtype=float).reshape(n, n)
    gamma = np.asarray(c.gamma, dtype=float)
    theta0 = np.asarray(c.theta0, dtype=float)
    b_hat = float(c.b_hat)
    est = estimator_of(c)

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    h, src = _header(prefix, r, n, n_rules, ts, tnorm, kind, origin, tunable, est), _source(
        prefix, r, n, n_rules, tnorm, kind, settings, bps, first, unif, strides, p_mat[n - 1], b_hat, gamma, theta0, tunable, est)
    paths = [out / f"{prefix}.h", out / f"{prefix}.c"]
    paths[0].write_text(h)
    paths[1].write_text(src)
    return paths


def _header(prefix, r, n, n_rules, ts, tnorm, kind, origin, tunable=False, est=None) -> str:
    P = prefix.upper()
    from ..version import __version__ as version  # noqa: PLC0415
    inputs = "1 input (the tracking error e_1)" if n == 1 else f"{n} inputs (the tracking errors e_1 .. e_{n})"
    ts_line = f"#define {P}_TS {r.lit(ts)} /* the experiment's control period Ts (s) */\n" if ts is not None else ""
    fields = ""
    if tunable:
        per_rule = ("gamma", "lower", "upper")
        names = ("b_hat", "gamma", *TUNABLE[kind])
        fields = ("\n    /* tunable: set to the design's values by init, may change between steps */\n" + "".join(
            f"    {prefix}_real {m}{f'[{P}_N_RULES]' if m in per_rule else ''};\n" for m in names))
    est_doc = ""
    if est is not None:
        what = (f"a filtered difference, tau = {est[1]:g} s" if est[0] == "difference"
                else f"a high-gain observer, epsilon = {est[1]:g} s")
        fields += (f"\n    /* the error estimator: e_2 .. e_n from e_1 ({what}); set by init */\n"
                   f"    {prefix}_real est_prev[{P}_N_INPUTS - 1];\n    {prefix}_real est_x[{P}_N_INPUTS];\n    int est_started;\n")
        est_doc = (f"\n * Position-only measurement: {prefix}_step reads e[0] = e_1 only and estimates e_2 .. e_n\n"
                   f" * ({what}); {prefix}_output takes the error as the controller uses it.\n"
                   f" * A non-finite e_1 makes {prefix}_step return NaN and leaves the state unchanged.")
    return f"""/* {prefix}.h: adaptive fuzzy controller (Chaoui & Gualous, eq. 14 and 16, sampled-data form),
 * generated by adaptfuzz {version} from {origin}. Do not edit: regenerate with adaptfuzz export c.
 *
 * {inputs}, {n_rules} rules, t-norm {tnorm}, modification {kind}.
 * u = Psi-hat(e)^T Theta-hat, then Theta-hat += -Ts Gamma Psi-hat E1 with E1 = B^T P e.
 *
 * {prefix}_init(s)         Theta-hat = Theta-hat(0).
 * {prefix}_step(s, e, ts)  one control period: u from the current Theta-hat, then the update.
 * {prefix}_output(s, e)    u = Psi-hat(e)^T Theta-hat without adapting (what {prefix}_step would return).
 * A NaN in e: both return NaN and Theta-hat is left unchanged. No allocation, no global state:
 * the caller owns {prefix}_state; calls on distinct states are independent (reentrant).{est_doc}
 */
#ifndef {P}_H_INCLUDED
#define {P}_H_INCLUDED

#ifdef __cplusplus
extern "C" {{
#endif

#define {P}_N_INPUTS {n}
#define {P}_N_RULES {n_rules}
{ts_line}
typedef {r.name} {prefix}_real;

/* The controller's state: the consequents Theta-hat, one per rule (C order of the set indices,
 * input 0 slowest). */
typedef struct {prefix}_state {{
    {prefix}_real theta[{P}_N_RULES];{fields}
}} {prefix}_state;

void {prefix}_init({prefix}_state *state);
{prefix}_real {prefix}_step({prefix}_state *state, const {prefix}_real e[{P}_N_INPUTS], {prefix}_real ts);
{prefix}_real {prefix}_output(const {prefix}_state *state, const {prefix}_real e[{P}_N_INPUTS]);

#ifdef __cplusplus
}}
#endif

#endif /* {P}_H_INCLUDED */
"""


def _source(prefix, r, n, n_rules, tnorm, kind, settings, bps, first, unif, strides, p_row, b_hat, gamma, theta0, tunable=False,
            est=None) -> str:
    P = prefix.upper()
    R = f"{prefix}_real"
    N = f"{P}_N_INPUTS"
    corners = 1 << n
    f = r.f
    ZERO, ONE, TWO = r.lit(0.0), r.lit(1.0), r.lit(2.0)
    math_fn = (lambda name: name + f)
    ints = lambda v: "{" + ", ".join(str(int(x)) for x in v) + "}"  # noqa: E731
    is_unif = [1 if u is not None else 0 for u in unif]
    x0 = [u[0] if u is not None else 0.0 for u in unif]
    inv = [u[1] if u is not None else 0.0 for u in unif]
    product = tnorm == "product"
    # where step reads a parameter: the constant table, or the state's field
    par = (lambda m: f"state->{m}") if tunable else (lambda m: f"{P}_({m})")  # noqa: E731
    o = []
    w = o.append
    w(f"""/* {prefix}.c: generated by adaptfuzz (see {prefix}.h). C99; compiles with -Wall -Wextra -Werror -pedantic. */
#include "{prefix}.h"

#include <math.h>

#if defined(__clang__)
/* The core's numbers bit for bit need every multiply and add rounded on its own (no fused
 * multiply-add); GCC gives that with -std=c99 (or -ffp-contract=off). */
#pragma STDC FP_CONTRACT OFF
#endif

/* The name-prefix macro: every file-scope name of this file goes through it, so that several
 * exported controllers can share a program (or a translation unit). */
#define {P}_(name) {prefix}_##name

/* Partitions: breakpoints of all inputs, one after the other (strictly increasing per input). */
static const {R} {P}_(breakpoints)[] = {r.rows(bps)};
static const int {P}_(first)[{N}] = {ints(first)};
static const int {P}_(sets)[{N}] = {ints([len(b) for b in bps])};
/* Uniform partitions locate the cell with one multiply: first breakpoint and 1 / spacing. */
static const int {P}_(uniform)[{N}] = {ints(is_unif)};
static const {R} {P}_(x0)[{N}] = {r.table(x0)};
static const {R} {P}_(inv_dx)[{N}] = {r.table(inv)};
/* Rule l = sum_k i_k stride_k. */
static const int {P}_(stride)[{N}] = {ints(strides)};
/* E1 = b_hat * (last row of P) . e */
static const {R} {P}_(p_row)[{N}] = {r.table(p_row)};
static const {R} {P}_(b_hat) = {r.lit(b_hat)};
/* Gamma (diagonal, one per rule) and Theta-hat(0). */
static const {R} {P}_(gamma)[{P}_N_RULES] = {r.table(gamma)};
static const {R} {P}_(theta0)[{P}_N_RULES] = {r.table(theta0)};
""")
    if kind == "projection":
        w(f"static const {R} {P}_(radius) = {r.lit(settings['radius'])};\n")
    elif kind == "box":
        w(f"static const {R} {P}_(lower)[{P}_N_RULES] = {r.table(settings['lower'])};\n")
        w(f"static const {R} {P}_(upper)[{P}_N_RULES] = {r.table(settings['upper'])};\n")
    elif kind == "sigma":
        w(f"static const {R} {P}_(sigma) = {r.lit(settings['sigma'])};\n")
    elif kind == "switching-sigma":
        w(f"static const {R} {P}_(sigma) = {r.lit(settings['sigma'])};\n")
        w(f"static const {R} {P}_(threshold) = {r.lit(settings['threshold'])};\n")
    elif kind == "e-modification":
        w(f"static const {R} {P}_(nu) = {r.lit(settings['nu'])};\n")
    elif kind == "dead-zone":
        w(f"static const {R} {P}_(width) = {r.lit(settings['width'])};\n")
    w(f"""
/* The cell of input k at x (not NaN): index i of the lower set and membership w of set i + 1;
 * beyond the ends the shoulders saturate. */
static void {P}_(locate)(int k, {R} x, int *i, {R} *w)
{{
    const {R} *b = {P}_(breakpoints) + {P}_(first)[k];
    const int n = {P}_(sets)[k];
    int j;
    {R} v;
    if (x <= b[0]) {{
        *i = 0;
        *w = {ZERO};
        return;
    }}
    if (x >= b[n - 1]) {{
        *i = n - 2;
        *w = {ONE};
        return;
    }}
    if ({P}_(uniform)[k]) {{
        j = (int)((x - {P}_(x0)[k]) * {P}_(inv_dx)[k]);
        if (j > n - 2) {{
            j = n - 2;
        }}
    }} else {{
        int lo = 0, hi = n; /* the first breakpoint > x */
        while (lo < hi) {{
            int mid = lo + (hi - lo) / 2;
            if (b[mid] <= x) {{
                lo = mid + 1;
            }} else {{
                hi = mid;
            }}
        }}
        j = lo - 1;
    }}
    v = (x - b[j]) / (b[j + 1] - b[j]);
    *i = j;
    *w = v < {ZERO} ? {ZERO} : (v > {ONE} ? {ONE} : v);
}}
""")
    if not product:
        expr = _TNORM_C[tnorm].replace("ZERO", ZERO).replace("ONE", ONE).replace("TWO", TWO)
        w(f"""
/* t-norm {tnorm} */
static {R} {P}_(tnorm)({R} a, {R} b)
{{
    return {expr};
}}
""")
    w(f"""
/* The 2^N firing rules at e: rule indices and normalised weights (the non-zero entries of
 * Psi-hat, eq. 13; an index may repeat with weight 0 on a shoulder). Returns 0, or -1 when an
 * input is NaN. */
static int {P}_(active)(const {R} e[{N}], int idx[{1 << n}], {R} w[{1 << n}])
{{
    int ci[{N}];
    {R} cw[{N}];
    int c, k;
""")
    if not product:
        w(f"    {R} total = {ZERO};\n")
    w(f"""    for (k = 0; k < {N}; ++k) {{
        if (isnan(e[k])) {{
            return -1;
        }}
        {P}_(locate)(k, e[k], &ci[k], &cw[k]);
    }}
    for (c = 0; c < {corners}; ++c) {{
        int l = 0;
        {R} m = {ONE};
        for (k = 0; k < {N}; ++k) {{
            int upper = (c >> k) & 1;
            {R} mk = upper ? cw[k] : {ONE} - cw[k];
            l += (ci[k] + upper) * {P}_(stride)[k];
""")
    if product:
        w("            m = m * mk;\n")
    else:
        w(f"            m = (k == 0) ? m * mk : {P}_(tnorm)(m, mk);\n")
    w("""        }
        idx[c] = l;
        w[c] = m;
""")
    if not product:
        w("        total += m;\n")
    w("    }\n")
    if not product:
        w(f"""    if (total > {ZERO}) {{
        {R} inv = {ONE} / total;
        for (c = 0; c < {corners}; ++c) {{
            w[c] *= inv;
        }}
    }} else {{
        /* every corner zero (bounded difference, drastic product, nilpotent minimum): the
         * product weights, so that Psi-hat stays a partition of unity */
        for (c = 0; c < {corners}; ++c) {{
            {R} m = {ONE};
            for (k = 0; k < {N}; ++k) {{
                m *= ((c >> k) & 1) ? cw[k] : {ONE} - cw[k];
            }}
            w[c] = m;
        }}
    }}
""")
    w(f"""    return 0;
}}

void {prefix}_init({prefix}_state *state)
{{
    int l;
    for (l = 0; l < {P}_N_RULES; ++l) {{
        state->theta[l] = {P}_(theta0)[l];
    }}{_init_tunable(P, kind) if tunable else ""}{_init_estimator(P) if est is not None else ""}
}}

{R} {prefix}_output(const {prefix}_state *state, const {R} e[{N}])
{{
    int idx[{corners}];
    {R} w[{corners}];
    {R} u = {ZERO};
    int c;
    if ({P}_(active)(e, idx, w) != 0) {{
        return ({R})NAN;
    }}
    for (c = 0; c < {corners}; ++c) {{
        u += w[c] * state->theta[idx[c]];
    }}
    return u;
}}
""")
    uses_norm = kind in ("projection", "switching-sigma")
    if uses_norm:
        w(f"""
static {R} {P}_(norm2)(const {R} theta[{P}_N_RULES])
{{
    {R} s = {ZERO};
    int l;
    for (l = 0; l < {P}_N_RULES; ++l) {{
        s += theta[l] * theta[l];
    }}
    return s;
}}
""")
    step_name = f"{R} {prefix}_step" if est is None else f"static {R} {P}_(step_on)"
    w(f"""
{step_name}({prefix}_state *state, const {R} e[{N}], {R} ts)
{{
    int idx[{corners}];
    {R} w[{corners}];
    {R} e1 = {ZERO}, u = {ZERO}, s;
    int c, k;
    if ({P}_(active)(e, idx, w) != 0) {{
        return ({R})NAN; /* Theta-hat unchanged */
    }}
    for (k = 0; k < {N}; ++k) {{
        e1 += ({par('b_hat')} * {P}_(p_row)[k]) * e[k];
    }}
""")
    if kind == "none":
        w(f"""    /* u sees every consequent before its update: the firing rules are distinct cells */
    s = -e1 * ts;
    for (c = 0; c < {corners}; ++c) {{
        const {R} th = state->theta[idx[c]];
        u += w[c] * th;
        state->theta[idx[c]] = th + {par('gamma')}[idx[c]] * w[c] * s;
    }}
    return u;
}}
""")
    else:
        w(f"""    for (c = 0; c < {corners}; ++c) {{
        u += w[c] * state->theta[idx[c]];
    }}
""")
        leak = {"sigma": par("sigma"), "e-modification": f"{par('nu')} * {math_fn('fabs')}(e1)"}.get(kind)
        if kind == "switching-sigma":
            w(f"""    {{
        /* leakage at the current Theta-hat: 0 below threshold, rising linearly to sigma at 2 threshold */
        const {R} rr = {math_fn('sqrt')}({P}_(norm2)(state->theta)) / {par('threshold')};
        const {R} lk = rr <= {ONE} ? {ZERO} : (rr <= {TWO} ? {par('sigma')} * (rr - {ONE}) : {par('sigma')});
        if (lk != {ZERO}) {{
            const {R} cl = lk * ts;
            int l;
            for (l = 0; l < {P}_N_RULES; ++l) {{
                state->theta[l] -= cl * {par('gamma')}[l] * state->theta[l];
            }}
        }}
    }}
""")
        elif leak is not None:
            w(f"""    {{
        /* leakage at the current Theta-hat */
        const {R} lk = {leak};
        if (lk != {ZERO}) {{
            const {R} cl = lk * ts;
            int l;
            for (l = 0; l < {P}_N_RULES; ++l) {{
                state->theta[l] -= cl * {par('gamma')}[l] * state->theta[l];
            }}
        }}
    }}
""")
        if kind == "dead-zone":
            w(f"""    {{
        /* dead zone on E1: sign(E1) max(|E1| - width, 0) */
        const {R} a = {math_fn('fabs')}(e1) - {par('width')};
        s = -(a > {ZERO} ? {math_fn('copysign')}(a, e1) : {ZERO}) * ts;
    }}
""")
        else:
            w("    s = -e1 * ts;\n")
        w(f"""    for (c = 0; c < {corners}; ++c) {{
        state->theta[idx[c]] += {par('gamma')}[idx[c]] * w[c] * s;
    }}
""")
        if kind == "projection":
            w(f"""    {{
        /* back onto the ball ||Theta-hat|| <= radius */
        const {R} nrm = {math_fn('sqrt')}({P}_(norm2)(state->theta));
        if (nrm > {par('radius')}) {{
            const {R} sc = {par('radius')} / nrm;
            int l;
            for (l = 0; l < {P}_N_RULES; ++l) {{
                state->theta[l] *= sc;
            }}
        }}
    }}
""")
        elif kind == "box":
            w(f"""    {{
        /* back into the box lower <= Theta-hat <= upper */
        int l;
        for (l = 0; l < {P}_N_RULES; ++l) {{
            const {R} t = state->theta[l];
            state->theta[l] = t < {par('lower')}[l] ? {par('lower')}[l] : (t > {par('upper')}[l] ? {par('upper')}[l] : t);
        }}
    }}
""")
        w("    return u;\n}\n")
    if est is not None:
        w(_estimator_source(prefix, r, est))
    w(f"\n#undef {P}_\n")
    return "".join(o)


def _init_tunable(P, kind) -> str:
    """The lines of ``init`` that set the tunable fields to the design's values."""
    lines = [f"    state->b_hat = {P}_(b_hat);\n"]
    for m in ("gamma", *TUNABLE[kind]):
        if m in ("gamma", "lower", "upper"):
            lines.append(f"    for (l = 0; l < {P}_N_RULES; ++l) {{\n        state->{m}[l] = {P}_({m})[l];\n    }}\n")
        else:
            lines.append(f"    state->{m} = {P}_({m});\n")
    return "\n" + "".join(lines).rstrip("\n")


def _init_estimator(P) -> str:
    """The lines of ``init`` that reset the error estimator."""
    return f"""
    for (l = 0; l < {P}_N_INPUTS; ++l) {{
        state->est_x[l] = 0;
        if (l + 1 < {P}_N_INPUTS) {{
            state->est_prev[l] = 0;
        }}
    }}
    state->est_started = 0;"""


def _estimator_source(prefix, r, est) -> str:
    """The error estimator and the exported step that runs it before the controller's
    (crates/core/src/control/estimator.rs ``estimate``, the same operations in the same order)."""
    P = prefix.upper()
    R = f"{prefix}_real"
    N = f"{P}_N_INPUTS"
    ZERO = r.lit(0.0)
    if est[0] == "difference":
        consts = f"/* filtered difference: d_k = (tau d_k-1 + (v_k - v_k-1)) / (tau + Ts) */\nstatic const {R} {P}_(est_tau) = {r.lit(est[1])};\n"
        body = f"""    state->est_x[0] = e[0];
    for (j = 1; j < {N}; ++j) {{
        const {R} v = state->est_x[j - 1];
        state->est_x[j] = state->est_started ? ({P}_(est_tau) * state->est_x[j] + (v - state->est_prev[j - 1])) / ({P}_(est_tau) + ts) : {ZERO};
        state->est_prev[j - 1] = v;
    }}
    for (j = 0; j < {N}; ++j) {{
        eh[j] = state->est_x[j];
    }}
"""
    else:
        consts = (f"/* high-gain observer: xi_i += Ts (xi_i+1 + g_i (e_1 - xi_1)), g_i = alpha_i / epsilon^i */\n"
                  f"static const {R} {P}_(est_eps) = {r.lit(est[1])};\nstatic const {R} {P}_(est_gain)[{N}] = {r.table(est[2])};\n")
        body = f"""    if (!state->est_started) {{
        if (!(ts < {P}_(est_eps))) {{
            return -1; /* the observer's Euler step needs Ts < epsilon */
        }}
        state->est_x[0] = e[0];
    }} else {{
        const {R} innov = e[0] - state->est_x[0];
        for (j = 0; j < {N} - 1; ++j) {{
            state->est_x[j] += ts * (state->est_x[j + 1] + {P}_(est_gain)[j] * innov);
        }}
        state->est_x[{N} - 1] += ts * ({P}_(est_gain)[{N} - 1] * innov);
    }}
    for (j = 0; j < {N}; ++j) {{
        eh[j] = state->est_x[j];
    }}
    eh[0] = e[0];
"""
    return f"""
/* Position-only measurement: e_2 .. e_n estimated from e_1. */
{consts}
/* One control period of the estimator into eh: e_1 as measured and the estimates. Returns 0, or
 * -1 (state unchanged) when e_1 is not finite or Ts is too long for the observer. */
static int {P}_(estimate)({prefix}_state *state, const {R} e[{N}], {R} ts, {R} eh[{N}])
{{
    int j;
    if (!isfinite(e[0])) {{
        return -1;
    }}
{body}    state->est_started = 1;
    return 0;
}}

{R} {prefix}_step({prefix}_state *state, const {R} e[{N}], {R} ts)
{{
    {R} eh[{N}];
    if ({P}_(estimate)(state, e, ts, eh) != 0) {{
        return ({R})NAN;
    }}
    return {P}_(step_on)(state, eh, ts);
}}
"""
