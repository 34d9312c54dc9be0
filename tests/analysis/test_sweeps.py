"""Sweeps: the launcher and sweeper configs compose, multiruns really run, and the summary reads them.

The fast tests compose every shipped launcher and search config and build summary tables from
fabricated run directories. The slow ones run scripts/train.py -m on the smoke experiment with the
basic, joblib (local_parallel), submitit_local and ray launchers and with the Optuna search, and read
back what they wrote: run dirs, summary.json, the HParams data in the TensorBoard event files.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from helpers import ROOT
from hydra import compose, initialize_config_dir
from hydra.core.override_parser.overrides_parser import OverridesParser

from selfteach.analysis.sweeps import find_runs, flatten, sweep_table, varying_keys
from selfteach.cli import CONFIG_DIR, compose_settings, register_configs

TRAIN = ROOT / "scripts" / "train.py"
SUMMARY = ROOT / "scripts" / "sweep_summary.py"
LAUNCHERS = sorted(p.stem for p in (CONFIG_DIR / "hydra" / "launcher").glob("*.yaml"))
SEARCHES = sorted(p.stem for p in (CONFIG_DIR / "search").glob("*.yaml"))
SEARCH_KEYS = {"selection.lam", "development.nu", "creation.mu", "adaptation.precision", "adaptation.rtol"}

# Which plugin each shipped launcher config extends, and the launcher class it must compose to.
LAUNCHER_TARGETS = {
    "local_parallel": ("hydra_plugins.hydra_joblib_launcher", "joblib_launcher.JoblibLauncher"),
    "slurm_cpu": ("hydra_plugins.hydra_submitit_launcher", "submitit_launcher.SlurmLauncher"),
    "ray_cpu": ("hydra_plugins.hydra_ray_launcher", "ray_launcher.RayLauncher"),
}


def _hydra_config(overrides: list[str]):
    register_configs()
    with initialize_config_dir(config_dir=str(CONFIG_DIR), version_base="1.3"):
        return compose(config_name="config", overrides=overrides, return_hydra_config=True)


def _multirun(sweep_dir: Path, *overrides: str, timeout: float = 300) -> subprocess.CompletedProcess:
    """scripts/train.py -m in a scratch working dir, failing the test with its output if it fails."""
    sweep_dir.parent.mkdir(parents=True, exist_ok=True)
    proc = subprocess.run(
        [sys.executable, str(TRAIN), "-m", *overrides, f"hydra.sweep.dir={sweep_dir}"],
        cwd=sweep_dir.parent,
        capture_output=True,
        text=True,
        timeout=timeout,
        env={**os.environ, "HYDRA_FULL_ERROR": "1"},
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return proc


def _summaries(sweep_dir: Path) -> dict[str, dict]:
    return {p.parent.name: json.loads(p.read_text()) for p in sweep_dir.glob("*/summary.json")}


# --- composition -------------------------------------------------------------------------------


def test_every_shipped_launcher_is_known_here():
    assert set(LAUNCHERS) == set(LAUNCHER_TARGETS)
    assert "rvm1_optuna" in SEARCHES


@pytest.mark.parametrize("launcher", LAUNCHERS)
def test_launcher_config_composes(launcher):
    module, target = LAUNCHER_TARGETS[launcher]
    pytest.importorskip(module, reason=f"{module} is not installed (pip install -e '.[sweeps,cluster]')")
    cfg = _hydra_config([f"hydra/launcher={launcher}", "+experiment=smoke"])
    assert cfg.hydra.launcher._target_ == f"{module}.{target}"
    # The sweep itself is unchanged by the launcher: same settings as a plain composition.
    assert cfg.seed == 0 and cfg.threads == 1 and cfg.name == "smoke"


def test_local_parallel_runs_two_jobs_at_once_in_processes():
    pytest.importorskip("hydra_plugins.hydra_joblib_launcher")
    launcher = _hydra_config(["hydra/launcher=local_parallel"]).hydra.launcher
    assert (launcher.n_jobs, launcher.backend) == (2, "loky")
    assert _hydra_config(["hydra/launcher=local_parallel", "hydra.launcher.n_jobs=4"]).hydra.launcher.n_jobs == 4


def test_slurm_cpu_has_the_placeholders_and_one_cpu_per_job():
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    launcher = _hydra_config(["hydra/launcher=slurm_cpu", "hydra.launcher.partition=cpu"]).hydra.launcher
    assert launcher.partition == "cpu"
    assert launcher.cpus_per_task == compose_settings().threads == 1
    assert launcher.timeout_min * 60 > compose_settings(["+experiment=rvm1"]).stopping.max_seconds
    assert launcher.gpus_per_node is None


@pytest.mark.parametrize(
    "launcher, module, target",
    [
        ("joblib", "hydra_plugins.hydra_joblib_launcher", "JoblibLauncher"),
        ("submitit_local", "hydra_plugins.hydra_submitit_launcher", "LocalLauncher"),
        ("submitit_slurm", "hydra_plugins.hydra_submitit_launcher", "SlurmLauncher"),
    ],
)
def test_the_plugins_own_launchers_compose(launcher, module, target):
    # The README also names these directly (hydra/launcher=submitit_local tries the Slurm set-up locally).
    pytest.importorskip(module)
    assert _hydra_config([f"hydra/launcher={launcher}"]).hydra.launcher._target_.endswith(target)


def test_ray_cpu_file_extends_the_ray_launcher():
    # Checked without the plugin too (CI has no ray): the file's shape is what the plugin expects.
    text = yaml.safe_load((CONFIG_DIR / "hydra" / "launcher" / "ray_cpu.yaml").read_text())
    assert text["defaults"] == ["ray"]
    assert set(text) == {"defaults", "ray"} and set(text["ray"]) == {"init", "remote"}
    # Ray refuses these when it joins a running cluster (address=auto), so they must stay null.
    assert text["ray"]["init"]["num_cpus"] is None and text["ray"]["init"]["object_store_memory"] is None
    assert text["ray"]["remote"]["num_cpus"] == 1


def test_ray_cpu_composes():
    pytest.importorskip(
        "hydra_plugins.hydra_ray_launcher", reason="hydra-ray-launcher is not installed (pip install -e '.[cluster]')"
    )
    launcher = _hydra_config(["hydra/launcher=ray_cpu", "hydra.launcher.ray.init.address=auto"]).hydra.launcher
    assert launcher.ray.init.address == "auto"
    assert launcher.ray.remote.num_cpus == 1


def test_search_composes_with_the_sweep_parameters():
    pytest.importorskip("hydra_plugins.hydra_optuna_sweeper")
    cfg = _hydra_config(["+experiment=rvm1", "+search=rvm1_optuna"])
    sweeper = cfg.hydra.sweeper
    assert sweeper._target_.endswith("OptunaSweeper")
    assert str(sweeper.direction) in {"minimize", "Direction.minimize"}
    assert sweeper.sampler._target_ == "optuna.samplers.TPESampler" and sweeper.sampler.seed is not None
    assert set(sweeper.params) == SEARCH_KEYS
    # The budget is a number of teacher queries, not the wall clock or an early stop on G.
    settings = compose_settings(["+experiment=rvm1", "+search=rvm1_optuna"])
    assert settings.stopping.max_queries == 300
    assert settings.stopping.target_g >= 1.0
    assert settings.stopping.max_seconds > compose_settings(["+experiment=rvm1"]).stopping.max_seconds


def test_search_space_is_a_valid_range_of_real_settings():
    optuna_impl = pytest.importorskip("hydra_plugins.hydra_optuna_sweeper._impl")
    params = _hydra_config(["+experiment=rvm1", "+search=rvm1_optuna"]).hydra.sweeper.params
    parser = OverridesParser.create()
    ends = []
    for key, spec in params.items():
        override = parser.parse_override(f"{key}={spec}")
        distribution = optuna_impl.create_optuna_distribution_from_override(override)
        assert distribution.low < distribution.high, key
        ends.append((f"{key}={distribution.low}", f"{key}={distribution.high}"))
    # Both ends are values the typed settings accept for their key (a refusal names the key).
    for side in zip(*ends):
        compose_settings(list(side))
    assert "log" in str(params["adaptation.precision"]) and "log" in str(params["adaptation.rtol"])


def test_run_dir_names_leave_out_the_experiment():
    cfg = _hydra_config(["+experiment=rvm1"])
    excluded = cfg.hydra.job.config.override_dirname.exclude_keys
    assert {"experiment", "search", "hydra/launcher", "hydra/sweeper"} <= set(excluded)
    assert "seed" not in excluded and "selection.lam" not in excluded


# --- the summary table from fabricated run dirs ------------------------------------------------


def _fake_run(path: Path, config: dict, summary: dict | None) -> Path:
    path.mkdir(parents=True)
    (path / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    if summary is not None:
        (path / "summary.json").write_text(json.dumps(summary))
    return path


@pytest.fixture
def fake_sweep(tmp_path):
    root = tmp_path / "sweep"
    base = {"name": "rvm1", "seed": 0, "selection": {"lam": 5, "strategy": "criticality"}, "network": {"hidden": [1]}}
    _fake_run(
        root / "0_seed=0,selection.lam=5",
        base,
        {"objective": 20.5, "grid_G": 0.5, "hidden": 11, "stop_reason": "max_queries", "hidden_sizes": [11]},
    )
    _fake_run(
        root / "1_seed=1,selection.lam=10",
        {**base, "seed": 1, "selection": {"lam": 10, "strategy": "criticality"}},
        {"objective": 12.25, "grid_G": 0.75, "hidden": 16, "stop_reason": "max_queries", "hidden_sizes": [16]},
    )
    _fake_run(root / "2_seed=2", {**base, "seed": 2}, None)  # a job that died
    # Hydra's own copy of the unresolved config and submitit's folder are not runs.
    _fake_run(root / "0_seed=0,selection.lam=5" / ".hydra", {"seed": 99}, {"objective": 0.0})
    _fake_run(root / ".submitit" / "123", {"seed": 98}, {"objective": 0.0})
    return root


def test_flatten_gives_dotted_keys_and_keeps_lists():
    assert flatten({"a": {"b": 1, "c": {"d": [1, 2]}}, "e": {}}) == {"a.b": 1, "a.c.d": [1, 2], "e": {}}


def test_table_from_two_fabricated_run_dirs(fake_sweep, tmp_path):
    table = sweep_table(fake_sweep)
    assert [table.name(r) for r in table.runs] == ["1_seed=1,selection.lam=10", "0_seed=0,selection.lam=5"]
    assert table.params == ["seed", "selection.lam"]  # the strategy and hidden are the same in both
    assert table.metrics == ["objective", "grid_G", "hidden", "stop_reason"]  # only those the runs have
    assert [p.name for p in table.incomplete] == ["2_seed=2"]
    lines = table.to_text().splitlines()
    assert lines[1].split() == ["run", "seed", "selection.lam", "objective", "grid_G", "hidden", "stop_reason"]
    assert lines[3].split() == ["1_seed=1,selection.lam=10", "1", "10", "12.25", "0.75", "16", "max_queries"]
    assert "2_seed=2" in lines[-1]
    out = table.write_csv(tmp_path / "out.csv")
    rows = out.read_text().splitlines()
    assert rows[0] == "run,seed,selection.lam,objective,grid_G,hidden,stop_reason,hidden_sizes"
    assert rows[1] == '"1_seed=1,selection.lam=10",1,10,12.25,0.75,16,max_queries,[16]'


def test_table_sorts_by_any_field_with_missing_values_last(fake_sweep):
    run = fake_sweep / "3_seed=3"
    _fake_run(
        run,
        {"name": "rvm1", "seed": 3, "selection": {"lam": 5, "strategy": "criticality"}, "network": {"hidden": [1]}},
        {"objective": math.nan, "grid_G": 0.9},
    )
    names = lambda t: [t.name(r) for r in t.runs]  # noqa: E731
    assert names(sweep_table(fake_sweep))[-1] == "3_seed=3"  # NaN objective last
    assert names(sweep_table(fake_sweep, sort="grid_G", descending=True))[0] == "3_seed=3"
    assert names(sweep_table(fake_sweep, sort="selection.lam", descending=True))[0] == "1_seed=1,selection.lam=10"
    with pytest.raises(KeyError, match="nope"):
        sweep_table(fake_sweep, sort="nope")


def test_varying_keys_counts_a_key_missing_in_one_run(tmp_path):
    a = _fake_run(tmp_path / "a", {"x": 1, "y": 1.0}, {"objective": 1.0})
    b = _fake_run(tmp_path / "b", {"y": 1}, {"objective": 2.0})
    runs, _ = find_runs(tmp_path)
    assert [r.path for r in runs] == [a, b]
    assert varying_keys(runs) == ["x"]  # y is 1 in both: 1.0 and 1 are one value


@pytest.mark.slow
def test_sweep_summary_command(fake_sweep, tmp_path):
    out = tmp_path / "table.csv"
    proc = subprocess.run(
        [sys.executable, str(SUMMARY), str(fake_sweep), "--csv", str(out), "--sort", "grid_G", "--descending"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[0].startswith("2 runs in") and "sorted by grid_G" in lines[0]
    assert lines[3].startswith("1_seed=1,selection.lam=10")
    assert out.read_text().splitlines()[1].startswith('"1_seed=1')
    empty = subprocess.run(
        [sys.executable, str(SUMMARY), str(tmp_path / "nothing_here")], capture_output=True, text=True, timeout=120
    )
    assert empty.returncode == 2 and "not found" in empty.stderr


# --- real multiruns on the smoke experiment ----------------------------------------------------


def _hparams(tb_dir: Path) -> tuple[dict, dict]:
    """The HParams plugin's session hparams and the final/* scalars, read back from the event files."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator
    from tensorboard.plugins.hparams import metadata, plugin_data_pb2

    events = EventAccumulator(str(tb_dir))
    events.Reload()
    hparams = {}
    for raw in events.PluginTagToContent(metadata.PLUGIN_NAME).values():
        data = plugin_data_pb2.HParamsPluginData.FromString(raw)
        if data.WhichOneof("data") == "session_start_info":
            for key, value in data.session_start_info.hparams.items():
                hparams[key] = getattr(value, value.WhichOneof("kind"))
    finals = {tag: events.Scalars(tag)[-1].value for tag in events.Tags()["scalars"] if tag.startswith("final/")}
    return hparams, finals


@pytest.mark.slow
def test_basic_multirun_writes_one_readable_run_dir_per_job_with_hparams(tmp_path):
    sweep = tmp_path / "multirun" / "basic"
    _multirun(sweep, "+experiment=smoke", "seed=0,1", "selection.lam=5,10")
    dirs = sorted(p.name for p in sweep.iterdir() if p.is_dir())
    assert dirs == [
        "0_seed=0,selection.lam=5",
        "1_seed=0,selection.lam=10",
        "2_seed=1,selection.lam=5",
        "3_seed=1,selection.lam=10",
    ]
    for name, summary in _summaries(sweep).items():
        hparams, finals = _hparams(sweep / name / "tb")
        seed, lam = int(name.split("seed=")[1][0]), int(name.split("lam=")[1])
        assert (hparams["seed"], hparams["lam"]) == (seed, lam)
        assert finals["final/objective"] == pytest.approx(summary["objective"], rel=1e-6)
        assert summary["torch_threads"] == 1
    table = sweep_table(sweep)
    assert table.params == ["seed", "selection.lam"]
    objectives = [r.summary["objective"] for r in table.runs]
    assert objectives == sorted(objectives) and len(objectives) == 4


@pytest.mark.slow
def test_joblib_jobs_run_in_parallel_workers_with_their_own_thread_setting(tmp_path):
    pytest.importorskip("hydra_plugins.hydra_joblib_launcher")
    sweep = tmp_path / "multirun" / "joblib"
    proc = _multirun(sweep, "hydra/launcher=local_parallel", "+experiment=smoke", "seed=0", "threads=1,2")
    assert "Joblib.Parallel(n_jobs=2" in proc.stdout + proc.stderr
    summaries = _summaries(sweep)
    # threads=1 is what keeps n_jobs jobs on n_jobs cores; threads=2 shows that the setting, not
    # joblib's own limit, decides inside the worker.
    assert {name: s["torch_threads"] for name, s in summaries.items()} == {
        "0_seed=0,threads=1": 1,
        "1_seed=0,threads=2": 2,
    }
    # Same seed, same result, whichever worker ran it.
    assert summaries["0_seed=0,threads=1"]["objective"] == summaries["1_seed=0,threads=2"]["objective"]
    assert len(sweep_table(sweep).runs) == 2


@pytest.mark.slow
def test_submitit_local_runs_a_two_job_sweep(tmp_path):
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    sweep = tmp_path / "multirun" / "submitit"
    _multirun(sweep, "hydra/launcher=submitit_local", "+experiment=smoke", "seed=0,1")
    assert (sweep / ".submitit").is_dir()
    summaries = _summaries(sweep)
    assert sorted(summaries) == ["0_seed=0", "1_seed=1"]
    assert all(s["torch_threads"] == 1 and s["stop_reason"] == "max_steps" for s in summaries.values())
    table = sweep_table(sweep)  # .submitit (pickles, logs) is not read as runs
    assert [table.name(r) for r in table.runs] == sorted(summaries, key=lambda n: summaries[n]["objective"])


@pytest.mark.slow
def test_ray_runs_a_two_job_sweep(tmp_path):
    pytest.importorskip(
        "hydra_plugins.hydra_ray_launcher", reason="hydra-ray-launcher is not installed (pip install -e '.[cluster]')"
    )
    sweep = tmp_path / "multirun" / "ray"
    _multirun(sweep, "hydra/launcher=ray_cpu", "hydra.launcher.ray.init.num_cpus=2", "+experiment=smoke", "seed=0,1")
    summaries = _summaries(sweep)
    assert sorted(summaries) == ["0_seed=0", "1_seed=1"]
    assert all(s["torch_threads"] == 1 for s in summaries.values())


@pytest.mark.slow
def test_optuna_search_on_the_smoke_experiment(tmp_path):
    pytest.importorskip("hydra_plugins.hydra_optuna_sweeper")
    sweep = tmp_path / "multirun" / "optuna"
    _multirun(sweep, "+experiment=smoke", "+search=rvm1_optuna", "hydra.sweeper.n_trials=3")
    summaries = _summaries(sweep)
    assert sorted(summaries) == ["trial_0", "trial_1", "trial_2"]
    results = yaml.safe_load((sweep / "optimization_results.yaml").read_text())
    table = sweep_table(sweep)
    best = table.runs[0]
    # What Optuna calls best is what train.py returned: the lowest objective of the table.
    assert results["best_value"] == pytest.approx(best.summary["objective"])
    for key, value in results["best_params"].items():
        assert best.config[key] == pytest.approx(value)
    assert set(table.params) <= SEARCH_KEYS and len(table.params) >= 4  # sampled values differ per trial
    assert all(s["stop_reason"] == "max_steps" for s in summaries.values())  # smoke's 3 steps bind first
