"""Figures of a run draw the record's own signals: the chosen trajectory, each joint in its own panel, the
limits and T_c where they belong. Checked on a hand-made record whose every signal, member and joint differ."""

import numpy as np
import pytest

from pptnc_proof.dynamics.record import SIGNALS, SimulationRecord
from pptnc_proof.presentation import figures

T, B, N = 7, 2, 4


def _record(n=N):
    """Signals filled with distinct numbers: value = signal code + 10·member + joint + t/100."""
    t = np.linspace(0.0, 6.0, T)
    arrays = {}
    for code, key in enumerate(SIGNALS, start=1):
        member = np.arange(B)[None, :, None] * 10.0
        joint = np.arange(n)[None, None, :] * 1.0
        arrays[key] = code * 100.0 + member + joint + t[:, None, None] / 100.0
    arrays["psi_norm2"] = np.broadcast_to(arrays["psi_norm2"][:, :, :1], (T, B, n)).copy()
    return SimulationRecord(t=t, scenario="hand", mode="digital", dt=0.005, Tc=4.0,
                            tau_max=np.array([300.0, 210.0, 90.0, 45.0])[:n], duration=6.0, **arrays)


def _visible(fig):
    return [ax for ax in fig.axes if ax.get_visible()]


def _ydata(ax):
    return [np.asarray(line.get_ydata(), dtype=float) for line in ax.get_lines()]


def test_tracking_draws_q_and_q_d_of_the_chosen_member_per_joint():
    """One panel per joint; panel i shows q_d[:, b, i] and q[:, b, i] of member b (here b = 1)."""
    rec = _record()
    fig = figures.tracking_figure(rec, b=1)
    axes = _visible(fig)
    assert len(axes) == N
    for i, ax in enumerate(axes):
        lines = _ydata(ax)
        np.testing.assert_array_equal(lines[0], rec.q_d[:, 1, i])
        np.testing.assert_array_equal(lines[1], rec.q[:, 1, i])


def test_error_figure_marks_tc():
    """Panel i shows e1[:, b, i] and a vertical line at T_c."""
    rec = _record()
    for i, ax in enumerate(_visible(figures.error_figure(rec))):
        lines = ax.get_lines()
        np.testing.assert_array_equal(lines[0].get_ydata(), rec.e1[:, 0, i])
        assert any(len(line.get_xdata()) == 2 and np.allclose(line.get_xdata(), [4.0, 4.0]) for line in lines)


def test_torque_figure_shows_each_joints_own_limits():
    """Panel i shows sat(τ)[:, b, i] with ±τ_max,i of that joint (not of joint 1)."""
    rec = _record()
    for i, ax in enumerate(_visible(figures.torque_figure(rec))):
        lines = _ydata(ax)
        np.testing.assert_array_equal(lines[0], rec.tau_sat[:, 0, i])
        levels = {float(y[0]) for y in lines[1:] if np.ptp(y) == 0}
        assert {rec.tau_max[i], -rec.tau_max[i]} <= levels


def test_sigma_hat_and_psi_figures():
    """σ̂ per joint; ‖Ψ‖ = sqrt(psi_norm2) (one panel, the same Z for every joint)."""
    rec = _record()
    for i, ax in enumerate(_visible(figures.sigma_hat_figure(rec, b=1))):
        np.testing.assert_array_equal(_ydata(ax)[0], rec.sigma_hat[:, 1, i])
    (ax,) = _visible(figures.psi_figure(rec))
    np.testing.assert_allclose(_ydata(ax)[0], np.sqrt(rec.psi_norm2[:, 0, 0]))


def test_network_figure_pairs_f_with_the_network_term_per_joint():
    """Panel i shows F[:, i] and the network term σ̂ s2‖Ψ‖²/(2a²) of joint i."""
    rec = _record()
    F = np.arange(T * N, dtype=float).reshape(T, N)
    for i, ax in enumerate(_visible(figures.network_figure(rec, F, b=1))):
        lines = _ydata(ax)
        np.testing.assert_array_equal(lines[0], F[:, i])
        np.testing.assert_array_equal(lines[1], rec.network_term[:, 1, i])


def test_layout_one_column_up_to_three_joints():
    """Up to 3 joints: one column (n axes); more: three columns with the spare panels hidden."""
    assert len(figures.tracking_figure(_record(3)).axes) == 3
    fig = figures.tracking_figure(_record(4))
    assert len(fig.axes) == 6 and len(_visible(fig)) == 4


def test_simulation_figures_adds_network_and_end_effector_only_when_given():
    """Without an arm: the five run figures; with end-effector errors: that figure too."""
    rec = _record()
    assert set(figures.simulation_figures(rec)) == {"tracking", "errors", "torques", "sigma_hat", "psi_norm"}
    ee = {"position_error": np.zeros((T, 3)), "attitude_error_deg": np.ones((T, 3))}
    out = figures.simulation_figures(rec, ee_errors=ee)
    assert "end_effector" in out and "network" not in out
    top, bottom = out["end_effector"].axes
    np.testing.assert_array_equal(_ydata(bottom)[0], np.ones(T))


def test_true_f_is_29_for_the_chosen_member():
    """true_F(record, arm, b) = f − ÿ_d − ξ̇1 + e1 of member b, with f_i = −M_ii⁻¹(Σ_{j≠i} M_ij q̈_j + (Cq̇)_i + G_i)
    computed here from the arm; member 1 differs from member 0."""
    from pptnc_proof.dynamics.plant import resolve
    from pptnc_proof.dynamics.simulate import simulate
    from pptnc_proof.input.scenarios import resolve_scenario

    plant = resolve(resolve_scenario("paper-2dof-tuned").with_simulation(duration=0.05))
    q0 = np.array([[0.0, 0.4], [0.3, -0.2]])
    rec = simulate(plant, batch_initial=(q0, np.zeros_like(q0)))
    arm, b = plant.arm, 1
    q, dq, ddq = rec.q[:, b], rec.dq[:, b], rec.ddq[:, b]
    M, cdq, G = arm.mass_matrix(q), arm.coriolis_times_dq(q, dq), arm.gravity(q)
    f = np.empty_like(q)
    for i in range(2):
        other = sum(M[:, i, j] * ddq[:, j] for j in range(2) if j != i)
        f[:, i] = -(other + cdq[:, i] + G[:, i]) / M[:, i, i]
    want = f - rec.ddq_d[:, b] - rec.xi1_dot[:, b] + rec.e1[:, b]
    np.testing.assert_allclose(figures.true_F(rec, arm, b=b), want, rtol=1e-9, atol=1e-9)
    assert not np.allclose(figures.true_F(rec, arm, b=0), want)


def test_ripple_amplitude_measures_the_chattering_after_the_start():
    """A 2 N·m square-wave chatter on a slow ramp after t = 1 s gives ±2 N·m; before the start it does not count;
    a smooth signal gives about 0."""
    t = np.arange(0.0, 3.0, 0.005)
    chatter = np.where(np.arange(t.size) % 2 == 0, 2.0, -2.0) * (t >= 1.0)
    ramp = 5.0 * t
    assert figures.ripple_amplitude(t, ramp + chatter, 1.2) == pytest.approx(2.0, rel=0.05)
    assert figures.ripple_amplitude(t, ramp + chatter, 1.2) > 10 * figures.ripple_amplitude(t, ramp, 1.2)
    assert figures.ripple_amplitude(t, ramp + 3.0 * chatter * (t < 1.0), 1.2) == pytest.approx(0.0, abs=1e-9)
    assert figures.ripple_amplitude(t, ramp, 10.0) is None


def test_robust_limits_ignore_a_single_spike():
    """One sample at 6e5 among values in [-3, 3] leaves the limits near [-3, 3] and says the axis is clipped."""
    values = np.sin(np.linspace(0, 20, 2001)) * 3.0
    spiked = values.copy()
    spiked[700] = 6e5
    bottom, top, clipped = figures.robust_limits(spiked, values)
    assert -4.0 < bottom < -2.9 and 2.9 < top < 4.0 and clipped
    assert figures.robust_limits(values)[2] is False and figures.robust_limits(np.array([np.nan])) is None


def test_print_ready_draws_at_the_printed_width_with_legible_text():
    """A 9 in figure printed 3.2 in wide is drawn 3.2 in wide; no text (titles, labels, ticks, legend) below 7.5 pt."""
    from matplotlib.text import Text

    fig = figures.torque_figure(_record())
    figures.print_ready(fig, 3.2)
    fig.canvas.draw() if hasattr(fig.canvas, "draw") else None
    assert fig.get_size_inches()[0] == pytest.approx(3.2)
    sizes = [text.get_fontsize() for text in fig.findobj(Text) if text.get_text()]
    assert sizes and min(sizes) >= 7.5


def test_torque_figure_states_the_ripple_after_tc():
    """Each panel states its torque ripple after T_c (a short ``±value`` note inside the panel, out of the layout,
    the title saying what it is and its unit); the first panel carries the legend."""
    rec = _record()
    figure = figures.torque_figure(rec)
    axes = _visible(figure)
    assert "ripple after $T_c$ (N·m)" in figure.get_suptitle()
    for i, ax in enumerate(axes):
        ripple = figures.ripple_amplitude(rec.t, rec.tau_sat[:, 0, i], rec.Tc)
        notes = [text for text in ax.texts if text.get_text().startswith("±")]
        assert len(notes) == 1 and notes[0].get_text() == f"±{ripple:.3g}" and not notes[0].get_in_layout()
    assert axes[0].get_legend() is not None


def test_new_figure_displays_as_png():
    """The package's figures carry _repr_png_ (Jupyter shows them without pyplot)."""
    fig = figures.new_figure(figsize=(2, 1))
    fig.subplots().plot([0, 1])
    assert fig._repr_png_().startswith(b"\x89PNG")


def test_a_nine_joint_network_grid_printed_in_a_column_keeps_its_layout():
    """The published nine-joint gains' F-vs-network grid (F spikes, so the "clipped" note appears in its panels),
    printed in a two-column report (3.2 in wide): at least PRINT_ROW_IN per row of panels, and the constrained
    layout is applied (matplotlib does not give up with collapsed axes, as it did when the note took part in the
    layout)."""
    import io
    import warnings

    from pptnc_proof.dynamics.plant import resolve
    from pptnc_proof.dynamics.simulate import simulate
    from pptnc_proof.input.scenarios import resolve_scenario

    plant = resolve(resolve_scenario("paper-9dof").with_simulation(duration=0.5))
    fig = figures.print_ready(figures.simulation_figures(simulate(plant), plant.arm)["network"], 3.2)
    assert fig.get_size_inches()[1] >= 3 * figures.PRINT_ROW_IN
    assert any("clipped" in text.get_text() for ax in fig.axes for text in ax.texts)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fig.savefig(io.BytesIO(), format="pdf", bbox_inches="tight")
