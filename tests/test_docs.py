"""The documentation the code cites is in the repository, and every section it cites exists."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
METHOD = ROOT / "docs" / "METHOD.md"
CITING = ["README.md", "docs", "selfteach", "configs", "scripts", "urdf"]
CITATION = re.compile(r"METHOD\.md(?:'s)?,?\s*(?:§|section\s+)?(\d+(?:\.\d+)?)(?:,\s*§(\d+(?:\.\d+)?))?")


def _files():
    for name in CITING:
        path = ROOT / name
        paths = [path] if path.is_file() else sorted(p for p in path.rglob("*") if p.is_file() and not p.is_symlink())
        for p in paths:
            if p.suffix in (".md", ".py", ".yaml", ".urdf") and "figures" not in p.parts:
                yield p


def _sections() -> set[str]:
    text = METHOD.read_text()
    sections = set(re.findall(r"^## (\d+)\. ", text, flags=re.M))
    part = text.split("## 5. ", 1)[1].split("\n## ", 1)[0]
    sections |= {f"5.{n}" for n in re.findall(r"^(\d+)\. ", part, flags=re.M)}
    return sections


def test_nothing_points_outside_the_repository():
    offenders = [
        f"{p.relative_to(ROOT)}:{i}"
        for p in _files()
        for i, line in enumerate(p.read_text().splitlines(), 1)
        if "shared" + "/" in line
    ]  # spelled so that this file passes the same grep
    assert not offenders, offenders


def test_every_cited_method_section_exists():
    sections = _sections()
    assert {"1", "2", "3", "4", "5", "6", "5.1", "5.5", "5.7"} <= sections
    cited = {
        (str(p.relative_to(ROOT)), s)
        for p in _files()
        for m in CITATION.finditer(p.read_text())
        for s in m.groups()
        if s
    }
    assert len(cited) >= 10  # the pattern finds the citations there are
    missing = sorted((f, s) for f, s in cited if s not in sections)
    assert not missing, missing


TEST_FILE = re.compile(r"\btests/[\w/]+\.py\b")


def test_every_cited_test_file_exists():
    """A test file the code or the docs name (``tests/nets/test_lm.py``) is where they say: tests move by part."""
    cited = {
        (str(p.relative_to(ROOT)), m.group())
        for p in [*_files(), ROOT / "pyproject.toml", ROOT / "Makefile"]
        for m in TEST_FILE.finditer(p.read_text())
    }
    assert cited  # the pattern finds the citations there are
    missing = sorted((f, t) for f, t in cited if not (ROOT / t).is_file())
    assert not missing, missing
