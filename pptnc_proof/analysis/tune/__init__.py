"""``pptnc tune``: controller gains that pass every level of ``pptnc check`` and meet a tracking target.

The pipeline, one module per job:

- :mod:`~pptnc_proof.analysis.tune.target` — the target ``max-error-after-Tc=VALUE`` (units accepted);
- :mod:`~pptnc_proof.analysis.tune.space` — the free parameters (log scale), their bounds, the keep floors
  that hold Theorem 1's α, β, γ;
- :mod:`~pptnc_proof.analysis.tune.screen` — the hypotheses and practical levels as hard constraints,
  checked before any simulation;
- :mod:`~pptnc_proof.analysis.tune.evaluate` — the empirical objective, a whole population scored in
  one vectorised run (per-member controller parameters), locally or on Dask;
- :mod:`~pptnc_proof.analysis.tune.search` — CMA-ES (pycma) generation by generation, resumable;
- :mod:`~pptnc_proof.analysis.tune.front` — the trade-off front;
- :mod:`~pptnc_proof.analysis.tune.verify` — rounding, the TOML file, the checker's ladder, re-simulation;
- :mod:`~pptnc_proof.analysis.tune.driver` — :func:`prepare` and :func:`tune`, the library call behind the
  command.

Every number the tuner reports is simulated evidence about the named
implementation (mode, control period, digital scheme) from the stated
starts, never a proof.
"""

from pptnc_proof.analysis.tune.driver import TuneResult, TuneSetup, prepare, tune
from pptnc_proof.analysis.tune.target import Target, parse_target

__all__ = ["prepare", "tune", "TuneSetup", "TuneResult", "Target", "parse_target"]
