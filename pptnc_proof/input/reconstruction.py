"""The reconstruction registry: every formula of the paper the project implements, with its tag.

The registry ``pptnc_proof/data/reconstruction.toml`` (package data) holds one
entry per equation or formula: the paper's equation number, the formula in
plain text, its tag, why it has this shape, where it lives in the code and
when a report relies on it. It is the single source of ``docs/reconstruction.md``
(:mod:`pptnc_proof.presentation.reconstruction_doc`), of the report's list of
reconstructed formulas (:mod:`pptnc_proof.presentation.report.recon`) and of
the notes of the report's displayed constants; a test checks every tag written
next to an equation number in the code against it.

Tags (:data:`TAGS`): ``text`` (in the surviving text of the paper),
``derived`` (a short derivation from text facts), ``recon`` (reconstructed:
the display is lost), ``project`` (the project's own addition, not a formula
of the paper). The schema is documented at the top of the TOML file.
"""

import re
import tomllib
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from pptnc_proof.errors import InputError
from pptnc_proof.paths import DATA_DIR

__all__ = [
    "REGISTRY_FILE",
    "TAGS",
    "APPLIES",
    "SCHEMES",
    "Entry",
    "Section",
    "Finding",
    "Registry",
    "parse_equation_refs",
    "load_registry",
]

#: The registry file (package data).
REGISTRY_FILE = DATA_DIR / "reconstruction.toml"

#: Admissible tags, strongest evidence first.
TAGS = ("text", "derived", "recon", "project")

#: Admissible ``applies`` conditions (when a report relies on an entry).
APPLIES = ("all", "two_link", "nine_link", "nonsingular", "eta_sat", "disturbance", "digital")

#: Names of the digital update schemes of η (``[simulation] eta_update``).
SCHEMES = ("held", "implicit", "explicit")

#: Tags an entry listed in the report's "Reconstructed formulas used" may carry.
_REPORTABLE = ("recon", "project")

_ENTRY_KEYS = {"id": str, "section": str, "equation": str, "name": str, "formula": str, "tag": str,
               "why": str, "code": list, "applies": str, "report": bool}
_OPTIONAL_KEYS = {"label": str, "scheme": str}

#: One equation reference: ``(27)``, a range ``(31)–(33)`` / ``(31)-(33)``, or ``(25-37)``.
_REF = re.compile(r"\((\d+)\)\s*[–-]\s*\((\d+)\)|\((\d+)\s*[–-]\s*(\d+)\)|\((\d+)\)")


def parse_equation_refs(text):
    """The equation references in ``text``, as ``(first, last)`` number pairs.

    Parameters
    ----------
    text : str
        E.g. ``"(26), (27)"``, ``"eqs. (31)–(33), (47)"`` or ``"(25-37)"``.

    Returns
    -------
    list of tuple of int
        ``(n, n)`` for a single equation, ``(a, b)`` for a range ``a..b``.

    Examples
    --------
    >>> parse_equation_refs("eqs. (26)-(27), (36)")
    [(26, 27), (36, 36)]
    """
    refs = []
    for match in _REF.finditer(text):
        a, b, c, d, single = match.groups()
        if single is not None:
            refs.append((int(single), int(single)))
        else:
            lo, hi = (int(a), int(b)) if a is not None else (int(c), int(d))
            refs.append((lo, hi))
    return refs


@dataclass(frozen=True)
class Entry:
    """One formula of the registry (see the schema in the TOML file).

    Attributes
    ----------
    id, section, equation, name, formula, tag, why : str
        As in the file; ``equation`` is ``""`` for a formula the paper does not number.
    code : tuple of str
        ``"module:qualname"`` references to the implementation.
    applies : str
        One of :data:`APPLIES`.
    report : bool
        Listed in the report's "Reconstructed formulas used".
    label : str
        Display label (``equation`` when the file gives none).
    scheme : str or None
        For a digital update scheme, its name (one of :data:`SCHEMES`).
    """

    id: str
    section: str
    equation: str
    name: str
    formula: str
    tag: str
    why: str
    code: tuple
    applies: str
    report: bool
    label: str
    scheme: str | None = None

    @property
    def refs(self):
        """The equation references of ``equation`` (see :func:`parse_equation_refs`)."""
        return parse_equation_refs(self.equation)

    @property
    def tag_note(self):
        """``"(28) [recon]"``, or ``"[text]"`` for an unnumbered formula."""
        return f"{self.equation} [{self.tag}]" if self.equation else f"[{self.tag}]"


@dataclass(frozen=True)
class Section:
    """A section of ``docs/reconstruction.md``: ``id``, ``title``, ``intro`` (Markdown)."""

    id: str
    title: str
    intro: str


@dataclass(frozen=True)
class Finding:
    """A finding of the implementation: ``id``, ``title``, ``text`` (Markdown)."""

    id: str
    title: str
    text: str


@dataclass(frozen=True)
class Registry:
    """The whole registry, validated.

    Attributes
    ----------
    title, intro, tags_intro : str
        The document's title and introductions (Markdown).
    sections : tuple of Section
    entries : tuple of Entry
        In the file's order.
    findings : tuple of Finding
    """

    title: str
    intro: str
    tags_intro: str
    sections: tuple
    entries: tuple
    findings: tuple

    def entry(self, entry_id):
        """The entry with this id.

        Parameters
        ----------
        entry_id : str

        Returns
        -------
        Entry

        Raises
        ------
        KeyError
            No such entry.
        """
        for e in self.entries:
            if e.id == entry_id:
                return e
        raise KeyError(entry_id)

    def in_section(self, section_id):
        """The entries of one section, in the file's order.

        Parameters
        ----------
        section_id : str

        Returns
        -------
        tuple of Entry
        """
        return tuple(e for e in self.entries if e.section == section_id)

    def number_tags(self):
        """``equation number -> (tag, entry id)`` over every entry that defines its numbers.

        A range entry whose numbers are also given by other entries (a
        summary such as ``(25)–(37)``) defines none of them; it matches only
        as that exact range (:meth:`tag_for`).

        Returns
        -------
        dict of int to tuple of str
        """
        return _number_map(self.entries)[0]

    def tag_for(self, first, last):
        """The tag the registry gives an equation reference, or None when it has none.

        Parameters
        ----------
        first, last : int
            The reference ``(first)`` (``first == last``) or the range ``(first)–(last)``.

        Returns
        -------
        str or None
            The entry's tag for an exactly registered reference; otherwise the
            common tag of every number of the range; None when a number is
            not registered; ``"mixed"`` when the numbers carry different tags.
        """
        for e in self.entries:
            if (first, last) in e.refs:
                return e.tag
        numbers = self.number_tags()
        tags = set()
        for n in range(first, last + 1):
            if n not in numbers:
                return None
            tags.add(numbers[n][0])
        return tags.pop() if len(tags) == 1 else "mixed"


def _number_map(entries):
    """``(number -> (tag, id), [conflict messages])`` of :meth:`Registry.number_tags`."""
    singles = {}
    for e in entries:
        for lo, hi in e.refs:
            if lo == hi:
                singles.setdefault(lo, []).append(e.id)
    numbers, conflicts = {}, []
    for e in entries:
        for lo, hi in e.refs:
            span = range(lo, hi + 1)
            if lo != hi and any(any(other != e.id for other in singles.get(n, ())) for n in span):
                continue  # a summary range
            for n in span:
                if n in numbers and numbers[n][1] != e.id:
                    conflicts.append(f"({n}) is given by both {numbers[n][1]} and {e.id}")
                numbers[n] = (e.tag, e.id)
    return numbers, conflicts


def _text(table, key, where):
    """A required string of a table."""
    value = table.get(key)
    if not isinstance(value, str):
        raise InputError(f"{where}: missing or non-string key {key!r}", code="missing-key")
    return value


def _parse_entry(table, index, section_ids):
    """Validate one ``[[entry]]`` table."""
    where = f"reconstruction entry {table.get('id', index)!r}"
    unknown = sorted(set(table) - set(_ENTRY_KEYS) - set(_OPTIONAL_KEYS))
    if unknown:
        raise InputError(f"{where}: unknown key(s) {', '.join(unknown)}", code="unknown-key")
    for key, kind in {**_ENTRY_KEYS, **_OPTIONAL_KEYS}.items():
        if key not in table:
            if key in _ENTRY_KEYS:
                raise InputError(f"{where}: missing key {key!r}", code="missing-key")
            continue
        if not isinstance(table[key], kind):
            raise InputError(f"{where}: {key} must be a {kind.__name__}", code="wrong-type")
    if table["tag"] not in TAGS:
        raise InputError(f"{where}: tag = {table['tag']!r} is not one of {', '.join(TAGS)}", code="out-of-range")
    if table["applies"] not in APPLIES:
        raise InputError(f"{where}: applies = {table['applies']!r} is not one of {', '.join(APPLIES)}",
                         code="out-of-range")
    if table["section"] not in section_ids:
        raise InputError(f"{where}: section = {table['section']!r} is not a section id", code="out-of-range")
    if table["report"] and table["tag"] not in _REPORTABLE:
        raise InputError(f"{where}: only entries tagged {' or '.join(_REPORTABLE)} may be listed in reports",
                         code="out-of-range")
    if not table["code"] or not all(isinstance(c, str) and ":" in c for c in table["code"]):
        raise InputError(f"{where}: code must list 'module:qualname' strings", code="wrong-type")
    if table["equation"] and not parse_equation_refs(table["equation"]):
        raise InputError(f"{where}: equation = {table['equation']!r} holds no equation number", code="out-of-range")
    scheme = table.get("scheme")
    if scheme is not None and (scheme not in SCHEMES or table["section"] != "digital" or table["tag"] != "project"):
        raise InputError(f"{where}: scheme = {scheme!r} must be one of {', '.join(SCHEMES)}, in section "
                         "'digital', tagged 'project'", code="out-of-range")
    label = table.get("label") or table["equation"]
    if not label:
        raise InputError(f"{where}: an unnumbered entry needs a label", code="missing-key")
    fields = {key: table[key] for key in _ENTRY_KEYS}
    fields["code"] = tuple(table["code"])
    return Entry(**fields, label=label, scheme=scheme)


def _parse(data):
    """Validate the whole file into a :class:`Registry`."""
    document = data.get("document", {})
    sections = tuple(Section(_text(s, "id", "reconstruction section"), _text(s, "title", "reconstruction section"),
                             _text(s, "intro", "reconstruction section")) for s in data.get("section", []))
    section_ids = [s.id for s in sections]
    if len(set(section_ids)) != len(section_ids):
        raise InputError("reconstruction registry: duplicate section ids", code="duplicate-key")
    entries = tuple(_parse_entry(t, i, section_ids) for i, t in enumerate(data.get("entry", [])))
    ids = [e.id for e in entries]
    duplicates = sorted({i for i in ids if ids.count(i) > 1})
    if duplicates:
        raise InputError(f"reconstruction registry: duplicate entry id(s) {', '.join(duplicates)}",
                         code="duplicate-key")
    schemes = [e.scheme for e in entries if e.scheme]
    if len(set(schemes)) != len(schemes):
        raise InputError("reconstruction registry: a digital scheme has two entries", code="duplicate-key")
    conflicts = _number_map(entries)[1]
    if conflicts:
        raise InputError(f"reconstruction registry: {conflicts[0]}", code="duplicate-key")
    findings = tuple(Finding(_text(f, "id", "reconstruction finding"), _text(f, "title", "reconstruction finding"),
                             _text(f, "text", "reconstruction finding")) for f in data.get("finding", []))
    return Registry(title=_text(document, "title", "[document]"), intro=_text(document, "intro", "[document]"),
                    tags_intro=_text(document, "tags_intro", "[document]"), sections=sections, entries=entries,
                    findings=findings)


@lru_cache(maxsize=4)
def load_registry(path=REGISTRY_FILE):
    """Read and validate the reconstruction registry.

    Parameters
    ----------
    path : pathlib.Path, optional
        The TOML file (default :data:`REGISTRY_FILE`).

    Returns
    -------
    Registry

    Raises
    ------
    pptnc_proof.errors.InputError
        A key missing or of the wrong type, an unknown tag, section or
        condition, a duplicate id, or an equation number given by two entries.
    """
    with Path(path).open("rb") as handle:
        return _parse(tomllib.load(handle))
