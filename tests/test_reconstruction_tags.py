"""Every tag written next to an equation number in the code agrees with the reconstruction registry.

Scans every ``.py`` file of ``pptnc_proof/`` and ``lemmas/`` for a tag
``[text]``, ``[derived]``, ``[recon ...]`` or ``[project]`` written right
after a run of equation numbers on the same line — ``eq. (27) [recon]``,
``eqs. (26)-(27), (36)-(37) [recon]``, ``(28) [recon: = (6) ...]``,
``(24) [text]`` — and asserts that the registry
(``pptnc_proof/data/reconstruction.toml``, shown as
``docs/reconstruction.md``) has every one of those equations, with the same tag.
"""

import re
from pathlib import Path

import pytest

from pptnc_proof.input.reconstruction import TAGS, load_registry, parse_equation_refs

__all__ = []

ROOT = Path(__file__).resolve().parents[1]

#: A tag; its first word is the tag proper (``[recon, after Wen et al. 2011]`` is ``recon``).
TAG = re.compile(r"\[(" + "|".join(TAGS) + r")\b[^\]\n]*\]")
_REF = r"(?:\(\d+\)(?:\s*[–-]\s*\(\d+\))?|\(\d+\s*[–-]\s*\d+\))"
#: A run of equation references ending right before a tag.
RUN = re.compile(rf"(?:eqs?\.\s*)?{_REF}(?:\s*(?:,|and|,\s*and)\s*(?:eqs?\.\s*)?{_REF})*\s*$")


def tagged_references(text):
    """``[(line number, reference text, tag)]`` of every tag preceded by equation numbers.

    Parameters
    ----------
    text : str
        A source file.

    Returns
    -------
    list of tuple
    """
    found = []
    for number, line in enumerate(text.splitlines(), 1):
        for match in TAG.finditer(line):
            run = RUN.search(line[:match.start()])
            if run:
                found.append((number, run.group(0).strip(), match.group(1)))
    return found


def _sources():
    """Every Python file of the two packages."""
    return sorted(list((ROOT / "pptnc_proof").rglob("*.py")) + list((ROOT / "lemmas").rglob("*.py")))


def test_scanner_reads_the_written_forms():
    """The forms used in the code are recognised, and prose without a number before the tag is not."""
    text = ("a = b  (27) [recon]\n"
            "Sai, Xu & Zhang 2023, eqs. (26)-(27), (36)-(37) [recon]; rest\n"
            "γ = γ̄(α, β, p, q, φ)   (28) [recon: = (6) with ᾱ = α]\n"
            "Lemma 2 (7) with (62) [recon]\n"
            "the control scheme in (25-37) [recon]\n"
            "Sect. 4.1 [text], the variant [recon] for\n")
    assert tagged_references(text) == [
        (1, "(27)", "recon"), (2, "eqs. (26)-(27), (36)-(37)", "recon"), (3, "(28)", "recon"),
        (4, "(62)", "recon"), (5, "(25-37)", "recon")]


def test_registry_lookup_has_teeth():
    """A wrong tag, an unregistered number and a range of mixed tags are all told apart."""
    registry = load_registry()
    assert registry.tag_for(27, 27) == "recon" and registry.tag_for(25, 25) == "text"
    assert registry.tag_for(25, 37) == "recon"          # the scheme as a whole, registered as a range
    assert registry.tag_for(24, 26) == "mixed"          # (24), (25) text, (26) recon
    assert registry.tag_for(8, 8) is None               # a proof display of Lemma 2 the code never uses
    assert registry.tag_for(32, 32) == "recon"          # inside the registered range (31)–(33)


def test_every_tagged_equation_in_the_code_is_registered_with_the_same_tag():
    """Each ``(NN) [tag]`` of the code names a registered equation with that tag."""
    registry = load_registry()
    problems, seen = [], 0
    for path in _sources():
        for line, refs, tag in tagged_references(path.read_text(encoding="utf-8")):
            for first, last in parse_equation_refs(refs):
                seen += 1
                registered = registry.tag_for(first, last)
                if registered != tag:
                    where = f"{path.relative_to(ROOT)}:{line}"
                    eq = f"({first})" if first == last else f"({first})–({last})"
                    problems.append(f"{where}: {eq} [{tag}], registry: {registered}")
    assert seen > 100, "the scanner found almost no tags: it is not reading the code"
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("tag", ["text", "recon"])
def test_a_wrong_tag_is_caught(tag):
    """A tag contradicting the registry (Λ-style disagreement) is reported by the same comparison."""
    registry = load_registry()
    wrong = {"text": "recon", "recon": "text"}[tag]
    number = 25 if tag == "text" else 27
    (_, refs, written), = tagged_references(f"x (({number}) [{wrong}]")
    assert written == wrong and registry.tag_for(*parse_equation_refs(refs)[0]) != written


def test_the_law_terms_carry_the_registry_tags():
    """The symbolic law's own equation/tag table agrees with the registry."""
    from pptnc_proof.theory.law import TERMS

    registry = load_registry()
    for name, (equation, tag, _) in TERMS.items():
        (first, last), = parse_equation_refs(equation)
        assert registry.tag_for(first, last) == tag, name
