"""Render a report context into LaTeX with the package's Jinja2 templates.

The templates (``pptnc_proof/templates/*.tex.j2``) use LaTeX-safe
delimiters: ``\\VAR{x}`` prints a value, ``\\BLOCK{for ...}`` is a statement,
``\\#{...}`` a comment. Every printed value passes through
:func:`finalize_value`: strings are escaped (their plain-text formulas
typeset) with :func:`~pptnc_proof.presentation.report.latex.prose_latex` unless the package marked them
:class:`~pptnc_proof.presentation.report.latex.LatexSafe`, and numbers are formatted with
:func:`~pptnc_proof.presentation.report.latex.format_number`. Escaping is therefore the
default: a template cannot forget it.
"""

from functools import lru_cache
from pathlib import Path

from pptnc_proof.presentation.report.latex import LatexSafe, escape_code, escape_latex, format_number, prose_latex
from pptnc_proof.paths import TEMPLATE_DIR as _TEMPLATE_DIR

__all__ = ["TEMPLATE_DIR", "finalize_value", "latex_environment", "render_template"]

#: Directory of the report templates.
TEMPLATE_DIR = _TEMPLATE_DIR


def finalize_value(value):
    """Turn any printed template value into LaTeX (the autoescape rule).

    Parameters
    ----------
    value : object
        What a ``\\VAR{...}`` expression produced.

    Returns
    -------
    LatexSafe
        ``value`` itself if already :class:`LatexSafe`; a formatted number for
        ints and floats; ``"yes"``/``"no"`` for booleans; the escaped ``str``
        of anything else, its plain-text formulas typeset as math
        (:func:`~pptnc_proof.presentation.report.latex.prose_latex`; ``None`` prints nothing).
    """
    if isinstance(value, LatexSafe):
        return value
    if isinstance(value, bool):
        return LatexSafe("yes" if value else "no")
    if isinstance(value, (int, float)):
        return format_number(value)
    return prose_latex(value)


@lru_cache(maxsize=2)
def latex_environment(template_dir=TEMPLATE_DIR):
    """The Jinja2 environment with LaTeX-safe delimiters and escaping finaliser.

    Parameters
    ----------
    template_dir : pathlib.Path, optional
        Where the templates live (default :data:`TEMPLATE_DIR`).

    Returns
    -------
    jinja2.Environment
    """
    import jinja2

    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(template_dir)),
        block_start_string=r"\BLOCK{", block_end_string="}",
        variable_start_string=r"\VAR{", variable_end_string="}",
        comment_start_string=r"\#{", comment_end_string="}",
        trim_blocks=True, lstrip_blocks=True, autoescape=False,
        undefined=jinja2.StrictUndefined, keep_trailing_newline=True,
        finalize=finalize_value,
    )
    env.filters["latex"] = escape_latex
    env.filters["num"] = format_number
    env.filters["code"] = escape_code
    return env


def render_template(name, context):
    """Render template ``name`` with ``context``.

    Parameters
    ----------
    name : str
        Template file name, e.g. ``"report.tex.j2"``.
    context : dict
        The template variables.

    Returns
    -------
    str
        The LaTeX source.
    """
    return latex_environment().get_template(name).render(**context)
