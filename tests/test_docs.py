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


# ------------------------------------------------------------------ a manual, and results by question
DOCS = ROOT / "docs"
MANUAL_LIMITS = {"TASKS.md": 350, "REPRODUCTION.md": 500}  # lines: a how-to and results by question, not logs


def test_the_manuals_stay_within_their_limits():
    for name, limit in MANUAL_LIMITS.items():
        lines = len((DOCS / name).read_text().splitlines())
        assert lines <= limit, f"docs/{name} has {lines} lines (at most {limit}): condense, do not log"


def _headings(path: Path) -> list[str]:
    return [m.group(1).strip() for m in re.finditer(r"^#{1,6} (.+)$", path.read_text(), flags=re.M)]


def test_tasks_is_a_how_to_with_every_built_in_task():
    headings = _headings(DOCS / "TASKS.md")
    for section in ("The task interface", "Add your own task", "The built-in tasks"):
        assert section in headings, f"docs/TASKS.md lacks its section {section!r}"
    # every task config has its entry (a heading naming it), with a command and a line of what it reaches
    text = (DOCS / "TASKS.md").read_text()
    entries = re.split(r"^### ", text.split("## The built-in tasks", 1)[1], flags=re.M)[1:]
    tasks = sorted(p.stem for p in (ROOT / "configs" / "task").glob("*.yaml"))
    assert {"rvm1", "planar3", "spirals", "pose6"} <= set(tasks)
    for task in tasks:
        (entry,) = [e for e in entries if f"`{task}`" in e.splitlines()[0]] or [""]
        assert entry, f"docs/TASKS.md has no entry for the task {task!r}"
        assert "```bash" in entry and "Reaches:" in entry, f"the entry of {task!r} lacks its command or its result"


def _slug(heading: str) -> str:
    """The anchor GitHub gives a heading: lower case, punctuation dropped, spaces as hyphens."""
    return re.sub(r"[^\w\- ]", "", heading.lower()).replace(" ", "-")


LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")


def test_every_relative_link_and_anchor_resolves():
    pages = [ROOT / "README.md", *sorted(DOCS.glob("*.md"))]
    checked = 0
    for page in pages:
        for target in LINK.findall(page.read_text()):
            if re.match(r"[a-z]+:", target):
                continue  # a web address
            path, _, anchor = target.partition("#")
            file = (page.parent / path).resolve() if path else page
            assert file.exists(), f"{page.relative_to(ROOT)}: the link {target} names no file"
            if anchor:
                assert anchor in {_slug(h) for h in _headings(file)}, f"{page.relative_to(ROOT)}: no heading #{anchor}"
            checked += 1
    assert checked >= 10  # the pattern finds the links there are


SECTION_CITATION = re.compile(r"REPRODUCTION\.md,? §(\d+(?:\.\d+)?)")
TASKS_CITATION = re.compile(r"TASKS\.md,? \"([^\"]+)\"")
# Where the docs are cited from. selfteach/ is left out here: its comments are code (issue 37's other parts).
CITING_DOCS = ["README.md", "docs", "configs", "scripts", "probes"]


def _citing_files():
    for name in CITING_DOCS:
        path = ROOT / name
        for p in [path] if path.is_file() else sorted(path.rglob("*")):
            if p.is_file() and p.suffix in (".md", ".py", ".yaml") and "figures" not in p.parts:
                yield p


def test_every_cited_section_of_the_manuals_exists():
    numbers = {m.group(1) for h in _headings(DOCS / "REPRODUCTION.md") if (m := re.match(r"(\d+(?:\.\d+)?)\.? ", h))}
    assert {"1", "3", "3.1", "8", "9"} <= numbers
    tasks_text = (DOCS / "TASKS.md").read_text()
    tasks_titles = [*_headings(DOCS / "TASKS.md"), *re.findall(r"\*\*([^*]+)\*\*", tasks_text)]
    cited, missing = 0, []
    for p in _citing_files():
        text = p.read_text()
        for m in SECTION_CITATION.finditer(text):
            cited += 1
            if m.group(1) not in numbers:
                missing.append(f"{p.relative_to(ROOT)}: REPRODUCTION.md §{m.group(1)}")
        for m in TASKS_CITATION.finditer(text):
            cited += 1
            if not any(m.group(1).lower() in t.lower() for t in tasks_titles):
                missing.append(f'{p.relative_to(ROOT)}: TASKS.md "{m.group(1)}"')
    assert cited >= 10  # the patterns find the citations there are
    assert not missing, missing


EXPERIMENT = re.compile(r"\+experiment=([A-Za-z0-9_]+)")
TASK_CHOICE = re.compile(r"(?<![\w.])task=([A-Za-z0-9_]+)")


def test_the_commands_of_the_manuals_name_configs_that_exist():
    experiments = {p.stem for p in (ROOT / "configs" / "experiment").glob("*.yaml")}
    tasks = {p.stem for p in (ROOT / "configs" / "task").glob("*.yaml")}
    text = (DOCS / "TASKS.md").read_text()
    tasks |= set(re.findall(r"<!-- example: \S*task/(\w+)\.yaml -->", text))  # the worked example's own task
    for name in ("TASKS.md", "REPRODUCTION.md"):
        text = (DOCS / name).read_text()
        named = set(EXPERIMENT.findall(text))
        assert len(named) >= 5, name  # the pattern finds the commands there are
        assert named <= experiments, f"docs/{name} names experiments that do not exist: {sorted(named - experiments)}"
        chosen = set(TASK_CHOICE.findall(text))
        assert chosen <= tasks, f"docs/{name} names tasks that do not exist: {sorted(chosen - tasks)}"


# A comment that reports a measurement: a spread (±), seeds, "measured", a figure with a decimal and its
# unit (4.2 mm, 0.44°, 12.5 %), a ratio (0.62x), or "against <figure>". Settings are written without them
# (a step of 30 mm, the threshold 0.1, 30 % unreachable); results live in docs/REPRODUCTION.md.
RESULT = re.compile(r"±|\bseeds? \d|\bmeasured\b|\d\.\d+ ?(?:mm|°|%)|\d(?:\.\d+)?x\b|\bagainst [\d.,]*\d", re.I)


def _results_in_comments(folder: Path) -> list[str]:
    found = []
    for p in sorted(folder.glob("*.yaml")):
        for i, line in enumerate(p.read_text().splitlines(), 1):
            comment = line[line.index("#") :] if "#" in line else ""
            if RESULT.search(comment):
                found.append(f"{p.name}:{i}: {comment}")
    return found


def test_experiment_configs_say_what_they_do_and_carry_no_results(tmp_path):
    folder = ROOT / "configs" / "experiment"
    assert len(list(folder.glob("*.yaml"))) >= 50
    offenders = _results_in_comments(folder)
    assert not offenders, f"results belong in docs/REPRODUCTION.md, not in a config's comments: {offenders}"
    # the rule sees a result where one is written
    (tmp_path / "x.yaml").write_text("# Seeds 0-4: 9.1 ± 1.6 mm at 51 movements\nname: x  # 0.62x the oracle\n")
    assert len(_results_in_comments(tmp_path)) == 2
