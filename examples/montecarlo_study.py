"""A Monte Carlo study: your experiment under the packaged study's draws of pole mass, friction,
disturbances and Theta-hat(0), into SQLite, with the summary and the figures.

    python examples/montecarlo_study.py [OUT]   # writes OUT/montecarlo/ (montecarlo.db and the figures)
"""

import sys
from pathlib import Path

from adaptfuzz.metrics import units
from adaptfuzz.reports import montecarlo_figures
from adaptfuzz.studies import montecarlo

study = montecarlo.load(Path(__file__).with_name("own_experiment.toml"), study="paper-montecarlo", runs=100)
out = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/examples") / "montecarlo"
out.mkdir(parents=True, exist_ok=True)
db = out / "montecarlo.db"                       # re-running resumes: the rows already there are kept
montecarlo.run(study, db)
s = montecarlo.summarize_db(db, runs=study.runs)
q = s["quantiles"]["rms_e1_steady"]
print(f"{s['ok']} of {s['runs']} runs held; steady RMS |e1| 5/50/95 %: {q['5%']:.2e} / {q['50%']:.2e} / {q['95%']:.2e} rad")
_, rows = montecarlo.read_rows(db, runs=study.runs)
plant = study.base.built.plant
print(*montecarlo_figures(rows, out, title="own-experiment under paper-montecarlo", log_keys=study.log_keys,
                          units=units([plant.state_units[i] for i in plant.tracked], plant.input_unit)), sep="\n")
