"""Reference trajectories: the paper's defaults, sympy derivatives, disturbances."""

import numpy as np
import pytest

from pptnc_proof.errors import InputError
from pptnc_proof.input.reference import Reference, reference_expressions
from pptnc_proof.input.scenarios import resolve_scenario


def test_paper_2dof_default_and_derivatives():
    """Sect. 4.1's q_d = 1.25 - 7/5 e^-t + 7/20 e^-4t and its exact first and second derivatives."""
    ref = Reference.from_scenario(resolve_scenario("paper-2dof"))
    t = np.array([0.0, 0.3, 2.0, 7.5])
    sample = ref.sample(t)
    expected = 1.25 - 1.4 * np.exp(-t) + 0.35 * np.exp(-4 * t)
    np.testing.assert_allclose(sample.q_d, np.column_stack([expected, expected]), rtol=1e-14)
    np.testing.assert_allclose(sample.dq_d[:, 0], 1.4 * np.exp(-t) - 1.4 * np.exp(-4 * t), rtol=1e-13,
                               atol=1e-15)
    np.testing.assert_allclose(sample.ddq_d[:, 1], -1.4 * np.exp(-t) + 5.6 * np.exp(-4 * t), rtol=1e-13)


def test_default_when_reference_absent():
    """Without [reference] the nine-joint arm gets Sect. 4.2's q_d = -4/5 + e^-t - e^-4t/4."""
    from dataclasses import replace

    from pptnc_proof.input.params import ReferenceSpec

    scenario = replace(resolve_scenario("paper-9dof"), reference=ReferenceSpec())
    sample = Reference.from_scenario(scenario).sample(1.0)
    assert sample.q_d.shape == (9,)
    np.testing.assert_allclose(sample.q_d, -0.8 + np.exp(-1.0) - 0.25 * np.exp(-4.0), rtol=1e-14)


def test_disturbance_and_constants_broadcast():
    """tau_d = (2 sin t, 2 cos t) of the 2dof files; constant expressions broadcast over a time grid."""
    ref = Reference.from_scenario(resolve_scenario("paper-2dof"))
    t = np.linspace(0, 3, 7)
    np.testing.assert_allclose(ref.disturbance(t), np.column_stack([2 * np.sin(t), 2 * np.cos(t)]), rtol=1e-14)
    constant = Reference(reference_expressions(["0.5", "t"], 2, "q_d"))
    sample = constant.sample(t)
    np.testing.assert_allclose(sample.q_d[:, 0], 0.5)
    np.testing.assert_allclose(sample.dq_d, np.column_stack([np.zeros_like(t), np.ones_like(t)]))
    np.testing.assert_allclose(constant.disturbance(t), 0.0)


def test_wrong_number_of_expressions():
    """A list of expressions whose length is neither 1 nor n is an InputError."""
    with pytest.raises(InputError, match="expected 1 or 3"):
        reference_expressions(["t", "t"], 3, "[reference] q_d")


def test_reference_notes_say_when_impulses_are_dropped():
    """A reference through Heaviside gets a note naming its key; the paper's smooth reference none."""
    from dataclasses import replace

    from pptnc_proof.input.params import ReferenceSpec
    from pptnc_proof.input.reference import reference_notes

    scenario = resolve_scenario("paper-2dof-tuned")
    assert reference_notes(scenario) == ()
    stepped = replace(scenario, reference=ReferenceSpec(q_d=("1.25 + 0.1*Heaviside(t - 5)",)))
    (note,) = reference_notes(stepped)
    assert note.startswith("[reference] q_d[0] = '1.25 + 0.1*Heaviside(t - 5)'") and "impulse" in note


def test_sanity_notes_flag_angles_beyond_a_turn_only():
    """box_q = 30 (degrees meant), a start at 7 rad and a reference reaching 90 rad are said, with the value in
    radians if degrees were meant; the bundled file's 1 rad box and 1.25 rad reference are not."""
    from dataclasses import replace

    from pptnc_proof.input.reference import sanity_notes
    from pptnc_proof.input.scenarios import resolve_scenario

    base = resolve_scenario("paper-2dof")
    assert sanity_notes(base) == ()
    notes = sanity_notes(replace(base, initial=replace(base.initial, box_q=30.0, q=(0.0, 7.0))))
    assert len(notes) == 2 and notes[0].startswith("[initial] box_q = 30 rad") and "write 0.5236" in notes[0]
    assert notes[1].startswith("[initial] q[1] = 7 rad")
    assert not sanity_notes(replace(base, initial=replace(base.initial, box_q=6.2)))  # just under 2π
    far = sanity_notes(replace(base, reference=replace(base.reference, q_d=("90*sin(t)", "0"))))
    assert len(far) == 1 and far[0].startswith("[reference] q_d[0] over the run reaches 90 rad")
