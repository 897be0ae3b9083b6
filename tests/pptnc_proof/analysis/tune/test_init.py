"""The tune package's public API is the driver's and the target's."""

import pptnc_proof.analysis.tune as tune_package
from pptnc_proof.analysis.tune import driver, target


def test_public_names_are_those_of_their_modules():
    """prepare/tune/TuneSetup/TuneResult come from the driver, Target/parse_target from the target module."""
    assert tune_package.prepare is driver.prepare and tune_package.tune is driver.tune
    assert tune_package.TuneResult is driver.TuneResult and tune_package.parse_target is target.parse_target
    assert set(tune_package.__all__) == {"prepare", "tune", "TuneSetup", "TuneResult", "Target", "parse_target"}
