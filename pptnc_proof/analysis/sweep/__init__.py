"""Campaigns: parameter grids × initial-state Monte Carlo on Dask (``pptnc sweep``).

Modules, in data-flow order: :mod:`~pptnc_proof.analysis.sweep.grid` (``NAME=SPEC``
axes and points), :mod:`~pptnc_proof.analysis.sweep.verdict` (the checker's verdict
per point), :mod:`~pptnc_proof.analysis.sweep.tasks` (the pure Dask tasks),
:mod:`~pptnc_proof.analysis.sweep.summary` (per-state and per-point numbers),
:mod:`~pptnc_proof.analysis.sweep.campaign` (plan, run on dask.distributed, gather),
:mod:`~pptnc_proof.analysis.sweep.store` (fragments for resume, Parquet/CSV tables),
:mod:`~pptnc_proof.presentation.sweep_plots` (heatmaps and line plots).
"""

__all__ = []
