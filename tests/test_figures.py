"""The figures: each one draws a PNG from a small fabricated history, and a run writes them when asked."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import slow_except

from selfteach.cli import compose_settings
from selfteach.figures import (
    comparison_figure,
    curve_on_grid,
    error_time_figure,
    figure_to_rgb,
    growth_figure,
    joint_space_figure,
    learning_curve_figure,
    method_styles,
    save_figures,
    workspace_figure,
)
from selfteach.run.experiment import run_experiment

PNG = b"\x89PNG\r\n\x1a\n"
TINY = [
    "+experiment=smoke",
    "task.input_code.units=4",
    "task.offgrid_targets=20",
    "adaptation.max_iterations=100",
    "stopping.max_steps=2",
    "logging.console=false",
    "logging.checkpoint=false",
]


def _history(steps=6, lam=5, labelled_per_step=7, scale=1.0):
    """A fabricated run: |D| grows by λ, h grows every other step, G rises, the error falls."""
    out = []
    for s in range(1, steps + 1):
        out.append(
            {
                "step": s,
                "train/size": 1 + lam * (s - 1),
                "train/added": lam,
                "net/hidden": 1 + 5 * (s // 2),
                "net/weight_updates": scale * 1e4 * s**3,
                "search/labelled": 1 + labelled_per_step * (s - 1),
                "grid/G": min(1.0, 0.1 * s),
                "offgrid/G": min(1.0, 0.12 * s),
                "grid/position_error_mm": 300.0 / s,
            }
        )
    return out


def _grid():
    levels = np.stack(np.meshgrid(*[np.arange(4)] * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    positions = np.array([0.1, -0.2, 0.0]) + levels * np.array([0.1, 0.13, 0.12])
    reachable = np.hypot(positions[:, 0], positions[:, 1]) < 0.4
    return positions, reachable


def _is_png(path):
    return path.is_file() and path.read_bytes()[:8] == PNG and path.stat().st_size > 10_000


def test_growth_figure_writes_a_png(tmp_path):
    fig = growth_figure(_history(), "fabricated")
    (path,) = save_figures({"fig8": fig}, tmp_path)
    assert _is_png(path)
    # Six panels: h, T, G against s (top) and against |D| (bottom).
    assert len(fig.axes) == 6
    assert [a.get_xlabel() for a in fig.axes] == ["selection step s"] * 3 + ["training-set size |D|"] * 3
    # The development stages are counted from the history: h grows at steps 2, 4, 6.
    assert "3 development stages" in fig.axes[0].get_legend().get_texts()[0].get_text()


def test_growth_figure_needs_a_history():
    with pytest.raises(ValueError, match="history"):
        growth_figure([])


def test_workspace_figure_writes_a_png(tmp_path):
    grid, reachable = _grid()
    train = grid[reachable][:10]
    arm = np.array([[0, 0, 0], [0, 0, 0.3], [0.2, 0, 0.44], [0.34, 0, 0.35], [0.34, 0, 0.28]])
    fig = workspace_figure(train, np.arange(10) // 2, grid, reachable, arm, "fabricated")
    (path,) = save_figures({"fig9": fig}, tmp_path)
    assert _is_png(path)
    top, side = fig.axes[:2]
    assert top.get_xlabel() == "x (m)" and side.get_ylabel() == "height z (m)"
    # The training points are drawn at their (x, y) and (r, z).
    offsets = top.collections[-1].get_offsets()
    assert sorted(map(tuple, np.round(offsets, 6))) == sorted(map(tuple, np.round(train[:, :2], 6)))


def test_workspace_figure_checks_shapes():
    grid, reachable = _grid()
    with pytest.raises(ValueError, match="generations"):
        workspace_figure(grid[:5], np.zeros(4), grid, reachable)
    with pytest.raises(ValueError, match="reachable"):
        workspace_figure(grid[:5], np.zeros(5), grid, reachable[:-1])


def test_joint_space_figure_has_six_panels_for_four_joints(tmp_path):
    rng = np.random.default_rng(0)
    angles = rng.uniform(-1, 1, size=(30, 4))
    fig = joint_space_figure(
        angles,
        np.arange(30) // 5,
        ["waist", "shoulder", "elbow", "pitch"],
        [-2.6, -0.5, -1.9, -1.6],
        [2.6, 1.7, 0.0, 1.6],
        rng.uniform(-1, 1, size=(80, 4)),
    )
    (path,) = save_figures({"fig10": fig}, tmp_path)
    assert _is_png(path)
    panels = [a for a in fig.axes if a.get_visible() and a.get_xlabel()]
    assert len(panels) == 6
    assert panels[0].get_xlabel().startswith("θ1 waist") and panels[-1].get_ylabel().startswith("θ4 pitch")
    # Angles are drawn in degrees, and the axes span the joint limits.
    assert panels[0].get_xlim()[1] == pytest.approx(math.degrees(2.6 + 0.03 * 5.2))


def test_comparison_figure_writes_a_png_with_every_method(tmp_path):
    runs = {
        "self-teaching": [_history(), _history(steps=5, scale=2.0)],
        "random": [_history(labelled_per_step=5)],
        # labelled up front: a constant label count, drawn as a vertical line and a marker
        "passive": [[{**r, "search/labelled": 64} for r in _history()]],
    }
    fig = comparison_figure(runs, "fabricated", {"grid/G": [0.5]})
    (path,) = save_figures({"comparison": fig}, tmp_path)
    assert _is_png(path)
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels == ["self-teaching (n=2)", "random (n=1)", "passive (n=1): all labelled up front"]
    assert fig.axes[2].get_yscale() == "log" and fig.axes[1].get_xscale() == "log"


def test_error_time_figure_draws_every_run_against_its_seconds(tmp_path):
    timed = [{**r, "time/wall": 1.5 * r["step"]} for r in _history()]
    timed[2]["grid/position_error_mm"] = math.nan  # a step not evaluated: left out of the line
    other = [{**r, "time/wall": 0.2 * r["step"]} for r in _history(steps=4)]
    panels = {"ours against the peer": {"ours": [timed, timed[:3]], "peer": [other]}, "second pair": {"ours": [other]}}
    fig = error_time_figure(panels, "grid/position_error_mm", "grid error (mm)", {"second pair": 2.0})
    (path,) = save_figures({"seconds": fig}, tmp_path)
    assert _is_png(path)
    first, second = fig.axes[:2]
    assert first.get_title() == "ours against the peer" and first.get_xscale() == first.get_yscale() == "log"
    lines = first.get_lines()
    assert [line.get_label() for line in lines] == ["ours (2)", "_child1", "peer (1)"]
    assert list(lines[0].get_xdata()) == [1.5, 3.0, 6.0, 7.5, 9.0]  # step 3 (4.5 s) has no error
    assert list(lines[0].get_ydata()) == [300.0, 150.0, 75.0, 60.0, 50.0]
    assert [list(line.get_ydata()) for line in second.get_lines()] == [[300.0, 150.0, 100.0, 75.0], [2.0, 2.0]]
    with pytest.raises(ValueError, match="at least one panel"):
        error_time_figure({}, "grid/position_error_mm", "grid error (mm)")


def test_each_method_is_drawn_in_its_style(tmp_path):
    """A colour per family (shades within it), a line style per learner, a marker for the box pool."""
    kinds = {
        "bred": {"family": "self-teaching"},
        "bred_plus": {"family": "self-teaching"},
        "bred_k5": {"family": "self-teaching", "learner": "ensemble"},
        "picked": {"family": "pool"},
        "picked_box": {"family": "pool", "pool": "box"},
    }
    styles = method_styles(kinds)
    assert styles["bred"]["color"] != styles["bred_plus"]["color"]  # two shades of one family's colour
    assert [styles[m]["linestyle"] for m in kinds] == ["-", "-", "--", "-", "-"]
    assert [styles[m]["marker"] for m in kinds] == ["", "", "", "", "x"]
    runs = {m: [_history(labelled_per_step=3 + i)] for i, m in enumerate(kinds)}
    for fig in (
        comparison_figure(runs, "styled", styles=styles),
        learning_curve_figure(runs, "grid/position_error_mm", [11, 21], "grid error (mm)", "styled", styles),
    ):
        lines = {line.get_label().split(" (")[0]: line for line in fig.axes[0].get_lines()}
        for method, style in styles.items():
            assert lines[method].get_color() == style["color"] and lines[method].get_linestyle() == style["linestyle"]
            assert lines[method].get_marker() == style["marker"]
        (path,) = save_figures({"styled": fig}, tmp_path)
        assert _is_png(path)


def test_curve_on_grid_holds_the_last_value_and_stops_at_the_run_end():
    x = np.array([1.0, 3.0, 3.0, 6.0])
    y = np.array([0.1, 0.2, 0.3, 0.4])
    got = curve_on_grid(x, y, np.array([0.0, 1.0, 2.0, 3.0, 5.0, 6.0, 7.0]))
    # Before the first record: nothing; at equal x the later record wins; past the end: nothing.
    np.testing.assert_allclose(got, [np.nan, 0.1, 0.1, 0.3, 0.3, 0.4, np.nan])


def test_figure_to_rgb_is_an_image():
    rgb = figure_to_rgb(growth_figure(_history()))
    assert rgb.dtype == np.uint8 and rgb.ndim == 3 and rgb.shape[2] == 3
    assert rgb.shape[0] > 300 and rgb.min() < 50 and rgb.max() == 255  # dark lines on white


@pytest.mark.parametrize("figures", slow_except([True, False], False))
def test_a_run_writes_its_figures_when_asked(tmp_path, figures):
    settings = compose_settings([*TINY, f"logging.figures={str(figures).lower()}"])
    run_experiment(settings, tmp_path)
    names = {"fig8_growth.png", "fig9_workspace.png", "fig10_joint_space.png"}
    assert ({p.name for p in tmp_path.glob("*.png")} == names) is figures
    if figures:
        assert all(_is_png(tmp_path / n) for n in names)
        from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

        events = EventAccumulator(str(tmp_path / "tb"), size_guidance={"images": 0})
        events.Reload()
        assert {"figures/fig8_growth", "figures/fig9_workspace", "figures/fig10_joint_space"} <= set(
            events.Tags()["images"]
        )
        # TensorBoard shows the PNG's pixels: the figure is drawn once (a second draw moves a few)
        import io

        from PIL import Image

        for name in names:
            (image,) = events.Images(f"figures/{name[:-4]}")
            logged = np.asarray(Image.open(io.BytesIO(image.encoded_image_string)).convert("RGB"))
            written = np.asarray(Image.open(tmp_path / name).convert("RGB"))
            assert np.array_equal(logged, written), name


def test_figure_to_rgb_without_a_redraw_reads_the_saved_pixels(tmp_path):
    from PIL import Image

    fig = growth_figure(_history())
    (path,) = save_figures({"fig8": fig}, tmp_path)
    written = np.asarray(Image.open(path).convert("RGB"))
    assert np.array_equal(figure_to_rgb(fig, redraw=False), written)
    fresh = growth_figure(_history())  # never drawn: drawn now, the same picture as the saved one
    assert np.array_equal(figure_to_rgb(fresh, redraw=False), written)


def test_curve_on_grid_holds_a_finished_run():
    got = curve_on_grid(np.array([1.0, 2.0]), np.array([0.5, 0.9]), np.array([2.0, 9.0]), hold_last=True)
    np.testing.assert_allclose(got, [0.9, 0.9])
