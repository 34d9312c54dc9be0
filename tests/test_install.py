"""The package stands on its own: a wheel installed in a fresh virtual environment composes and runs
its configs from any directory (configs/ and urdf/ ship as package data, the commands are console scripts)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
import venv
from pathlib import Path

import pytest
from helpers import ROOT


def _source_copy(dest: Path) -> Path:
    """What a fresh clone holds for the build, copied so the build leaves nothing in the checkout."""
    dest.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, dest / name)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "*.egg-info")
    for name in ("selfteach", "configs", "urdf"):
        shutil.copytree(ROOT / name, dest / name, symlinks=True, ignore=ignore)  # selfteach/configs stays a link
    return dest


@pytest.mark.slow
def test_a_wheel_installed_in_a_fresh_venv_trains_from_another_directory(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV")}
    env["OMP_NUM_THREADS"] = "1"
    wheels = tmp_path / "wheels"
    build = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "--no-index",
            "-q",
            "--wheel-dir",
            str(wheels),
            str(_source_copy(tmp_path / "src")),
        ],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert build.returncode == 0, build.stderr[-3000:]
    (wheel,) = wheels.glob("selfteach-*.whl")

    # A fresh venv that sees the dependencies (torch, hydra, ...) of the running environment through a
    # .pth line, so the test needs no network; the wheel itself goes in with --no-deps, by the pip that the
    # same line lets the venv's interpreter import (a pip of its own would cost seconds of ensurepip).
    target = tmp_path / "venv"
    venv.create(target, with_pip=False)
    python = target / ("Scripts/python.exe" if os.name == "nt" else "bin/python")
    site = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    deps = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}
    (Path(site) / "_selfteach_test_deps.pth").write_text("\n".join(sorted(deps)) + "\n")
    install = subprocess.run(
        [str(python), "-m", "pip", "install", "--no-deps", "--no-index", "-q", str(wheel)],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert install.returncode == 0, install.stderr[-3000:]

    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    where = subprocess.run(
        [str(python), "-c", "import selfteach; print(selfteach.__file__); print(selfteach.urdf_path('rvm1.urdf'))"],
        cwd=elsewhere,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    assert all(Path(p).is_relative_to(target) for p in where), where  # the installed copy, not the checkout

    command = target / ("Scripts/selfteach-train.exe" if os.name == "nt" else "bin/selfteach-train")
    run = subprocess.run(
        [str(command), "+experiment=smoke", "stopping.max_steps=2", "logging.figures=false"],
        cwd=elsewhere,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr[-3000:]
    (run_dir,) = (elsewhere / "outputs" / "smoke").iterdir()  # Hydra's run dir, relative to where it started
    summary = json.loads((run_dir / "summary.json").read_text())
    assert (summary["stop_reason"], summary["steps"]) == ("max_steps", 2)
    assert len((run_dir / "metrics.jsonl").read_text().splitlines()) == 2
    assert (run_dir / "model.pt").is_file() and (run_dir / "config.yaml").is_file()

    help_ = subprocess.run(
        [str(command.with_name(command.name.replace("train", "compare"))), "--help"],
        cwd=elsewhere,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert help_.returncode == 0 and "--quick" in help_.stdout, help_.stderr
