"""Packaged data: configs and URDF files found through importlib.resources, from any working directory."""

from __future__ import annotations

import pytest

import selfteach
from selfteach.cli import CONFIG_DIR, compose_settings
from selfteach.config.resources import config_dir, package_data, urdf_path
from selfteach.tasks.task import resolve_path
from selfteach.tasks.teacher import KinematicTeacher


def test_the_configs_and_the_urdf_are_package_data():
    assert CONFIG_DIR == config_dir() and (CONFIG_DIR / "config.yaml").is_file()
    assert (CONFIG_DIR / "experiment" / "smoke.yaml").is_file()
    assert urdf_path("rvm1.urdf").read_text().lstrip().startswith("<?xml")
    assert selfteach.urdf_path("rvm1.urdf") == urdf_path()


def test_a_config_urdf_path_resolves_to_the_packaged_file_from_any_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    settings = compose_settings(["+experiment=smoke"])
    assert resolve_path(settings.task.teacher.urdf) == urdf_path("rvm1.urdf")
    teacher = KinematicTeacher.from_urdf(
        urdf_path("rvm1.urdf"),
        "tool0",
        joints=["waist", "shoulder", "elbow", "wrist_pitch"],
        home=[0.0, 0.6, -1.2, -0.97, 0.0],
    )
    assert teacher.num_angles == 4
    # A file of that name in the working directory wins over the packaged one.
    (tmp_path / "urdf").mkdir()
    (tmp_path / "urdf" / "rvm1.urdf").write_text("<robot/>")
    assert resolve_path("urdf/rvm1.urdf").resolve() == (tmp_path / "urdf" / "rvm1.urdf").resolve()
    assert resolve_path("nothing/here.urdf").as_posix() == "nothing/here.urdf"  # left for the caller to report


@pytest.mark.parametrize(
    "name, match",
    [
        ("nope.urdf", "ships: panda.urdf, planar3.urdf, rvm1.urdf, ur5.urdf"),
        ("../configs/config.yaml", "name of"),
        ("/etc/passwd", "name of"),
        ("", "name of"),
    ],
)
def test_urdf_path_names_what_ships_on_a_bad_name(name, match):
    with pytest.raises((FileNotFoundError, ValueError), match=match):
        urdf_path(name)


def test_missing_package_data_is_named():
    with pytest.raises(FileNotFoundError, match="no_such_folder"):
        package_data("no_such_folder")
