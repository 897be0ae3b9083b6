"""docs/reconstruction.md is the generator's output (pptnc_proof.presentation.reconstruction_doc)."""

import subprocess
import sys
from pathlib import Path

from pptnc_proof.input.reconstruction import load_registry
from pptnc_proof.presentation.reconstruction_doc import FINDINGS_TITLE, render_markdown, section_titles

ROOT = Path(__file__).resolve().parents[3]
DOC = ROOT / "docs" / "reconstruction.md"


def test_committed_page_equals_the_generator_output():
    """Regenerate with ``python -m pptnc_proof.presentation.reconstruction_doc > docs/reconstruction.md``."""
    assert DOC.read_text(encoding="utf-8") == render_markdown()


def test_module_prints_the_page():
    """The command in the page's introduction prints exactly the page."""
    out = subprocess.run([sys.executable, "-m", "pptnc_proof.presentation.reconstruction_doc"],
                         capture_output=True, text=True, check=True).stdout
    assert out == render_markdown()


def test_every_entry_appears_with_number_tag_reason_and_code():
    """One heading per entry, its tag, its reason and each code reference; the findings close the page."""
    page = render_markdown()
    for entry in load_registry().entries:
        block = page.split(f"### {entry.label} — {entry.name}\n", 1)
        assert len(block) == 2, entry.id
        body = block[1].split("\n### ", 1)[0]
        assert f"Tag: **[{entry.tag}]**" in body and entry.formula in body and entry.why in body
        assert all(f"`{ref}`" in body for ref in entry.code)
    assert page.index(f"## {FINDINGS_TITLE}") > page.index("## Gaps and weaknesses")
    for title in ("γ_required", "T_c'", "5 ms"):
        assert title in page.split(f"## {FINDINGS_TITLE}", 1)[1]


def test_section_titles_follow_the_registry():
    """The titles the code cites are the registry's sections plus the fixed ones."""
    titles = section_titles()
    assert titles[0] == "Tags" and FINDINGS_TITLE in titles
    assert [s.title for s in load_registry().sections] == titles[1:-2]
