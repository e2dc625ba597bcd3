"""Monte Carlo robustness studies: a base experiment and N seeded draws of its uncertain parameters.

A study is the ``[montecarlo]`` table of an experiment file or of a separate study file::

    [montecarlo]
    runs = 200
    seed = 1
    vary_theta0_seed = true            # a fresh controller.seed (Theta-hat(0)) per run
    vary_noise_seed = true             # a fresh sensor.seed (measurement noise) per run
    [montecarlo.vary]
    "plant.mp" = { uniform = [0.05, 0.15] }
    "plant.friction.fc" = { scale_uniform = [0.5, 3.0] }     # times the base value
    "disturbance.parts[0].amplitude" = { normal = [0.5, 0.1] }

Run ``i`` draws each varied key from its own generator, seeded by
``SeedSequence(seed, spawn_key=(i, crc32(key)))`` (the ``crc32(key)``-th child of the ``i``-th child of
``SeedSequence(seed)``): a draw depends on (seed, run index, key) only, so a study can be resumed,
extended (more runs) or run in any order and gives the same rows, and adding a varied key leaves the
other keys' draws unchanged. Each draw is an Experiment (``with_overrides``, list items by index) and the runs go through
`adaptfuzz.simulate_many` in chunks; each finished chunk is committed to a SQLite database
(tables ``study`` and ``runs``), so an interruption loses nothing committed and a re-run skips the
finished run indices.
"""

from ...config.documents import DISTRIBUTIONS, SEED_KEYS
from ...config.studyfile import packaged_studies, read_document
from ..store import connect
from .driver import MAX_CHUNK, Progress, StudyInterrupted, run, saved_runs
from .study import Distribution, MonteCarlo, load
from .summary import QUANTILES, read_rows, study_criteria, summarize, summarize_db, summary_json

__all__ = ["DISTRIBUTIONS", "MonteCarlo", "Distribution", "Progress", "load", "packaged_studies", "read_document", "connect", "run",
           "read_rows", "summarize", "SEED_KEYS", "StudyInterrupted", "saved_runs", "summarize_db", "summary_json",
           "study_criteria", "QUANTILES", "MAX_CHUNK"]
