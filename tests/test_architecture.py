"""The package's architecture, read from its source: imports run one way down the layers, no two modules import
each other, no module imports another's private name, Hydra stays at the edge, every file write is atomic."""

from __future__ import annotations

import ast
from pathlib import Path

from helpers import ROOT

PACKAGE = ROOT / "selfteach"


def _module_name(path: Path) -> str:
    """The dotted name below ``selfteach`` of a module file: ``search.creation``, ``learner``, ``tasks``."""
    parts = list(path.relative_to(PACKAGE).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _package_imports(path: Path) -> set[tuple[str, str]]:
    """(module, name) of every selfteach import of a module, at any depth of its code (function-level too);
    module is the dotted name below selfteach, name the imported name ('' for ``import selfteach.x``)."""
    here = _module_name(path).split(".") if _module_name(path) else []
    package = here if path.name == "__init__.py" else here[:-1]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - (node.level - 1)]
                module = ".".join(base + ([node.module] if node.module else []))
            elif (node.module or "").startswith("selfteach."):
                module = node.module[len("selfteach.") :]
            else:
                continue
            for alias in node.names:
                submodule = f"{module}.{alias.name}".strip(".")
                if (PACKAGE / (submodule.replace(".", "/") + ".py")).is_file() or (
                    PACKAGE / submodule.replace(".", "/")
                ).is_dir():
                    found.add((submodule, ""))  # from .config import ranges: the module itself
                else:
                    found.add((module, alias.name))
        elif isinstance(node, ast.Import):
            found.update((a.name[len("selfteach.") :], "") for a in node.names if a.name.startswith("selfteach."))
    return found


# The layers, bottom to top: a module imports only from its own layer or the ones below it.
LAYERS = {
    "config": 0,
    "figures": 0,
    "tasks": 1,
    "nets": 2,
    "search": 3,
    "loop": 4,
    "learner": 4,
    "build": 4,
    "run": 5,
    "analysis": 6,
    "cli": 7,
    "": 8,
    "__main__": 8,
}


def _layer(module: str) -> int:
    return LAYERS[module.split(".")[0]]


LIBRARY_FILES = sorted(PACKAGE.rglob("*.py"))


def test_no_two_modules_import_each_other():
    graph = {_module_name(p): {m for m, _ in _package_imports(p)} for p in LIBRARY_FILES}
    circles = sorted((a, b) for a in graph for b in graph[a] if a < b and a in graph.get(b, ()))
    assert not circles, circles


def test_imports_run_down_the_layers():
    upward = sorted(
        (_module_name(p), m)
        for p in LIBRARY_FILES
        for m, _ in _package_imports(p)
        if m and _layer(m) > _layer(_module_name(p))
    )
    assert not upward, upward


def test_no_module_imports_another_modules_private_name():
    private = sorted(
        (_module_name(p), m, n)
        for p in LIBRARY_FILES
        for m, n in _package_imports(p)
        if n.startswith("_") and m != _module_name(p)
    )
    assert not private, private


def test_every_package_module_has_a_layer_and_every_layer_a_module():
    tops = {_module_name(p).split(".")[0] for p in LIBRARY_FILES}
    assert tops <= set(LAYERS), sorted(tops - set(LAYERS))
    assert set(LAYERS) <= tops, sorted(set(LAYERS) - tops)  # a module gone: its entry goes too


# Hydra and OmegaConf stay at the edge: the settings are plain dataclasses that the library reads, composed from
# configs/ by selfteach/cli.py (and selfteach/config/, where the settings live, may read a config tree).
HYDRA_ALLOWED = ("cli", "config")


def _top_level_imports(path: Path) -> set[str]:
    """The top-level names of every absolute import of a module, at any depth of its code."""
    imported = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            imported |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            imported.add(node.module.split(".")[0])
    return imported


def test_the_library_imports_hydra_only_in_the_command_and_the_settings():
    offenders = sorted(
        (_module_name(p), name)
        for p in LIBRARY_FILES
        if _module_name(p).split(".")[0] not in HYDRA_ALLOWED
        for name in _top_level_imports(p) & {"hydra", "omegaconf"}
    )
    assert not offenders, offenders
    assert {"hydra", "omegaconf"} <= _top_level_imports(PACKAGE / "cli.py")  # the finder sees them where they are


# Plain file writes the library is allowed, and why: everything else goes through run/files.py's write_atomically.
PLAIN_WRITES = {
    # metrics.jsonl, a line per step as the run goes (a crash cuts at most the last line; a resume rewrites
    # the file from the checkpoint, run/files.py's write_metrics)
    ("run/logger.py", "open"),
    # a run's PNG figures (figures.py is below run/ and cannot import it); drawn from the run files, never read
    ("figures.py", "savefig"),
}


def _file_writes(path: Path) -> list[tuple[str, int]]:
    """(what, line) of every call in a module that writes a file in place rather than through write_atomically:
    Path.write_text/write_bytes, open()/Path.open() for writing, os.replace/os.rename/Path.rename,
    tempfile, torch.save/savefig/OmegaConf.save into anything but an io.BytesIO made in the module."""
    tree = ast.parse(path.read_text())
    buffers = {
        t.id
        for node in ast.walk(tree)
        if isinstance(node, ast.Assign)
        and isinstance(node.value, ast.Call)
        and ast.unparse(node.value.func).endswith("BytesIO")
        for t in node.targets
        if isinstance(t, ast.Name)
    }
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        func = ast.unparse(node.func)
        name = func.rsplit(".", 1)[-1]
        if name in ("write_text", "write_bytes", "rename", "replace") and (name != "replace" or func == "os.replace"):
            found.append((name, node.lineno))
        elif func.startswith("tempfile."):
            found.append(("tempfile", node.lineno))
        elif name == "open" and func in ("open", "os.open", "io.open") or func.endswith(".open"):
            modes = [a for a in node.args[1 if func in ("open", "io.open") else 0 :][:1]]
            modes += [k.value for k in node.keywords if k.arg in ("mode", "flags")]
            text = " ".join(ast.unparse(m) for m in modes)
            if func == "os.open" and "O_RDONLY" in text and "O_WRONLY" not in text:
                continue
            if any(c in text for c in "wax+") or "O_W" in text or "O_CREAT" in text:
                found.append(("open", node.lineno))
        elif name in ("save", "savefig", "dump"):
            target = node.args[0] if name == "savefig" and node.args else (node.args[1] if len(node.args) > 1 else None)
            if target is None or not (isinstance(target, ast.Name) and target.id in buffers):
                found.append((name, node.lineno))
    return sorted(found, key=lambda f: f[1])


def test_every_library_file_write_goes_through_the_one_atomic_helper():
    offenders = [
        (str(p.relative_to(PACKAGE)), what, line)
        for p in LIBRARY_FILES
        if p.name != "files.py"
        for what, line in _file_writes(p)
        if (str(p.relative_to(PACKAGE)), what) not in PLAIN_WRITES
    ]
    assert not offenders, offenders


def test_the_file_write_finder_sees_plain_writes(tmp_path):
    """The finder above, on the plain writes the peers and the learner made before (they slipped past a grep)."""
    module = tmp_path / "m.py"
    module.write_text(
        "import io, json, os, torch\n"
        "(run_dir / 'summary.json').write_text(json.dumps(summary))\n"
        "path.write_bytes(b'')\n"
        "with open(path, 'w') as f: pass\n"
        "with path.open('a') as f: pass\n"
        "torch.save(payload, path)\n"
        "fig.savefig(root / 'x.png')\n"
        "os.replace(a, b)\n"
        "buffer = io.BytesIO()\n"
        "torch.save(payload, buffer)\n"
        "fig.savefig(buffer, format='png')\n"
        "json.loads(path.read_text())\n"
        "with open(path) as f: pass\n"
        "s.replace('a', 'b')\n"
    )
    assert [w for w, _ in _file_writes(module)] == [
        "write_text",
        "write_bytes",
        "open",
        "open",
        "save",
        "savefig",
        "replace",
    ]


def _calls(path: Path) -> set[str]:
    """The called names of a module (``sys.path.insert``, ``importlib.util.spec_from_file_location``)."""
    return {ast.unparse(n.func) for n in ast.walk(ast.parse(path.read_text())) if isinstance(n, ast.Call)}


def test_the_scripts_are_commands_that_nothing_imports():
    """The library and the probes reach each other by import alone: none edits sys.path, and nothing loads a
    module by its file path (scripts/ are thin commands over the package; what they share lives in it)."""
    probes = sorted((ROOT / "probes").glob("*.py"))
    edits = sorted(
        str(p.relative_to(ROOT))
        for p in [*LIBRARY_FILES, *probes]
        if _calls(p) & {"sys.path.insert", "sys.path.append", "sys.path.extend"}
    )
    assert not edits, edits
    by_path = sorted(
        str(p.relative_to(ROOT))
        for p in [*LIBRARY_FILES, *probes, *sorted((ROOT / "tests").rglob("*.py")), *(ROOT / "scripts").glob("*.py")]
        if any(c.endswith("spec_from_file_location") for c in _calls(p))
    )
    assert not by_path, by_path
    assert probes and "sys.path.insert" in _calls(ROOT / "tests" / "tasks" / "test_tasks.py")  # the finder sees one
