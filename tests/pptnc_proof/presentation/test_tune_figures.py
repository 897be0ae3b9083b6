"""The trade-off figure draws the candidates, the front, the target and the chosen design."""

import math

from pptnc_proof.analysis.tune.target import parse_target
from pptnc_proof.presentation.tune_figures import front_figure


def test_front_figure_shows_what_it_says():
    """Finite candidates are points, diverged ones are counted in the title; front, target and choice are drawn."""
    history = {"generation": [0, 0, 1, 1, 1], "admissible": [True, True, True, False, True],
               "simulated": [True, True, True, False, True], "error": [1e-2, 1e-3, math.inf, math.nan, 5e-4],
               "saturated": [0.2, 0.05, 1.0, math.nan, 0.1], "theorem1_settling_bound": [1.7, 1.7, 1.7, 1.7, 1.7]}
    fig = front_figure(history, [4, 1], parse_target("max-error-after-Tc=2e-3"), chosen=1, title="t")
    ax = fig.axes[0]
    labels = [line.get_label() for line in ax.get_lines()]
    assert "trade-off front" in labels and "chosen design" in labels and "the file's design" in labels
    assert any(label.startswith("target 0.002") for label in labels)
    assert ax.collections[0].get_offsets().shape == (3, 2)   # the diverged one is not drawn
    assert "4 simulated candidates (1 diverged, not drawn)" in ax.get_title() and ax.get_xscale() == "log"
    assert len(fig.axes) == 1                                 # one settling time: no colour bar
