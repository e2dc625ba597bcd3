"""A MATLAB .fis file: read MATLAB's tipper, evaluate it as evalfis does, convert it to fuzzylite's
.fll, and plot its sets and control surface.

    python examples/matlab_fis.py [OUT]   # writes OUT/matlab_fis/ (tipper.fll and the figures)
"""

import sys
from pathlib import Path

from adaptfuzz import io
from adaptfuzz.plotting.fuzzy import plot_system

tipper = io.read_fis(Path(__file__).with_name("tipper.fis"))        # MATLAB's evalfis semantics
print(tipper.evaluate([[3.0, 8.0], [9.0, 1.0]]))                      # (rows, inputs) -> (rows, outputs)

out = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/examples") / "matlab_fis"
out.mkdir(parents=True, exist_ok=True)
io.write_fll(tipper, out / "tipper.fll")
print(out / "tipper.fll")
print(*plot_system(tipper, out, points=41), sep="\n")                 # sets, surface, rule viewer, coverage
