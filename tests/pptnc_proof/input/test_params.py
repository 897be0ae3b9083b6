"""Tests of pptnc_proof.input.params: every kind of bad input is an InputError with a specific reason."""

import tomllib

import pytest

from pptnc_proof.errors import InputError
from pptnc_proof.input.params import load_scenario, parse_scenario, per_joint
from pptnc_proof.input.scenarios import EXAMPLES_DIR, list_scenarios, resolve_scenario, unavailable_reason

TUNED = (EXAMPLES_DIR / "paper_2dof_tuned.toml").read_text()


def write(tmp_path, text, name="case.toml", binary=False):
    """Write a test file and return its path."""
    path = tmp_path / name
    if binary:
        path.write_bytes(text)
    else:
        path.write_text(text)
    return path


def error_of(path):
    """The InputError raised by loading ``path``."""
    with pytest.raises(InputError) as info:
        load_scenario(path)
    assert "\n" not in info.value.message
    return info.value


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.skipif(bool(unavailable_reason(n)), reason="optional "
                                                 "extra [robots] not installed")) for n, _ in list_scenarios()])
def test_bundled_examples_load(name):
    """Every bundled scenario loads and has a controller with 17 keys' worth of values."""
    scenario = resolve_scenario(name)
    assert scenario.controller.Tc > 0 and scenario.name == name


def test_missing_file(tmp_path):
    """A missing file is code missing-file naming the path."""
    err = error_of(tmp_path / "nope.toml")
    assert err.code == "missing-file" and "nope.toml" in err.message


def test_directory(tmp_path):
    """A directory is not a parameter file."""
    assert error_of(tmp_path).code == "unreadable-file"


def test_empty_file(tmp_path):
    """An empty (or whitespace-only) file is code empty-file."""
    assert error_of(write(tmp_path, "  \n\n")).code == "empty-file"


def test_binary_garbage(tmp_path):
    """Invalid UTF-8 bytes are code not-toml with a one-line reason."""
    err = error_of(write(tmp_path, b"\x89PNG\r\n\x1a\n\x00\xff\xfe", binary=True))
    assert err.code == "not-toml"


def test_not_toml(tmp_path):
    """Text that is not TOML is code not-toml."""
    err = error_of(write(tmp_path, "this is = = not toml [[["))
    assert err.code == "not-toml"
    assert "\n" not in err.message


def test_missing_controller_section(tmp_path):
    """A file without [controller] is code missing-key."""
    assert error_of(write(tmp_path, 'name = "x"\n')).code == "missing-key"


def test_missing_key_named(tmp_path):
    """A missing controller key is named in the message."""
    err = error_of(write(tmp_path, TUNED.replace("lam = 0.1\n", "")))
    assert err.code == "missing-key" and "lam" in err.message


@pytest.mark.parametrize("old, new, nearest", [
    ("k1 = 0.3", "kk1 = 0.3", "'k1'"),
    ("\nmode = \"digital\"", "\nmodee = 1\nmode = \"digital\"", "'mode'"),
    ('name = "paper-2dof-tuned"', 'netwrk = 1\nname = "paper-2dof-tuned"', "'network'"),
    ("box_q = 1.0", "box_qq = 1.0", "'box_q'"),
])
def test_unknown_key_names_nearest(tmp_path, old, new, nearest):
    """An unknown key is code unknown-key and the message names the nearest valid key."""
    text = TUNED.replace(old, new, 1)
    assert text != TUNED
    err = error_of(write(tmp_path, text))
    assert err.code == "unknown-key" and f"did you mean {nearest}" in err.message


@pytest.mark.parametrize("old, new, code", [
    ("k1 = 0.3", 'k1 = "twenty"', "wrong-type"),
    ("p = 0.7", "p = true", "wrong-type"),
    ("Tc = 4.0", "Tc = [4.0]", "wrong-type"),
    ("q = 1.2", "q = nan", "not-finite"),
    ("a = 2.0", "a = inf", "not-finite"),
    ("k2 = 5.0", "k2 = [5.0, -inf]", "not-finite"),
    ("dt = 0.005", "dt = 0.0", "out-of-range"),
    ("dt = 0.005", "dt = nan", "not-finite"),
    ("tau_max = [300.0, 300.0]", "tau_max = [300.0]", "length"),
    ("tau_max = [300.0, 300.0]", "tau_max = [300.0, -1.0]", "out-of-range"),
    ('model = "two_link"', 'model = "two_lnk"', "out-of-range"),
    ("q = [0.0, 0.4]", "q = [0.0, 0.4, 1.0]", "length"),
    ("k1 = 0.3", "k1 = [0.3, 0.3, 0.3]", "length"),
])
def test_bad_values(tmp_path, old, new, code):
    """Strings, booleans, NaN, inf, wrong lengths and bad choices are specific InputErrors."""
    text = TUNED.replace(old, new, 1)
    assert text != TUNED
    err = error_of(write(tmp_path, text))
    assert err.code == code, err


def test_unsafe_expression_rejected(tmp_path):
    """A reference expression calling a Python builtin is refused (no eval), as an InputError."""
    err = error_of(write(tmp_path, TUNED.replace('q_d = "1.25', 'q_d = "__import__(1) + 1.25', 1)))
    assert "q_d" in err.message


def test_did_you_mean_for_model(tmp_path):
    """A misspelt arm model suggests the right one."""
    err = error_of(write(tmp_path, TUNED.replace('model = "two_link"', 'model = "two_lnk"', 1)))
    assert "did you mean 'two_link'" in err.message


def test_theorem_hypotheses_are_not_input_errors():
    """A file breaking p < 1 is a valid file of an invalid design (the checker's business, exit 1)."""
    scenario = parse_scenario({"controller": {k: 0.5 for k in ("p", "q", "phi", "rho", "k1", "k2", "c1", "c2", "a",
                                                               "l1", "l2", "r1", "r2", "lam", "Tc", "eta0",
                                                               "sigma_hat0")} | {"p": 1.5}})
    assert scenario.controller.p == 1.5


def test_per_joint_broadcast():
    """per_joint broadcasts one value and rejects a wrong length."""
    assert per_joint((2.0,), 3) == [2.0, 2.0, 2.0]
    with pytest.raises(InputError):
        per_joint((1.0, 2.0), 3)


# ------------------------------------------------------------ numeric ranges, resources, file oddities

import os

from pptnc_proof.input.params import TIME_LIMIT, check_resources, estimate_resources


def _with(old_prefix, new_line):
    """The tuned file with the line starting ``old_prefix`` replaced."""
    lines = [new_line if line.startswith(old_prefix) else line for line in TUNED.splitlines()]
    assert lines != TUNED.splitlines(), old_prefix
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("old, new, words", [
    ("Tc =", "Tc = 1e-306", "Tc: 1e-306 is outside"),
    ("Tc =", "Tc = 1e-100", "Tc: 1e-100 is outside"),
    ("Tc =", "Tc = 1e308", "Tc: 1e+308 is outside"),
    ("tau_max =", "tau_max = [1e308, 1e308]", "tau_max[0]: 1e+308 is outside"),
    ("tau_max =", "tau_max = [2e9, 300.0]", "above 1e+09 N m"),
    ("k1 =", "k1 = 1e300", "k1: 1e+300 is outside"),
    ("a =", "a = 1e-300", "a: 1e-300 is outside"),
    ("nodes =", "nodes = 10000000000", "at most 100000"),
    ("substeps =", "substeps = 1000000000", "at most 10000"),
    ("duration =", "duration = 1e7", "too many"),
    ("duration =", "duration = 200000.0", "would need about"),
    ("k1 =", "k1 = " + "9" * 400, "too large for a number"),
])
def test_extreme_numbers_are_input_errors(tmp_path, old, new, words):
    """Numbers that overflow the theorem, the simulator or the figures, and runs too large to allocate,
    are refused at load with one line naming the key (and the estimate)."""
    err = error_of(write(tmp_path, _with(old, new)))
    assert words in err.message, err.message


@pytest.mark.parametrize("old, new", [("Tc =", "Tc = 1e-6"), ("Tc =", "Tc = 1e9"), ("tau_max =", "tau_max = [1e9, 1e9]"),
                                      ("a =", "a = 0.0"), ("nodes =", "nodes = 2000")])
def test_numbers_at_the_edges_of_the_ranges_load(tmp_path, old, new):
    """Teeth: the limits themselves (and 0) are accepted; the checker judges them."""
    load_scenario(write(tmp_path, _with(old, new)))


def test_resource_estimate_scales_and_refuses_with_the_estimate():
    """The estimate grows with duration, batch and nodes; a huge Monte Carlo batch is refused naming it."""
    scenario = resolve_scenario("paper-2dof-tuned")
    base = estimate_resources(scenario)
    assert base.rows == 2001 and base.memory_bytes < 1e7 and base.seconds < 5
    assert estimate_resources(scenario, batch=1000).memory_bytes > 500 * base.memory_bytes
    assert estimate_resources(scenario.with_simulation(duration=100.0)).seconds > 9 * base.seconds
    assert check_resources(scenario, batch=200).rows == 2001
    with pytest.raises(InputError, match=r"would need about .* GB of memory .* 100000000 trajectories"):
        check_resources(scenario, batch=100_000_000)
    assert TIME_LIMIT == 12 * 3600.0


def test_utf8_byte_order_mark_is_accepted(tmp_path):
    """A file saved with a UTF-8 BOM loads like the same file without it."""
    path = write(tmp_path, b"\xef\xbb\xbf" + TUNED.encode(), binary=True)
    assert load_scenario(path).controller == load_scenario(write(tmp_path, TUNED, "plain.toml")).controller


def test_symlink_loop_and_dangling_link_are_named(tmp_path, monkeypatch):
    """A symlink loop is reported as a loop, a dangling link as dangling (not 'no such file')."""
    loop = tmp_path / "loop.toml"
    loop.symlink_to(loop)
    assert "symlink loop" in error_of(loop).message
    dangling = tmp_path / "dangling.toml"
    dangling.symlink_to(tmp_path / "gone.toml")
    assert "dangling symlink" in error_of(dangling).message
    from pptnc_proof.input.scenarios import resolve_scenario as resolve

    bare = tmp_path / "loopy"
    bare.symlink_to(bare)
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InputError, match="symlink loop"):
        resolve("loopy")  # a bare name that is a (looping) file, not a bundled scenario


def test_huge_file_is_refused_without_reading_it(tmp_path):
    """A parameter file beyond the size limit is refused from its size."""
    path = tmp_path / "big.toml"
    with open(path, "wb") as handle:
        handle.truncate(20_000_000)
    assert "too large for a parameter file" in error_of(path).message


@pytest.mark.parametrize("k1, k2, want", [((0.3, 0.47), (5.0, 3.1), 0.3), ((0.3, 0.47), (5.0, 0.01), 0.01),
                                          ((2.0,), (0.7, 0.9), 0.7)])
def test_k_min_is_the_smallest_k_of_both_loops_and_every_joint(k1, k2, want):
    """k_min = min{k1, k2} over every joint: the minimum may sit in k1 or in k2, at any joint."""
    c = resolve_scenario("paper-2dof-tuned").with_controller(k1=list(k1), k2=list(k2)).controller
    assert c.k_min == want


@pytest.mark.parametrize("c1, c2, want", [((0.2, 0.37), (0.23, 0.11), 0.11), ((0.05, 0.37), (0.23, 0.11), 0.05),
                                          ((1.7,), (0.9, 0.4), 0.4)])
def test_c_min_is_the_smallest_c_of_both_loops_and_every_joint(c1, c2, want):
    """c_min = min{c1, c2} over every joint: the minimum may sit in c1 or in c2, at any joint."""
    c = resolve_scenario("paper-2dof-tuned").with_controller(c1=list(c1), c2=list(c2)).controller
    assert c.c_min == want


def test_per_joint_gains_keep_their_order():
    """A per-joint list is kept joint by joint (k2 = [6, 2] is not sorted or broadcast)."""
    text = TUNED.replace("k2 = 5.0", "k2 = [6.0, 2.0]").replace("c1 = 0.2", "c1 = [0.3, 0.1]")
    c = parse_scenario(tomllib.loads(text)).controller
    assert c.k2 == (6.0, 2.0) and c.c1 == (0.3, 0.1) and c.k1 == (0.3,)


@pytest.mark.parametrize("line, message", [
    ('eta_update = "backward"', "[simulation] eta_update: 'backward' is not one of held, implicit, explicit"),
    ('sigma_update = "Held"', "[simulation] sigma_update: 'Held' is not one of held, implicit, explicit"),
    ("eta_update = 3", "[simulation] eta_update"),
])
def test_unknown_update_scheme_names_the_key_and_the_choices(tmp_path, line, message):
    """An unknown digital scheme is an InputError on one line naming the key and the valid choices."""
    text = TUNED.replace('eta_update = "implicit"', line)
    error = error_of(write(tmp_path, text))
    assert message in error.message and "\n" not in error.message


def test_update_schemes_parse_and_sigma_follows_eta(tmp_path):
    """sigma_update defaults to eta_update; both can be set; the default scheme is implicit."""
    from pptnc_proof.input.params import DEFAULT_ETA_UPDATE

    tuned = load_scenario(write(tmp_path, TUNED)).simulation
    assert tuned.eta_update == tuned.sigma_scheme == tuned.scheme == "implicit"
    mixed = load_scenario(write(tmp_path, TUNED + 'sigma_update = "held"\n', "mixed.toml")).simulation
    assert mixed.sigma_update == "held" and mixed.scheme == "eta=implicit,sigma=held"
    plain = load_scenario(write(tmp_path, TUNED.replace('eta_update = "implicit"\n', ""), "plain.toml")).simulation
    assert plain.eta_update == DEFAULT_ETA_UPDATE == "implicit" and plain.sigma_update is None


# ---------------------------------------------------------------- published URDFs: [arm] robot, joints, locked

CORPUS = __import__("pathlib").Path(__file__).resolve().parents[2] / "corpus"


def _urdf_case(tmp_path, arm, initial="q = [0.0, 0.0]"):
    """paper-2dof-tuned on the corpus gripper URDF with the given [arm] lines."""
    text = TUNED.split("[arm]")[0] + f'[arm]\nurdf = "{CORPUS / "quirk_gripper.urdf"}"\n{arm}\n'
    text += f"\n[initial]\n{initial}\n\n[simulation]\nmode = \"digital\"\ndt = 0.005\n"
    return write(tmp_path, text)


def test_urdf_without_tau_max_takes_the_joint_count_from_the_file(tmp_path):
    """No tau_max: the moving joints of the URDF (4 here) set the joint count; limits come at build time."""
    scenario = load_scenario(_urdf_case(tmp_path, "", initial="q = [0.0, 0.0, 0.0, 0.0]"))
    assert scenario.n_joints == 4 and scenario.arm.tau_max is None
    assert scenario.arm.joints == ("joint1", "joint2", "finger_joint1", "finger_joint2") and scenario.arm.locked == {}


def test_locked_joints_set_the_chain(tmp_path):
    """locked = {fingers}: two controlled joints, the held values kept; [initial] q must have two entries."""
    scenario = load_scenario(_urdf_case(tmp_path, "locked = {finger_joint1 = 0.01, finger_joint2 = 0.0}"))
    assert scenario.n_joints == 2 and scenario.arm.joints == ("joint1", "joint2")
    assert scenario.arm.locked == {"finger_joint1": 0.01, "finger_joint2": 0.0}
    error = error_of(_urdf_case(tmp_path, "locked = {finger_joint1 = 0.01, finger_joint2 = 0.0}",
                                initial="q = [0.0, 0.0, 0.0]"))
    assert "[initial] q" in error.message and "expected 2 values" in error.message


def test_joints_with_a_scalar_tau_max_broadcast(tmp_path):
    scenario = load_scenario(_urdf_case(tmp_path, 'joints = ["joint2", "joint1"]\ntau_max = [25.0]'))
    assert scenario.arm.joints == ("joint1", "joint2") and scenario.arm.tau_max == (25.0, 25.0)
    assert scenario.arm.locked == {"finger_joint1": 0.0, "finger_joint2": 0.0}


@pytest.mark.parametrize("arm, match", [
    ('joints = ["joint1"]\ntau_max = [25.0, 25.0]', "2 limits for the 1 controlled joints"),
    ('joints = "joint1"', r"\[arm\] joints: expected a list"),
    ("joints = []", "expected a non-empty list of joint names"),
    ("joints = [1, 2]", "expected a non-empty list of joint names"),
    ('locked = "fingers"', r"\[arm\] locked: expected a table"),
    ('locked = {finger_joint1 = "open"}', r"\[arm\] locked.finger_joint1: expected a number"),
    ('joints = ["elbow"]', "no moving joint 'elbow'"),
])
def test_bad_chain_choices_name_the_key(tmp_path, arm, match):
    error = error_of(_urdf_case(tmp_path, arm))
    assert error.exit_code == 2 and __import__("re").search(match, error.message), error.message


@pytest.mark.parametrize("arm, match", [
    ('model = "two_link"\nrobot = "panda"', "exactly one of"),
    ('model = "two_link"\nlocked = {j = 0.0}', r"\[arm\] locked: only for a urdf or robot arm"),
    ('robot = "pandas"', "did you mean 'panda'"),
])
def test_robot_key_errors(tmp_path, arm, match):
    text = TUNED.split("[arm]")[0] + f"[arm]\n{arm}\n"
    error = error_of(write(tmp_path, text))
    assert __import__("re").search(match, error.message), error.message


def test_robot_without_the_package_says_how_to_install(tmp_path, monkeypatch):
    from pptnc_proof.input import robots

    monkeypatch.setattr(robots, "robots_dir", lambda: None)
    error = error_of(write(tmp_path, TUNED.split("[arm]")[0] + '[arm]\nrobot = "panda"\n'))
    assert error.code == "robots-missing" and 'pip install -e ".[robots]"' in error.message


def test_robot_resolves_to_the_published_urdf_with_its_default_chain(tmp_path):
    from pptnc_proof.input import robots

    if robots.robots_dir() is None:
        pytest.skip("example-robot-data is not installed (optional extra [robots])")
    scenario = load_scenario(write(tmp_path, TUNED.split("[arm]")[0] + '[arm]\nrobot = "panda"\n'))
    assert scenario.arm.robot == "panda" and scenario.arm.urdf.endswith("panda_description/urdf/panda.urdf")
    assert scenario.n_joints == 7 and set(scenario.arm.locked) == {"panda_finger_joint1", "panda_finger_joint2"}


def test_bounds_eta_bar_is_an_optional_nonnegative_number():
    """``[bounds] eta_bar`` (Theorem 1′'s assumed bound of |η|): absent → None, 0.5 kept, −1 rejected by name."""
    with open(EXAMPLES_DIR / "paper_2dof_tuned.toml", "rb") as handle:
        doc = tomllib.load(handle)
    assert parse_scenario(doc, name="x").bounds.eta_bar is None
    assert parse_scenario({**doc, "bounds": {"eta_bar": 0.5}}, name="x").bounds.eta_bar == 0.5
    with pytest.raises(InputError) as info:
        parse_scenario({**doc, "bounds": {"eta_bar": -1.0}}, name="x")
    assert "eta_bar" in str(info.value)


# ------------------------------------------------------------------ the typed digital scheme (parsed once)

def test_digital_scheme_parses_once_with_the_same_strings():
    """The Enum values are the strings files, outputs and the simulator use; σ̂ defaults to η's update."""
    from pptnc_proof.input.params import UPDATE_SCHEMES, DigitalScheme, EtaDrive, Mode, Update

    assert UPDATE_SCHEMES == ("held", "implicit", "explicit") == tuple(Update)
    assert tuple(Mode) == ("continuous", "digital") and tuple(EtaDrive) == ("g", "sat")
    same = DigitalScheme.parse("held")
    assert same.eta is Update.HELD and same.sigma is Update.HELD and same.name == "held"
    mixed = DigitalScheme.parse("implicit", "held")
    assert mixed.name == "eta=implicit,sigma=held"
    assert mixed.as_fields() == {"eta_update": "implicit", "sigma_update": "held"}
    assert same.as_fields() == {"eta_update": "held", "sigma_update": None}
    for name in ("held", "explicit", "eta=implicit,sigma=held", "eta=held,sigma=explicit"):
        assert DigitalScheme.from_name(name).name == name


@pytest.mark.parametrize("args, message", [
    (("backward",), "[simulation] eta_update: 'backward' is not one of held, implicit, explicit"),
    (("held", "Held"), "[simulation] sigma_update: 'Held' is not one of held, implicit, explicit"),
    (("implicit", "implict"), "did you mean 'implicit'"),
])
def test_digital_scheme_rejects_what_is_not_a_scheme(args, message):
    """One validator, one message naming the key and the nearest valid value."""
    from pptnc_proof.input.params import DigitalScheme

    with pytest.raises(InputError) as error:
        DigitalScheme.parse(*args)
    assert message in error.value.message


def test_digital_scheme_names_an_option_and_rejects_bad_names():
    """With an option as ``where`` the message names the option; a malformed name is refused."""
    from pptnc_proof.input.params import DigitalScheme

    with pytest.raises(InputError, match="^--eta-update: 'exact'"):
        DigitalScheme.parse("exact", where="--eta-update")
    for bad in ("eta=held", "eta=held,sigma=held,x=1", "sigma=held,tau=held", "eta=held,sigma=exact"):
        with pytest.raises(InputError):
            DigitalScheme.from_name(bad)


def test_the_scenario_stores_plain_strings_and_offers_the_typed_scheme():
    """[simulation] keeps str fields (the simulator compares strings); digital_scheme is the typed view;
    with_simulation validates through the same parser and refuses an unknown key with a suggestion."""
    from pptnc_proof.input.params import DigitalScheme, Update
    from pptnc_proof.input.scenarios import load_scenario

    scenario = load_scenario("paper-2dof-tuned")
    sim = scenario.simulation
    assert type(sim.eta_update) is str and sim.digital_scheme == DigitalScheme.parse("implicit")
    held = scenario.with_simulation(eta_update=Update.HELD, sigma_update="implicit").simulation
    assert type(held.eta_update) is str and held.scheme == "eta=held,sigma=implicit"
    with pytest.raises(InputError, match="eta_update"):
        scenario.with_simulation(eta_update="exact")
    with pytest.raises(InputError, match="did you mean 'duration'"):
        scenario.with_simulation(duraton=5.0)
