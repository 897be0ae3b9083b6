"""``docs/reconstruction.md``, generated from the reconstruction registry.

The page lists every formula of :mod:`pptnc_proof.input.reconstruction`'s
registry, section by section: equation number, formula, tag, why it has this
shape and where it lives in the code, then the findings of the
implementation. Regenerate the committed file with::

    python -m pptnc_proof.presentation.reconstruction_doc > docs/reconstruction.md

A test checks that the committed file equals :func:`render_markdown`.
"""

import sys

from pptnc_proof.input.reconstruction import load_registry

__all__ = ["FINDINGS_TITLE", "SCHEMA_TITLE", "render_markdown", "section_titles", "main"]

#: Title of the closing section (cited from the code as ``docs/reconstruction.md, "Findings of the implementation"``).
FINDINGS_TITLE = "Findings of the implementation"

#: Title of the section describing the registry's schema.
SCHEMA_TITLE = "Adding an entry"

_REPORT_CONDITION = {
    "all": "every report",
    "two_link": "reports on the two-joint arm",
    "nine_link": "reports on the nine-joint arm",
    "nonsingular": "reports on a scenario with s0 > 0",
    "eta_sat": "reports on a scenario with eta_drive = \"sat\"",
    "disturbance": "reports on a scenario with a disturbance τ_d",
    "digital": "reports on a scenario simulated in digital mode",
}

_SCHEMA = """\
Entries live in `pptnc_proof/data/reconstruction.toml`, one `[[entry]]` table
each, with the keys `id`, `section`, `equation` (the paper's number(s), or
`""`), optional `label`, `name`, `formula`, `tag`, `why`, `code` (a list of
`module:qualname`, each of which must import), `applies`, `report` and, for a
digital update scheme, `scheme`. The file's header documents every key.
A digital update scheme of η (`[simulation] eta_update = "held" | "implicit" |
"explicit"`) gets one entry in the section "Digital form", tagged
`project`, with `scheme` set to its name and its update formula in
`formula`. After an edit, regenerate this page (command above); the tests
check the page, the `code` references and every equation tag in the code
against the registry.
"""


def _anchor(title):
    """GitHub-style anchor of a Markdown heading."""
    kept = "".join(ch for ch in title.lower() if ch.isalnum() or ch in " -")
    return kept.replace(" ", "-")


def section_titles(registry=None):
    """Titles of the page's sections, in order (the names the code cites).

    Parameters
    ----------
    registry : pptnc_proof.input.reconstruction.Registry, optional
        Default: the shipped registry.

    Returns
    -------
    list of str
    """
    registry = registry or load_registry()
    return ["Tags"] + [s.title for s in registry.sections] + [FINDINGS_TITLE, SCHEMA_TITLE]


def _entry_markdown(entry):
    """The Markdown block of one entry."""
    lines = [f"### {entry.label} — {entry.name}", "", f"Tag: **[{entry.tag}]**"]
    if entry.equation and entry.label != entry.equation:
        lines[-1] += f" · paper equation {entry.equation}"
    if entry.scheme:
        lines[-1] += f" · selected by `eta_update = \"{entry.scheme}\"`"
    lines += ["", "```text", entry.formula, "```", "", f"**Why this shape.** {entry.why}", "",
              "**In the code:** " + ", ".join(f"`{ref}`" for ref in entry.code)]
    if entry.report:
        lines += ["", f"Listed in {_REPORT_CONDITION[entry.applies]} as a formula the results rely on."]
    return "\n".join(lines)


def render_markdown(registry=None):
    """The whole page as Markdown.

    Parameters
    ----------
    registry : pptnc_proof.input.reconstruction.Registry, optional
        Default: the shipped registry.

    Returns
    -------
    str
        Ends with a single newline.
    """
    registry = registry or load_registry()
    blocks = [f"# {registry.title}", registry.intro.strip(), "## Tags", registry.tags_intro.strip(), "## Contents",
              "\n".join(f"- [{title}](#{_anchor(title)})" for title in section_titles(registry)[1:])]
    for section in registry.sections:
        blocks += [f"## {section.title}", section.intro.strip()]
        blocks += [_entry_markdown(entry) for entry in registry.in_section(section.id)]
    blocks += [f"## {FINDINGS_TITLE}"]
    for finding in registry.findings:
        blocks += [f"### {finding.title}", finding.text.strip()]
    blocks += [f"## {SCHEMA_TITLE}", _SCHEMA.strip()]
    return "\n\n".join(blocks) + "\n"


def main(argv=None):
    """Print the page (``python -m pptnc_proof.presentation.reconstruction_doc``).

    Parameters
    ----------
    argv : list of str, optional
        Unused (no options).

    Returns
    -------
    int
        0.
    """
    sys.stdout.write(render_markdown())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
