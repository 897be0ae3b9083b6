"""The trade-off front: non-dominated rows, all objectives minimised."""

import numpy as np

from pptnc_proof.analysis.tune.front import front_rows, pareto_front


def test_pareto_front_keeps_exactly_the_non_dominated_points():
    """Dominated, duplicate and non-finite rows are left out; the front is sorted by the first objective."""
    points = np.array([[1.0, 5.0, 1.0], [2.0, 2.0, 1.0], [3.0, 1.0, 1.0], [2.5, 2.5, 1.0],  # 3 dominated by 1
                       [2.0, 2.0, 1.0], [np.inf, 0.0, 1.0], [0.5, 9.0, 2.0], [4.0, 0.5, 0.5]])
    assert pareto_front(points).tolist() == [6, 0, 1, 2, 7]
    assert pareto_front(np.zeros((0, 3))).size == 0


def test_front_rows_use_simulated_admissible_history_rows():
    """Rejected or unsimulated rows are never on the front, whatever their numbers."""
    history = {"generation": [0, 0, 0, 1], "admissible": [True, False, True, True],
               "simulated": [True, False, True, False], "error": [1e-3, 1e-9, 2e-3, 1e-9],
               "saturated": [0.1, 0.0, 0.05, 0.0], "theorem1_settling_bound": [1.7, 1.7, 1.7, 1.7]}
    assert front_rows(history) == [0, 2]
