"""Fuzzing ``pptnc check``: random TOML documents and random expressions never crash it.

Each example is written to a file and checked through the CLI's entry point
(in process, as the console script runs it). The contract: the exit code is
0, 1 or 2; nothing but a ``SystemExit`` leaves :func:`pptnc_proof.cli.main`
(an uncaught exception is a traceback); an exit 2 prints one line on stderr;
and each example finishes within a generous hang guard.
"""

import json
import math
import time
import tomllib

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pptnc_proof.cli import main
from pptnc_proof.input.scenarios import EXAMPLES_DIR

BASE = tomllib.loads((EXAMPLES_DIR / "paper_2dof_tuned.toml").read_text())
HANG_GUARD = 60.0  # CPU seconds per example (not wall time: the machine may be shared); a check takes about one


def _toml_string(text):
    """A TOML basic string (control characters escaped, everything else literal)."""
    out = []
    for char in str(text):
        if char in '"\\':
            out.append("\\" + char)
        elif ord(char) < 0x20 or ord(char) == 0x7F:
            out.append(f"\\u{ord(char):04x}")
        else:
            out.append(char)
    return '"' + "".join(out) + '"'


def _toml_value(value):
    """One TOML value (inline tables for nested dicts)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return _toml_string(value)
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_toml_string(k)} = {_toml_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(type(value))


def to_toml(document):
    """A TOML text for a dict of top-level values and tables."""
    lines = [f"{_toml_string(k)} = {_toml_value(v)}" for k, v in document.items() if not isinstance(v, dict)]
    for key, table in document.items():
        if isinstance(table, dict):
            lines.append(f"[{_toml_string(key)}]")
            lines += [f"{_toml_string(k)} = {_toml_value(v)}" for k, v in table.items()]
    return "\n".join(lines) + "\n"


texts = st.text(alphabet=st.characters(blacklist_categories=("Cs",)), max_size=30)  # TOML has no lone surrogates
scalars = st.one_of(
    st.booleans(),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-320, 5e-324, 1e-306, 1e-100, 1e308, -1e308, 1e12, 1e-12]),
    texts,
)
values = st.one_of(scalars, st.lists(scalars, max_size=12), st.dictionaries(texts, scalars, max_size=3))

_ATOMS = ["t", "pi", "E", "1", "0", "2.5", "1e308", "1e-320", "10", "-t", "(t-5)", "x", "__import__", "'a'"]
_FUNCTIONS = ["sin", "cos", "tan", "exp", "log", "sqrt", "tanh", "asin", "acos", "atan", "abs", "sign",
              "Heaviside", "eval", "open"]
_OPERATORS = ["+", "-", "*", "/", "**", "^", "%", "//", "@", ","]


@st.composite
def expressions(draw, depth=0):
    """A random expression text: mostly the grammar, with hostile tokens mixed in."""
    if depth > 4 or draw(st.integers(0, 3)) == 0:
        return draw(st.sampled_from(_ATOMS))
    kind = draw(st.integers(0, 4))
    if kind == 0:
        return f"{draw(expressions(depth + 1))} {draw(st.sampled_from(_OPERATORS))} {draw(expressions(depth + 1))}"
    if kind == 1:
        args = ", ".join(draw(st.lists(expressions(depth + 1), min_size=0, max_size=2)))
        return f"{draw(st.sampled_from(_FUNCTIONS))}({args})"
    if kind == 2:
        return f"({draw(expressions(depth + 1))})"
    if kind == 3:
        return draw(st.sampled_from(["10**10**10", "t" + "+1" * 300, "-" * 200 + "t", "sin(" * 70 + "t" + ")" * 70,
                                     "1/0", "asin(2 + t)", "tan(t)", "exp(exp(exp(t)))"]))
    return draw(st.text(alphabet="t()+-*/^.0123456789 eE", max_size=40))


@st.composite
def documents(draw):
    """The tuned two-joint file with random keys replaced, removed or added, and random expressions."""
    document = json.loads(json.dumps(BASE))
    for _ in range(draw(st.integers(0, 4))):
        section = draw(st.sampled_from(sorted(document)))
        table = document[section]
        if isinstance(table, dict) and table:
            key = draw(st.sampled_from(sorted(table)))
            action = draw(st.integers(0, 3))
            if action == 0:
                del table[key]
            elif action == 1:
                table[key] = draw(values)
            elif action == 2:
                table[draw(texts.filter(bool))] = draw(values)
            else:
                table[key] = draw(st.floats(min_value=-1e12, max_value=1e12, allow_nan=False))
        else:
            document[section] = draw(values)
    reference = document.get("reference")
    if isinstance(reference, dict) and draw(st.booleans()):
        reference["q_d"] = draw(st.one_of(expressions(), st.lists(expressions(), min_size=1, max_size=3)))
    disturbance = document.get("disturbance")
    if isinstance(disturbance, dict) and draw(st.booleans()):
        disturbance["tau_d"] = draw(expressions())
    return document


def _check(path, capsys, simulate=True):
    """Run ``pptnc check PATH --samples 50`` (the empirical level with a 1 s budget, or --no-simulate);
    return (exit code, stdout, stderr, CPU seconds)."""
    start = time.process_time()
    extra = ["--falsify-seconds", "1"] if simulate else ["--no-simulate"]
    with pytest.raises(SystemExit) as done:  # anything else escaping main() is a traceback: the test fails
        main(["check", str(path), "--samples", "50", "--out", str(path.parent / "out"), *extra])
    out = capsys.readouterr()
    return done.value.code, out.out, out.err, time.process_time() - start


def _assert_contract(code, out, err, seconds):
    """Exit 0/1/2, one line for an input error, no traceback, within the hang guard."""
    assert code in (0, 1, 2), (code, err[-2000:])
    assert "Traceback" not in err and "Traceback" not in out
    if code == 2:
        assert len(err.strip().splitlines()) == 1 and err.startswith("error ["), err
    assert seconds < HANG_GUARD


def _fuzz(document, tmp_path_factory, capsys, simulate=True):
    """Write one document and check it against the contract."""
    path = tmp_path_factory.mktemp("fuzz") / "case.toml"
    path.write_text(to_toml(document), encoding="utf-8")
    _assert_contract(*_check(path, capsys, simulate))


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                HealthCheck.too_slow])
@given(document=documents())
def test_random_documents_quick(document, tmp_path_factory, capsys):
    """A few random documents in the quick suite (without the empirical level, for time)."""
    _fuzz(document, tmp_path_factory, capsys, simulate=False)


@pytest.mark.slow
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                 HealthCheck.too_slow])
@given(document=documents())
def test_random_documents(document, tmp_path_factory, capsys):
    """Random TOML documents (mutated keys, hostile values, random expressions): exit 0/1/2, no traceback.

    Without the empirical level: a mutated [simulation] duration can ask for a long (but allowed) run, and
    the empirical level simulates it; the levels before it must be bounded for any document."""
    _fuzz(document, tmp_path_factory, capsys, simulate=False)


@pytest.mark.slow
@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                HealthCheck.too_slow])
@given(text=expressions())
def test_random_reference_expressions(text, tmp_path_factory, capsys):
    """Random expressions as the reference of an otherwise valid file, every level including the empirical
    one (1 s refinement budget): exit 0/1/2, no traceback."""
    document = json.loads(json.dumps(BASE))
    document["reference"]["q_d"] = text
    _fuzz(document, tmp_path_factory, capsys)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(raw=st.one_of(st.binary(max_size=400), st.text(max_size=400)))
def test_random_bytes_are_input_errors(raw, tmp_path_factory, capsys):
    """Arbitrary bytes or text as a parameter file: exit 2 (or a valid verdict if it happens to parse)."""
    path = tmp_path_factory.mktemp("raw") / "case.toml"
    path.write_bytes(raw if isinstance(raw, bytes) else raw.encode("utf-8", "surrogatepass"))
    _assert_contract(*_check(path, capsys, simulate=False))


def test_the_fuzzer_has_teeth(tmp_path, capsys):
    """The contract check fails on an uncaught exception: a fault injected into the checker escapes main()."""
    from unittest import mock

    path = tmp_path / "ok.toml"
    path.write_text(to_toml(BASE))
    code, out, err, seconds = _check(path, capsys, simulate=False)
    _assert_contract(code, out, err, seconds)
    with mock.patch("pptnc_proof.analysis.checker.check", side_effect=ZeroDivisionError("injected")):
        with pytest.raises(ZeroDivisionError):
            main(["check", str(path)])
