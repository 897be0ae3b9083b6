"""The cells every section of the report is made of: check marks, rows, constants, figure files.

Part of the report context (:mod:`pptnc_proof.presentation.report.context`).
"""

import re

from pptnc_proof.presentation.report.latex import (LatexSafe, escape_latex, format_interval, format_number,
                                                   format_plain, prose_latex)

__all__ = ["mark"]

_SAFE_FILE = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]*\.pdf")


_MARKS = {True: r"\ok{}", False: r"\fail{}", "warning": r"\warn{}", "info": r"\textit{i}"}


def mark(state):
    """The table mark of a condition state.

    Parameters
    ----------
    state : bool or str
        True (holds), False (violated), ``"warning"`` or ``"info"``.

    Returns
    -------
    LatexSafe
        ``\\ok{}`` (a check mark), ``\\fail{}`` (×), ``\\warn{}`` (!) or an italic i.
    """
    return LatexSafe(_MARKS[state])


def _first(values):
    """The largest entry of a list of numbers (ignoring None), or the number itself."""
    if isinstance(values, (list, tuple)):
        present = [v for v in values if v is not None]
        return max(present) if present else None
    return values


def _value_text(value):
    """A parameter value (number, tuple of numbers, string) as LaTeX."""
    if isinstance(value, (list, tuple)):
        return LatexSafe(", ".join(_value_text(v) for v in value))
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return format_number(value, digits=6)
    if isinstance(value, str) and re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", value):  # a name such as two_link
        return LatexSafe(r"\texttt{" + escape_latex(value) + "}")
    return prose_latex(value)


def _constant_cell(value, ball=None):
    """A constant's value, with its certified enclosure underneath when known."""
    text = format_number(value)
    if ball:
        text = LatexSafe(text + r"\newline{\footnotesize " + format_interval(ball["lower"], ball["upper"], 12) + "}")
    return text


def _audit_get(variant, *keys):
    """A nested value of a variant's audit JSON, or None."""
    value = variant.audit
    for key in keys:
        if not isinstance(value, dict):
            return None
        value = value.get(key)
    return value


def _max_metric(variant, key):
    """The largest per-joint value of a metric of the nominal run, or None."""
    if not variant.metrics:
        return None
    values = [m.get(key) for m in variant.metrics if m.get(key) is not None]
    return max(values) if values else None


def _yes_no(value):
    """A mark for a boolean (None: not available)."""
    return LatexSafe("--") if value is None else mark(bool(value))


def _row(label, cells):
    """A table row: a LaTeX label made by the package and its cells."""
    return {"label": LatexSafe(label), "cells": cells}


def _ladder_cell(check, name):
    """One level of a variant's verdict ladder as a table cell: mark and status (and counts for empirical)."""
    level = (check.get("ladder") or {}).get(name)
    if level is None:
        return LatexSafe("--")
    status = level["status"]
    if not level["ran"]:
        return prose_latex(status)
    head = mark(False) if level["fails"] else (mark("warning") if status == "not covered" else mark(True))
    text = status
    if name == "empirical":
        details = level.get("details") or {}
        text = (f"{details.get('counterexample_count', 0)} counterexample(s) in {details.get('trajectories')} "
                "trajectories (simulated, not a proof)")
    return LatexSafe(head + " " + prose_latex(text))


def _covered(variant):
    """True when the proof covers the variant's plant (the word "guaranteed" is allowed then)."""
    return ((variant.check.get("ladder") or {}).get("coverage") or {}).get("status") == "covered"


def _figure_file(name):
    """A figure file name for ``\\includegraphics`` (only names made by ``output.safe_stem`` pass)."""
    if name and _SAFE_FILE.fullmatch(name):
        return LatexSafe(name)
    return None


def _vector_text(values):
    """A short list of numbers (an initial state) as text."""
    if not values:
        return "--"
    return LatexSafe("(" + ", ".join(format_plain(v, 3) for v in values) + ")")
