"""pptnc-proof: verify the stability claims of the PPTNC controller.

Source: Sai, Xu & Zhang, "Adaptive practical predefined-time neural tracking
control for multi-joint uncertain robotic manipulators with input saturation",
Neural Computing and Applications 35:20423-20440 (2023).

The public API is flat (:mod:`pptnc_proof.api`), imported on first use so
that ``import pptnc_proof`` and ``pptnc --help`` stay fast::

    import pptnc_proof as pp
    k = pp.theorem_constants("paper-2dof-tuned")
    record = pp.simulate("paper-2dof-tuned", duration=5.0)
    proof = pp.prove("paper-2dof-tuned")

``__version__`` comes from the installed package's metadata (written once,
in ``pyproject.toml``).
"""

from pptnc_proof.version import __version__

__all__ = ["__version__", "load_scenario", "resolve_scenario", "theorem_constants", "check", "simulate", "audit",
           "prove", "fidelity", "compare", "tune", "sweep", "report", "scenario_bounds", "certified_constants",
           "theorem_formulas", "metrics", "end_effector_errors", "suggest", "error_figure", "end_effector_figure",
           "simulation_figures", "audit_figures", "lemmas", "theory"]

#: Packages reachable as ``pp.lemmas`` (the verified lemmas) and ``pp.theory`` (the formulas and the proof
#: checker, for the derivation notebooks), imported when first used.
_MODULES = {"lemmas": "lemmas", "theory": "pptnc_proof.theory"}
_API = frozenset(__all__) - {"__version__"} - set(_MODULES)


def __getattr__(name):
    """The public functions of :mod:`pptnc_proof.api` and the two packages, imported when first used."""
    if name in _API:
        from pptnc_proof import api

        return getattr(api, name)
    if name in _MODULES:
        import importlib

        module = importlib.import_module(_MODULES[name])
        if name == "theory":  # the subpackages the derivation notebooks use
            for sub in ("theorem", "law", "proof", "proof.steps", "proof.chain", "proof.symbolic"):
                importlib.import_module(f"pptnc_proof.theory.{sub}")
        return module
    raise AttributeError(f"module 'pptnc_proof' has no attribute {name!r}")


def __dir__():
    """The module's names, with the lazily imported public API."""
    return sorted(set(globals()) | _API)
