"""C and FMU export: the paper's controller as C99 sources and as a co-simulation FMU, the FMU driven
with fmpy on the errors of a simulated run and checked against the core.

Needs a C compiler (cc, gcc or clang) and the fmu extra (`python3 -m pip install ".[fmu]"`: fmpy).

    python examples/export_c_fmu.py [OUT]   # writes OUT/export/ (pend.h, pend.c, pend.fmu) and OUT/export_c_fmu.png
"""

import sys
from pathlib import Path

import matplotlib
import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import adaptfuzz  # noqa: E402
from adaptfuzz.export.c import export_c  # noqa: E402
from adaptfuzz.export.fmu import export_fmu  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/examples")
folder = out / "export"
folder.mkdir(parents=True, exist_ok=True)
exp = adaptfuzz.Experiment.load("paper").with_overrides({"simulation.t_end": 3.0, "metrics.steady_from": 1.0})
print(*export_c(exp, folder, prefix="pend"), sep="\n")                 # pend.h, pend.c
fmu = export_fmu(exp, folder, name="pend", inputs="error")             # inputs e1, e2; output u
print(fmu)

# the FMU on the errors the core's loop measured: u must be the core's u_cmd
r = adaptfuzz.simulate(exp)
md = read_model_description(str(fmu))
vr = {v.name: v.valueReference for v in md.modelVariables}
unzipped = extract(str(fmu), unzipdir=str((folder / "pend-unzipped").resolve()))   # fmpy wants an absolute folder
slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="pend")
slave.instantiate()
slave.setupExperiment(startTime=0.0)
slave.enterInitializationMode()
slave.exitInitializationMode()
ts = exp.built.settings.ts
u = []
for k, e in enumerate(r.e):
    slave.setReal([vr["e1"], vr["e2"]], [float(e[0]), float(e[1])])
    slave.doStep(currentCommunicationPoint=k * ts, communicationStepSize=ts)
    u.append(slave.getReal([vr["u"]])[0])
slave.terminate()
slave.freeInstance()
u = np.asarray(u)
print(f"largest |u_FMU - u_core| = {np.abs(u - r.u_cmd).max():.1e} N over {len(u)} periods")

fig, ax = plt.subplots(figsize=(8, 3.5))
ax.plot(r.t, r.u_cmd, lw=2.0, label="core (adaptfuzz.simulate)")
ax.plot(r.t, u, "--", lw=1.0, label="exported FMU (fmpy)")
ax.set_xlabel("time [s]")
ax.set_ylabel("controller output u [N]")
ax.set_title("the paper controller exported as an FMU, on the core's measured errors")
ax.grid(alpha=0.3)
ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
fig.tight_layout()
fig.savefig(out / "export_c_fmu.png", dpi=110)
print(out / "export_c_fmu.png")
