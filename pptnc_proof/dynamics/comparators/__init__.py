"""The six comparison controllers of the paper's Sect. 4.1, behind the PPTNC's interface.

``COMPARATORS`` maps a name to a factory ``factory(scenario, arm_nominal=None)``
returning a controller (``n``, ``n_states``, ``name``, ``initial_state``,
``derivative``, ``digital_step``) that :func:`pptnc_proof.dynamics.simulate.simulate`
runs in both modes. Model-free: ``pid`` (tuned on the scenario), ``arbfnn``
(ref. [48]), ``afbtc`` (ref. [49]), ``dafc`` (ref. [50]); model-based, with
the nominal model of :mod:`~pptnc_proof.dynamics.comparators.nominal`: ``sopsmc``
(ref. [30]) and ``sfsmc`` (ref. [51]). Each module's docstring cites its
source and marks what is reconstructed.
"""

from pptnc_proof.dynamics.comparators.afbtc import make_afbtc
from pptnc_proof.dynamics.comparators.arbfnn import make_arbfnn
from pptnc_proof.dynamics.comparators.dafc import make_dafc
from pptnc_proof.dynamics.comparators.pid import make_pid
from pptnc_proof.dynamics.comparators.sfsmc import make_sfsmc
from pptnc_proof.dynamics.comparators.sopsmc import make_sopsmc

__all__ = ["COMPARATORS", "MODEL_BASED"]

#: Name -> factory(scenario, arm_nominal=None), in the paper's order.
COMPARATORS = {
    "pid": make_pid,
    "arbfnn": make_arbfnn,
    "afbtc": make_afbtc,
    "dafc": make_dafc,
    "sopsmc": make_sopsmc,
    "sfsmc": make_sfsmc,
}

#: The comparators that use the nominal model.
MODEL_BASED = ("sopsmc", "sfsmc")
