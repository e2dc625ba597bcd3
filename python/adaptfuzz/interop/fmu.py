"""``[plant] type = "fmu"``: a plant given as an FMI 2.0 FMU, model exchange or co-simulation, through fmpy.

Model exchange: the loop integrates the FMU's continuous states with its own fixed-step RK4, exactly as
it integrates a core plant: at each RK4 stage it calls ``f(t, x, u, d)``, which sets the FMU's time,
continuous states and inputs and returns ``fmi2GetDerivatives`` (:class:`FmuModel`, the callback of a
:class:`adaptfuzz.plants.PythonPlant`).

Co-simulation: the FMU carries its own solver and advances only through ``fmi2DoStep``, so the plant
steps itself: once per control period the sampled-data loop calls ``advance(t, x, u, d, Ts)``, which
sets u and d (held over the period, d sampled at t), calls ``fmi2DoStep`` over Ts and reads the state
variables the table names (:class:`FmuCoSimulation`, the ``advance`` of a PythonPlant). It gives no
x', so the continuous mode and designs on the plant's model (a linearisation) stop with a ConfigError
that says so. An FMU with both interfaces is run through model exchange unless the table says
``interface = "co-simulation"``.

Either way simulate, compare, Monte Carlo and every study run an FMU plant through the same loop and
the same Result as a native plant.

The table (docs/export.md, "FMU plants")::

    [plant]
    type = "fmu"
    path = "pendulum.fmu"              # relative to the experiment file's folder
    states = ["phi", "omega"]          # the FMU's continuous states, in the loop's order x1, x2, ...
    input = "F"                        # the FMU input that takes u
    disturbance = "d"                  # the FMU input that takes d (optional: then d must stay 0)
    tracked = [0, 1]                   # the states the controller tracks (default: 0 and 1)
    angles = [0]                       # states that are angles (errors wrapped into (-pi, pi])
    bounds = [[0, 1.5707963]]          # divergence bounds [state index, |x_i| limit]
    state_names = ["angle", "angular velocity"]   # default: the FMU's descriptions, else names
    state_units = ["rad", "rad/s"]     # default: the FMU's units
    roles = ["position", "velocity"]   # default: the first tracked state a position, the next its rate
    input_name = "force"               # default: the input's description, else its name
    input_unit = "N"                   # default: the input's unit
    ignore_events = false              # integrate an FMU that declares event indicators as a smooth model
    interface = "co-simulation"        # default: model exchange when the FMU has it
    [plant.parameters]                 # FMU parameters set before initialisation
    mp = 0.1

fmpy is imported when such a table is built; without it the error names the extra
(``pip install 'adaptfuzz[fmu]'``).
"""

from __future__ import annotations

import atexit
import ctypes
import shutil
import tempfile
import threading
import weakref
from pathlib import Path
from typing import Annotated, Literal

import numpy as np

from .. import _core
from ..errors import ConfigError
from ..config.plants import POSITION, VELOCITY, PlantBuild
from ..config.registry import register
from ..config.schema import Table, key
from ..config.tables import Context, call_core, table
from ..config.values import number

__all__ = ["FmuModel", "FmuCoSimulation", "KEYS", "INTERFACES", "ROLES"]

#: The FMI interfaces a plant table may name.
INTERFACES = ("model-exchange", "co-simulation")
#: The roles of a state (PlantBuild.roles): a position or angle, its rate, or neither.
ROLES = (POSITION, VELOCITY, "")


class FmuPlantTable(Table):
    """An FMI 2.0 FMU (model exchange or co-simulation) as the plant."""

    path: Annotated[str, key("the .fmu file (relative to the experiment file)")]
    interface: Annotated[Literal[INTERFACES] | None, key("the FMI interface (default model exchange when the FMU has it)")] = None
    states: Annotated[list[str] | None, key("the FMU's variables that are the loop's state, in its order (required)")] = None
    input: Annotated[str | None, key("the FMU's input that receives u (required)")] = None
    disturbance: Annotated[str | None, key("the FMU's input that receives d (absent: none)")] = None
    parameters: Annotated[dict, key("values of the FMU's parameters, by name")] = {}
    tracked: Annotated[list[int], key("the tracked state indices (default [0, 1], or [0] for one state)")] = []
    angles: Annotated[list[int], key("the states that are angles, wrapped into (-pi, pi]")] = []
    bounds: Annotated[list[list[float]], key("divergence bounds: [state index, bound > 0] pairs")] = []
    state_names: Annotated[list[str], key("one name per state (default the variables' descriptions)")] = []
    state_units: Annotated[list[str], key("one SI unit per state (default the variables' units)")] = []
    roles: Annotated[list[Literal[ROLES]], key("each state's role: \"position\", \"velocity\" or \"\"")] = []
    input_name: Annotated[str | None, key("the input's name (default the variable's description)")] = None
    input_unit: Annotated[str | None, key("the input's SI unit (default the variable's)")] = None
    ignore_events: Annotated[bool, key("model exchange: integrate an FMU with event indicators without locating events")] = False


#: The keys of an ``[plant] type = "fmu"`` table.
KEYS = ["type", *FmuPlantTable.__struct_fields__]

_NO_DERIVATIVE = ("a co-simulation FMU advances itself over each control period (fmi2DoStep) and gives no x': it runs "
                  "in the sampled-data mode only (simulation.mode = \"sampled\"); the continuous mode and designs on the "
                  "plant's model need an FMU with model exchange")


def _fmpy():
    try:
        import fmpy  # noqa: PLC0415
        import fmpy.fmi2  # noqa: PLC0415, F401
    except ImportError:
        raise ConfigError("plant.type", "an FMU plant needs fmpy: pip install 'adaptfuzz[fmu]'") from None
    return fmpy


# ----------------------------------------------------------------- the FMU file, read once per process

_READ: dict[tuple, tuple] = {}
_READ_LOCK = threading.Lock()
_UNZIP_ROOT: list[str] = []


def _cleanup() -> None:
    for d in _UNZIP_ROOT:
        shutil.rmtree(d, ignore_errors=True)


def _read(path: Path):
    """(model description, unzip folder) of the FMU at ``path``; each version of a file is read and
    extracted once per process (a Monte Carlo study builds the table once per run)."""
    fmpy = _fmpy()
    st = path.stat()
    key = (str(path), st.st_mtime_ns, st.st_size)
    with _READ_LOCK:
        if key not in _READ:
            md = fmpy.read_model_description(str(path), validate=False)
            if not _UNZIP_ROOT:
                _UNZIP_ROOT.append(tempfile.mkdtemp(prefix="adaptfuzz-fmu-plant-"))
                atexit.register(_cleanup)
            unzip = fmpy.extract(str(path), unzipdir=tempfile.mkdtemp(dir=_UNZIP_ROOT[0]))
            _READ[key] = (md, unzip)
        return _READ[key]


# ----------------------------------------------------------------- the callback the loop integrates

class _FmuInputs:
    """What both FMU callbacks hold: the file, the inputs' value references, the parameters, where errors point."""

    def __init__(self, path: str, input_vr: int, disturbance_vr: int | None, parameters: list[tuple[int, str, float]],
                 where: str, source: str | None):
        self.path = str(path)
        self.input_vr = int(input_vr)
        self.disturbance_vr = None if disturbance_vr is None else int(disturbance_vr)
        self.parameters = [(int(vr), str(kind), float(v)) for vr, kind, v in parameters]
        self.where = where
        self.source = source
        self._lock = threading.Lock()

    def _error(self, key: str, reason: str) -> ConfigError:
        return ConfigError(f"{self.where}.{key}", reason, self.source)

    def _check_disturbance(self, t: float, d: float) -> None:
        if self.disturbance_vr is None and d != 0.0:
            raise self._error("disturbance", f"the experiment's disturbance is {d:g} at t = {t:g}, but no FMU input "
                                             "takes it: name the FMU input with this key (or remove [disturbance])")


class FmuModel(_FmuInputs):
    """x' = f(t, x, u, d) of an FMI 2.0 model-exchange FMU: the callable of a PythonPlant.

    Each call sets the FMU's time, its continuous states (``order[i]`` is the FMU's index of the
    loop's state i), u and d, and returns the derivatives in the loop's order. The instance is made
    at the first call (instantiate, parameters, initialisation, event iteration, continuous-time
    mode) and freed with the object. A lock makes each call whole: the batch runner calls from
    several threads, and fmpy releases the GIL inside the FMI functions. An FMI error, or a non-zero
    d with no disturbance input, raises ConfigError naming the plant table's key; the loop then ends
    the run and simulate raises it.

    Pickles as its arguments (the FMU is read again, and a new instance made, where it is unpickled).

    Parameters
    ----------
    path : str
        The .fmu file.
    order : list of int
        ``order[i]``: the FMU's index of the loop's state i.
    input_vr : int
        The value reference of the FMU's input u.
    disturbance_vr : int or None
        The value reference of its disturbance input, if it has one.
    parameters : list of tuple of (int, str, float)
        (value reference, type, value) of each parameter set before initialisation.
    where : str, default "plant"
        The plant table's key, named in errors.
    source : str, optional
        The experiment file, named in errors.
    """

    def __init__(self, path: str, order: list[int], input_vr: int, disturbance_vr: int | None,
                 parameters: list[tuple[int, str, float]], where: str = "plant", source: str | None = None):
        super().__init__(path, input_vr, disturbance_vr, parameters, where, source)
        self.order = [int(i) for i in order]
        self._fmu = None
        self._idx = np.asarray(self.order, dtype=np.intp)
        n = len(self.order)
        self._x = np.zeros(n)
        self._dx = np.zeros(n)
        vrs = [self.input_vr] + ([] if self.disturbance_vr is None else [self.disturbance_vr])
        self._vr = (ctypes.c_uint * len(vrs))(*vrs)
        self._in = (ctypes.c_double * len(vrs))()

    def __reduce__(self):
        return (FmuModel, (self.path, self.order, self.input_vr, self.disturbance_vr, self.parameters, self.where,
                           self.source))

    def __repr__(self) -> str:
        return f"FmuModel({self.path!r}, states={len(self.order)})"

    def _start(self):
        fmpy = _fmpy()
        from fmpy.fmi2 import FMU2Model  # noqa: PLC0415
        md, unzip = _read(Path(self.path))
        fmu = FMU2Model(guid=md.guid, unzipDirectory=unzip, modelIdentifier=md.modelExchange.modelIdentifier,
                        instanceName="adaptfuzz-plant")
        try:
            fmu.instantiate()
            fmu.setupExperiment(startTime=0.0)
            _set_parameters(fmu, self.parameters)
            fmu.enterInitializationMode()
            fmu.exitInitializationMode()
            while fmu.newDiscreteStates()[0]:
                pass
            fmu.enterContinuousTimeMode()
        except fmpy.fmi1.FMICallException as exc:
            raise self._error("path", f"the FMU failed to initialise: {exc}") from None
        except Exception as exc:  # fmpy raises a bare Exception when fmi2Instantiate returns NULL
            raise self._error("path", f"cannot instantiate the FMU's model exchange: {exc}") from None
        self._fmu = fmu
        self._px = self._x.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        self._pdx = self._dx.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        weakref.finalize(self, _free, fmu)
        return fmu

    def __call__(self, t: float, x, u: float, d: float):
        with self._lock:
            fmu = self._fmu or self._start()
            self._check_disturbance(t, d)
            self._x[self._idx] = x
            self._in[0] = u
            if self.disturbance_vr is not None:
                self._in[1] = d
            n = len(self.order)
            try:
                fmu.fmi2SetTime(fmu.component, t)
                fmu.fmi2SetContinuousStates(fmu.component, self._px, n)
                fmu.fmi2SetReal(fmu.component, self._vr, len(self._in), self._in)
                fmu.fmi2GetDerivatives(fmu.component, self._pdx, n)
            except Exception as exc:
                raise self._error("path", f"the FMU failed at t = {t:g}: {exc}") from None
            return self._dx[self._idx]


def _set_parameters(fmu, parameters) -> None:
    """Set (value reference, type, value) parameters on an instantiated FMU."""
    setters = {"Real": fmu.setReal, "Integer": fmu.setInteger, "Boolean": fmu.setBoolean}
    for vr, kind, v in parameters:
        setters[kind]([vr], [int(v) if kind != "Real" else v])


def _free(fmu) -> None:
    try:
        fmu.terminate()
    except Exception:  # noqa: BLE001 - a failing terminate still frees the instance
        pass
    fmu.freeInstance()


# ----------------------------------------------------------------- the step of a co-simulation plant

class FmuCoSimulation(_FmuInputs):
    """advance(t, x, u, d, h) of an FMI 2.0 co-simulation FMU: the ``advance`` of a PythonPlant.

    Each call sets u and d (held over the step), calls ``fmi2DoStep`` over h and returns the values of
    the state variables (``state_vrs[i]``: the value reference of the loop's state i). An instance
    continues from where its last step ended: a call whose (t, x) is that end (t to 1e-9 relative,
    x bit for bit) steps it on, with the FMU's own communication time. Any other call, a run's first
    step among them, initialises an instance at (t, x): reset (or instantiate), the parameters, x as
    the state variables' start values, initialisation; an FMU that does not take x there is an error.
    A few instances are kept (the least recently used is initialised anew), so that runs sharing one
    plant in the batch runner's threads each continue on an instance of their own; a lock makes each
    step whole, since fmpy releases the GIL inside the FMI functions. An FMI error, or a non-zero d
    with no disturbance input, raises ConfigError naming the plant table's key; the loop then ends the
    run and simulate raises it.

    :meth:`derivative` is the PythonPlant's ``f``: it raises a ConfigError, since the FMU gives no x'.
    Pickles as its arguments.

    Parameters
    ----------
    path : str
        The .fmu file.
    state_vrs : list of int
        The value references of the state variables, in the loop's order.
    input_vr, disturbance_vr, parameters, where, source
        As for :class:`FmuModel`: the value references of the inputs u and d (None: no d), the
        (value reference, type, value) parameters, the plant table's key and the experiment file.
    """

    #: The instances kept at once (one per run stepping concurrently).
    POOL = 8

    def __init__(self, path: str, state_vrs: list[int], input_vr: int, disturbance_vr: int | None,
                 parameters: list[tuple[int, str, float]], where: str = "plant", source: str | None = None):
        super().__init__(path, input_vr, disturbance_vr, parameters, where, source)
        self.state_vrs = [int(v) for v in state_vrs]
        self._pool: list[list] = []  # [end time, end state bytes, instance, its time], most recently used last
        self._inputs = [self.input_vr] + ([] if self.disturbance_vr is None else [self.disturbance_vr])

    def __reduce__(self):
        return (FmuCoSimulation, (self.path, self.state_vrs, self.input_vr, self.disturbance_vr, self.parameters,
                                  self.where, self.source))

    def __repr__(self) -> str:
        return f"FmuCoSimulation({self.path!r}, states={len(self.state_vrs)})"

    def derivative(self, t: float, x, u: float, d: float):
        """The PythonPlant's ``f``: a co-simulation FMU gives no x' (the continuous mode and designs on the
        plant's model need it).

        Parameters
        ----------
        t : float
            Time, s.
        x : array_like
            The state.
        u : float
            The input.
        d : float
            The disturbance.

        Raises
        ------
        ConfigError
            Always, naming ``plant.interface`` and saying that the plant runs sampled-data only.
        """
        raise self._error("interface", _NO_DERIVATIVE)

    def _initialised(self, t: float, x: np.ndarray) -> list:
        """A pool entry initialised at (t, x): a new instance while the pool has room, else the least recently used."""
        fmpy = _fmpy()
        from fmpy.fmi2 import FMU2Slave  # noqa: PLC0415
        if len(self._pool) < self.POOL:
            md, unzip = _read(Path(self.path))
            slave = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier=md.coSimulation.modelIdentifier,
                              instanceName="adaptfuzz-plant")
            try:
                slave.instantiate()
            except Exception as exc:  # fmpy raises a bare Exception when fmi2Instantiate returns NULL
                raise self._error("path", f"cannot instantiate the FMU's co-simulation: {exc}") from None
            weakref.finalize(self, _free, slave)
        else:
            slave = self._pool.pop(0)[2]
            try:
                slave.reset()
            except fmpy.fmi1.FMICallException as exc:
                raise self._error("path", f"the FMU failed to reset: {exc}") from None
        try:
            slave.setupExperiment(startTime=t)
            _set_parameters(slave, self.parameters)
            slave.setReal(self.state_vrs, list(x))
            slave.enterInitializationMode()
            slave.exitInitializationMode()
            got = np.asarray(slave.getReal(self.state_vrs), dtype=float)
        except fmpy.fmi1.FMICallException as exc:
            raise self._error("states", f"the FMU failed to initialise at x = {list(x)}: {exc}") from None
        if not np.array_equal(got, x):
            raise self._error("states", f"the FMU did not take the state x = {list(x)} at initialisation (it reads "
                                        f"{list(got)}): name variables whose start value sets the co-simulation's state")
        return [t, x.tobytes(), slave, t]

    def __call__(self, t: float, x, u: float, d: float, h: float):
        x = np.asarray(x, dtype=float)
        with self._lock:
            self._check_disturbance(t, d)
            key = x.tobytes()
            i = next((i for i, e in enumerate(self._pool)
                      if e[1] == key and abs(e[0] - t) <= 1e-9 * max(1.0, abs(t))), None)
            entry = self._initialised(t, x) if i is None else self._pool.pop(i)
            slave = entry[2]
            try:
                slave.setReal(self._inputs, [u] if self.disturbance_vr is None else [u, d])
                slave.doStep(currentCommunicationPoint=entry[3], communicationStepSize=h)
                out = np.asarray(slave.getReal(self.state_vrs), dtype=float)
            except Exception as exc:
                raise self._error("path", f"the FMU failed at t = {t:g}: {exc}") from None
            self._pool.append([t + h, out.tobytes(), slave, entry[3] + h])
            return out


# ----------------------------------------------------------------- the table

def _resolve(p, key: str, ctx: Context) -> Path:
    if not isinstance(p, str) or not p:
        raise ctx.error(key, f"must be the path of an .fmu file, got {p!r}")
    path = Path(p).expanduser()
    if not path.is_absolute() and ctx.source and Path(ctx.source).is_file():
        path = Path(ctx.source).resolve().parent / path
    path = path.resolve()
    if not path.is_file():
        raise ctx.error(key, f"no FMU file at {str(path)!r}")
    return path


def _names(tbl: dict, key: str, n: int | None, ctx: Context, where: str) -> list[str] | None:
    v = tbl.get(key)
    if v is None:
        return None
    if not isinstance(v, list) or not all(isinstance(s, str) for s in v):
        raise ctx.error(f"{where}.{key}", f"must be a list of strings, got {v!r}")
    if n is not None and len(v) != n:
        raise ctx.error(f"{where}.{key}", f"must have one entry per state ({n}), got {len(v)}")
    return v


def _indices(tbl: dict, key: str, n: int, default, ctx: Context, where: str) -> list[int]:
    v = tbl.get(key, default)
    if not isinstance(v, list) or not all(isinstance(i, int) and not isinstance(i, bool) and 0 <= i < n for i in v):
        raise ctx.error(f"{where}.{key}", f"must be a list of state indices below {n}, got {v!r}")
    if len(set(v)) != len(v):
        raise ctx.error(f"{where}.{key}", f"lists a state twice: {v!r}")
    return list(v)


def _bounds(tbl: dict, n: int, ctx: Context, where: str) -> list[tuple[int, float]]:
    v = tbl.get("bounds", [])
    key = f"{where}.bounds"
    if not isinstance(v, list) or not all(isinstance(b, list) and len(b) == 2 for b in v):
        raise ctx.error(key, f"must be a list of [state index, bound] pairs, got {v!r}")
    out = []
    for k, (i, b) in enumerate(v):
        if not isinstance(i, int) or isinstance(i, bool) or not 0 <= i < n:
            raise ctx.error(f"{key}[{k}]", f"state index must be below {n}, got {i!r}")
        lim = number(f"{key}[{k}]", b, ctx)
        if not lim > 0:
            raise ctx.error(f"{key}[{k}]", f"bound must be > 0, got {lim:g}")
        out.append((i, lim))
    return out


def _unit(var) -> str:
    if var.unit:
        return str(var.unit)
    dt = getattr(var, "declaredType", None)
    return str(dt.unit) if dt is not None and getattr(dt, "unit", None) else ""


def _variable(md, name, key: str, ctx: Context, causality: tuple[str, ...], what: str):
    if not isinstance(name, str):
        raise ctx.error(key, f"must be the name of an FMU variable, got {name!r}")
    var = {v.name: v for v in md.modelVariables}.get(name)
    if var is None:
        known = sorted(v.name for v in md.modelVariables if v.causality in causality)
        raise ctx.error(key, f"the FMU has no variable {name!r}; its {what}: {', '.join(known) or 'none'}")
    if var.causality not in causality or var.type != "Real":
        raise ctx.error(key, f"{name!r} is a {var.causality} {var.type}, not a Real {what[:-1]}")
    return var


def _model_exchange_states(md, tbl: dict, path: str, ctx: Context):
    """(the state variables in the loop's order, order): the FMU's continuous states as ``states`` lists
    them, each once; ``order[i]`` is the FMU's index of the loop's state i."""
    # the continuous states: the variables whose derivatives ModelStructure lists, in the FMU's order
    fmu_states = [u.variable.derivative for u in md.derivatives]
    fmu_names = [v.name for v in fmu_states]
    if "states" not in tbl:
        raise ctx.error(f"{path}.states", f"missing; the FMU's continuous states: {', '.join(fmu_names)}")
    states = _names(tbl, "states", None, ctx, path)
    n = len(fmu_names)
    if sorted(states) != sorted(fmu_names):
        missing = [s for s in fmu_names if s not in states]
        unknown = [s for s in states if s not in fmu_names]
        detail = (f"not states of the FMU: {', '.join(unknown)}; " if unknown else "") + \
                 (f"missing: {', '.join(missing)}; " if missing else "")
        if len(set(states)) != len(states):
            detail += "a state is listed twice; "
        raise ctx.error(f"{path}.states", f"must list each of the FMU's {n} continuous states once, in the loop's order "
                        f"({detail}the FMU's: {', '.join(fmu_names)})")
    order = [fmu_names.index(s) for s in states]
    return [fmu_states[i] for i in order], order


def _co_simulation_states(md, tbl: dict, path: str, ctx: Context) -> list:
    """The variables that hold a co-simulation FMU's state as ``states`` names them, in the loop's order:
    Real outputs or locals, each once (a co-simulation FMU need not list derivatives)."""
    if "states" not in tbl:
        outputs = [v.name for v in md.modelVariables if v.type == "Real" and v.causality == "output"]
        raise ctx.error(f"{path}.states", "missing; name the Real outputs (or locals) that hold the FMU's state; its "
                        f"Real outputs: {', '.join(outputs) or 'none'}")
    states = _names(tbl, "states", None, ctx, path)
    if not states:
        raise ctx.error(f"{path}.states", "must name at least one state variable")
    if len(set(states)) != len(states):
        raise ctx.error(f"{path}.states", f"lists a variable twice: {states!r}")
    variables = {v.name: v for v in md.modelVariables}
    for k, name in enumerate(states):
        var = variables.get(name)
        if var is None:
            outputs = [v.name for v in md.modelVariables if v.type == "Real" and v.causality == "output"]
            raise ctx.error(f"{path}.states[{k}]", f"the FMU has no variable {name!r}; its Real outputs: {', '.join(outputs) or 'none'}")
        if var.causality not in ("output", "local") or var.type != "Real":
            raise ctx.error(f"{path}.states[{k}]", f"{name!r} is a {var.causality} {var.type}, not a Real output or local")
    return [variables[name] for name in states]


@register("plant", "fmu", FmuPlantTable)
def fmu_plant(tbl: dict, path: str, ctx: Context) -> PlantBuild:
    """An FMU plant: a PythonPlant whose callback is the FMU's model exchange (:class:`FmuModel`), or whose
    ``advance`` is its co-simulation step (:class:`FmuCoSimulation`)."""
    file = _resolve(tbl.get("path"), f"{path}.path", ctx)
    md, _ = _read(file)
    if not md.fmiVersion.startswith("2."):
        raise ctx.error(f"{path}.path", f"an FMI {md.fmiVersion} FMU; the FMU plant reads FMI 2.0")
    interface = tbl.get("interface", "model-exchange" if md.modelExchange is not None else "co-simulation")
    if interface not in INTERFACES:
        raise ctx.error(f"{path}.interface", f"must be one of {', '.join(INTERFACES)}, got {interface!r}")
    cosim = interface == "co-simulation"
    if (md.coSimulation if cosim else md.modelExchange) is None:
        raise ctx.error(f"{path}.interface", f"the FMU has no {interface} interface")
    if not isinstance(tbl.get("ignore_events", False), bool):
        raise ctx.error(f"{path}.ignore_events", f"must be true or false, got {tbl['ignore_events']!r}")
    if cosim and "ignore_events" in tbl:
        raise ctx.error(f"{path}.ignore_events", "applies to model exchange only: a co-simulation FMU handles its "
                                                 "events inside fmi2DoStep")
    if not cosim and md.numberOfEventIndicators and not tbl.get("ignore_events", False):
        raise ctx.error(f"{path}.ignore_events", f"the FMU declares {md.numberOfEventIndicators} event indicator(s); the loop's "
                        "fixed-step RK4 does not locate events: set ignore_events = true to integrate it as the "
                        "core integrates its own switching models (friction signs switch between stages)")
    if cosim:
        by_state, order = _co_simulation_states(md, tbl, path, ctx), None
    else:
        by_state, order = _model_exchange_states(md, tbl, path, ctx)
    n = len(by_state)

    if "input" not in tbl:
        inputs = [v.name for v in md.modelVariables if v.causality == "input"]
        raise ctx.error(f"{path}.input", f"missing; the FMU's inputs: {', '.join(inputs) or 'none'}")
    u_var = _variable(md, tbl["input"], f"{path}.input", ctx, ("input",), "inputs")
    d_var = None
    if "disturbance" in tbl:
        d_var = _variable(md, tbl["disturbance"], f"{path}.disturbance", ctx, ("input",), "inputs")
        if d_var is u_var:
            raise ctx.error(f"{path}.disturbance", f"{d_var.name!r} is already the input u")

    params = []
    ptable = table(tbl, f"{path}.parameters", ctx)
    variables = {v.name: v for v in md.modelVariables}
    for name, value in ptable.items():
        key = f"{path}.parameters.{name}"
        var = variables.get(name)
        if var is None or var.causality != "parameter":
            known = sorted(v.name for v in md.modelVariables if v.causality == "parameter")
            raise ctx.error(key, f"not a parameter of the FMU; its parameters: {', '.join(known) or 'none'}")
        if var.type not in ("Real", "Integer", "Boolean"):
            raise ctx.error(key, f"a {var.type} parameter; the FMU plant sets Real, Integer and Boolean ones")
        if var.type == "Boolean":
            if not isinstance(value, bool):
                raise ctx.error(key, f"must be true or false, got {value!r}")
            v = float(value)
        else:
            v = number(key, value, ctx)
            if var.type == "Integer" and v != int(v):
                raise ctx.error(key, f"an Integer parameter, got {v:g}")
        params.append((var.valueReference, var.type, v))

    tracked = _indices(tbl, "tracked", n, [0, 1] if n >= 2 else [0], ctx, path)
    if not tracked:
        raise ctx.error(f"{path}.tracked", "must name at least one state")
    angles = _indices(tbl, "angles", n, [], ctx, path)
    bounds = _bounds(tbl, n, ctx, path)
    names = _names(tbl, "state_names", n, ctx, path) or [v.description or v.name for v in by_state]
    units = _names(tbl, "state_units", n, ctx, path) or [_unit(v) for v in by_state]
    roles = _names(tbl, "roles", n, ctx, path)
    if roles is None:
        roles = [""] * n
        for k, i in enumerate(tracked[:2]):
            roles[i] = (POSITION, VELOCITY)[k]
    for k, r in enumerate(roles):
        if r not in ROLES:
            raise ctx.error(f"{path}.roles[{k}]", f"must be one of 'position', 'velocity' or '', got {r!r}")
    for key, default in (("input_name", u_var.description or u_var.name), ("input_unit", _unit(u_var))):
        if not isinstance(tbl.get(key, default), str):
            raise ctx.error(f"{path}.{key}", f"must be a string, got {tbl[key]!r}")
    d_vr = None if d_var is None else d_var.valueReference
    if cosim:
        step = FmuCoSimulation(str(file), [v.valueReference for v in by_state], u_var.valueReference, d_vr, params,
                               path, ctx.source)
        callbacks = {"f": step.derivative, "advance": step}
    else:
        callbacks = {"f": FmuModel(str(file), order, u_var.valueReference, d_vr, params, path, ctx.source)}
    facts = {"tracked": tracked, "bounds": bounds, "state_names": names, "state_units": units, "wrapped": angles,
             "input_name": tbl.get("input_name", u_var.description or u_var.name), "input_unit": tbl.get("input_unit", _unit(u_var))}
    plant = call_core(_core.PythonPlant, {**callbacks, "dim": n, **facts}, path, ctx)
    return PlantBuild(plant, "fmu", roles)

