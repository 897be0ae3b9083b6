"""No user-facing text cites internal notes, issue numbers or paths outside the repository.

Users have the package, its documentation and the paper, nothing else. This
scans every file of ``pptnc_proof/`` and ``lemmas/`` (sources, data,
templates, scenario files), the README, ``docs/`` and the notebooks for
citations of an internal reference document ("the spec", "spec 'Plant'",
"(spec, ...)"), of issues ("issue 3") or of paths outside the repository, and
checks that every citation of ``docs/reconstruction.md`` names one of its
sections. The word ``spec`` as a code identifier (``spec = scenario.arm``,
grid specs) is not a citation and is not matched.
"""

import re
from pathlib import Path

import pytest

from pptnc_proof.presentation.reconstruction_doc import section_titles

__all__ = []

ROOT = Path(__file__).resolve().parents[1]

#: Patterns of a citation that a user cannot follow.
CITATIONS = {
    "the spec": re.compile(r"\bthe (?:project )?spec\b", re.IGNORECASE),
    "spec's": re.compile(r"\bspec's\b", re.IGNORECASE),
    "project/reconstruction spec": re.compile(r"\b(?:project|reconstruction) spec\b", re.IGNORECASE),
    "(spec ...": re.compile(r"(?:^|[\s\"'`])\(spec\b", re.IGNORECASE),
    "spec 'Section'": re.compile(r"\bspec\s+['\"‘“\[]", re.IGNORECASE),
    "an issue number": re.compile(r"\bissues?\s*#?\s*\d+", re.IGNORECASE),
    "the issue": re.compile(r"\bthe issue(?:'s)?\b", re.IGNORECASE),
    "the brief": re.compile(r"\b(?:the|a) brief\b|\bcommissioned\b", re.IGNORECASE),
    "a path outside the repository": re.compile(r"shared/spec|/work/|\.\./seeds|seeds/0"),
}

#: Suffixes of the files scanned (text files only).
SUFFIXES = {".py", ".md", ".toml", ".j2", ".tex", ".ipynb", ".txt", ".urdf", ".cfg"}


def _files():
    """Every scanned file."""
    out = [ROOT / "README.md"]
    for folder in ("pptnc_proof", "lemmas", "docs", "notebooks"):
        out += [p for p in (ROOT / folder).rglob("*") if p.is_file() and p.suffix in SUFFIXES
                and "__pycache__" not in p.parts and ".ipynb_checkpoints" not in p.parts]
    return sorted(out)


def citations(text):
    """``[(line number, pattern name, matched text)]`` of every internal citation in ``text``.

    Parameters
    ----------
    text : str

    Returns
    -------
    list of tuple
    """
    found = []
    for number, line in enumerate(text.splitlines(), 1):
        for name, pattern in CITATIONS.items():
            for match in pattern.finditer(line):
                found.append((number, name, match.group(0)))
    return found


@pytest.mark.parametrize("text", [
    "as the spec labels it", "(spec, \"Known gaps\")", "spec 'Plant' [text]", "Spec 'Nine-joint findings'",
    "the spec's finding", "resume contract (issue 8)", "The issue's JSON object", "(spec): digital",
    "The brief that commissioned this module", "see shared/spec/reconstruction.md", "spec [derived]",
    "the project spec, section"])
def test_citations_are_caught(text):
    """Each form that was once in the code is recognised."""
    assert citations(text)


@pytest.mark.parametrize("text", [
    "spec = scenario.arm", "return build_arm(model=spec.model, urdf=spec.urdf)", "def plan_campaign(spec):",
    "values = _string_values(spec, name, where)", "format(value, spec)", "NAME=SPEC axes", "spec: CampaignSpec",
    "empty spec (give a list a,b,c)", "k1_hi = np.asarray(spec[\"k1\"])", "the specification of a grid"])
def test_code_identifiers_are_not_citations(text):
    """``spec`` as a variable or a grid specification is left alone."""
    assert not citations(text)


def test_no_internal_citations_in_user_facing_files():
    """The package, lemmas, README, docs and notebooks cite only the paper, the repository and its docs."""
    problems = []
    files = _files()
    assert len(files) > 100
    for path in files:
        for line, name, matched in citations(path.read_text(encoding="utf-8", errors="replace")):
            problems.append(f"{path.relative_to(ROOT)}:{line}: {name}: {matched!r}")
    assert not problems, "\n".join(problems)


#: ``docs/reconstruction.md, "Title"``, ``..., sections "A", "B" and "C"`` (whitespace collapsed).
_DOC_CITATION = re.compile(r"docs/reconstruction\.md`*,?\s*(?:sections?\s+)?((?:\"[^\"]+\"(?:,\s*|\s+and\s+)?)+)")


def test_citations_of_the_reconstruction_page_name_its_sections():
    """Every ``docs/reconstruction.md, "Section"`` in the code names a section the page has."""
    titles = set(section_titles())
    problems, seen = [], 0
    for path in _files():
        if path.name == "reconstruction.md":
            continue
        text = " ".join(path.read_text(encoding="utf-8", errors="replace").split())
        for match in _DOC_CITATION.finditer(text):
            for title in re.findall(r"\"([^\"]+)\"", match.group(1)):
                seen += 1
                if title not in titles:
                    problems.append(f"{path.relative_to(ROOT)}: {title!r}")
    assert seen > 20
    assert not problems, "\n".join(problems)


def _test_files():
    """Every test module and helper under ``tests/`` except this one (whose parameters are citations on purpose)."""
    return sorted(p for p in (ROOT / "tests").rglob("*.py")
                  if "__pycache__" not in p.parts and p.resolve() != Path(__file__).resolve())


def test_no_internal_citations_in_tests():
    """Test docstrings and comments cite the paper, the repository and docs/reconstruction.md (with a section that
    exists) — never an internal note, an issue number or a path outside the repository."""
    titles = set(section_titles())
    problems = []
    files = _test_files()
    assert len(files) > 50
    for path in files:
        text = path.read_text(encoding="utf-8", errors="replace")
        for line, name, matched in citations(text):
            problems.append(f"{path.relative_to(ROOT)}:{line}: {name}: {matched!r}")
        for match in _DOC_CITATION.finditer(" ".join(text.split())):
            for title in re.findall(r"\"([^\"]+)\"", match.group(1)):
                if title not in titles:
                    problems.append(f"{path.relative_to(ROOT)}: no section {title!r} in docs/reconstruction.md")
    assert not problems, "\n".join(problems)
