"""The README's and docs' links: every relative file a link names exists, and every #anchor
names a heading of its file (anchors made as GitHub makes them)."""
import re
from collections import Counter
from functools import cache
from pathlib import Path

import pytest

from conftest import ROOT

DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
LINK = re.compile(r"\]\(([^)\s]+)\)")


def anchors(markdown: str) -> set[str]:
    """GitHub's heading anchors: lower case, punctuation but - and _ dropped, spaces to -,
    a repeated anchor numbered -1, -2, ..."""
    seen, out = Counter(), set()
    for title in re.findall(r"^#{1,6} (.+?)\s*$", markdown, flags=re.MULTILINE):
        slug = re.sub(r"[^\w\- ]", "", title.lower()).replace(" ", "-")
        out.add(slug + (f"-{seen[slug]}" if seen[slug] else ""))
        seen[slug] += 1
    return out


@cache
def file_anchors(path: Path) -> set[str]:
    return anchors(path.read_text())


def test_anchors_follow_githubs_rule():
    text = "# A b\n## h = 0.03 s (make `fig3-h003`)\n## Table 1's rows\n## A b\n"
    assert anchors(text) == {"a-b", "h--003-s-make-fig3-h003", "table-1s-rows", "a-b-1"}


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: p.name)
def test_every_link_resolves(doc):
    broken = []
    for target in LINK.findall(doc.read_text()):
        if re.match(r"[a-z]+:", target):
            continue  # a URL
        path, _, anchor = target.partition("#")
        file = (doc.parent / path).resolve() if path else doc
        missing_heading = (file.exists() and anchor and file.suffix == ".md"
                           and anchor not in file_anchors(file))
        if not file.exists() or missing_heading:
            broken.append(target)
    assert not broken, f"{doc.relative_to(ROOT)}: links that name no file or heading: {broken}"
