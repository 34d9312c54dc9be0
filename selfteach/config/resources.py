"""Where the packaged data lives: the configs and URDF files that ship inside the ``selfteach`` package.

The repository keeps them at the top level (``configs/``, ``urdf/``); ``selfteach/configs`` and
``selfteach/urdf`` are symbolic links to them, and the wheel carries them as package data (see
``[tool.setuptools.package-data]`` in pyproject.toml). Reading them through ``importlib.resources``
finds them the same way in a checkout, an editable install and a wheel installed anywhere.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

__all__ = ["package_data", "config_dir", "urdf_path"]


def package_data(*parts: str) -> Path:
    """The path of packaged data below the ``selfteach`` package, e.g. ``package_data("urdf", "rvm1.urdf")``."""
    root = files("selfteach")
    path = Path(str(root.joinpath(*parts)))
    if not path.exists():
        hint = ""
        link = Path(str(root.joinpath(parts[0]))) if parts else None
        if link is not None and link.is_file() and not link.is_symlink():
            hint = (
                f"; {link} is a plain file, not the link to ../{parts[0]}: clone with symbolic links "
                "enabled (git config core.symlinks true)"
            )
        raise FileNotFoundError(f"selfteach's packaged data '{'/'.join(parts)}' not found at {path}{hint}")
    return path


def config_dir() -> Path:
    """The packaged ``configs/`` folder, Hydra's config directory."""
    path = package_data("configs")
    if not path.is_dir():
        raise FileNotFoundError(f"selfteach's config directory {path} is not a folder")
    return path


def urdf_path(name: str = "rvm1.urdf") -> Path:
    """The path of a URDF file that ships with selfteach: ``urdf_path("rvm1.urdf")`` is the RV-M1.

    The same file a config's ``task.teacher.urdf: urdf/rvm1.urdf`` names, wherever the package is installed.
    """
    if not name or Path(name).is_absolute() or ".." in Path(name).parts:
        raise ValueError(f"urdf_path takes the name of a packaged URDF file, such as 'rvm1.urdf'; got '{name}'")
    try:
        return package_data("urdf", name)
    except FileNotFoundError:
        shipped = sorted(p.name for p in package_data("urdf").glob("*.urdf"))
        raise FileNotFoundError(f"no packaged URDF named '{name}'; selfteach ships: {', '.join(shipped)}") from None
