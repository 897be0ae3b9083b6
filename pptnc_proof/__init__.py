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
           "prove", "fidelity", "compare", "tune", "sweep", "report"]

_API = frozenset(__all__) - {"__version__"}


def __getattr__(name):
    """The public functions of :mod:`pptnc_proof.api`, imported when first used."""
    if name in _API:
        from pptnc_proof import api

        return getattr(api, name)
    raise AttributeError(f"module 'pptnc_proof' has no attribute {name!r}")


def __dir__():
    """The module's names, with the lazily imported public API."""
    return sorted(set(globals()) | _API)
