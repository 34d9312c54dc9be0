"""Launching the comparison (selfteach.analysis.launch): the sweep commands for every method and seed, each method
under its own rules; a resumed comparison runs only what is missing and says how far it is."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest
from helpers import ROOT

from selfteach.analysis import launch, methods


def test_sweep_command_runs_every_method_and_seed(tmp_path):
    cmd = launch.sweep_command(tmp_path, ["rvm1", "rvm1_random"], [0, 1, 2], ["stopping.max_seconds=9"], jobs=1)
    assert cmd[1:5] == ["-m", "selfteach", "--multirun", "+experiment=rvm1,rvm1_random"]
    assert "seed=0,1,2" in cmd and f"hydra.sweep.dir={tmp_path}" in cmd
    assert cmd[-1] == "stopping.max_seconds=9"  # the caller's overrides come last and win
    assert cmd.index("logging.figures=false") < cmd.index("stopping.max_seconds=9")  # no per-run figures
    assert not any(c.startswith("hydra/launcher=") for c in cmd)
    if launch.joblib_available():
        parallel = launch.sweep_command(tmp_path, ["rvm1"], [0], jobs=2)
        assert "hydra.launcher.n_jobs=2" in parallel
    with pytest.raises(ValueError, match="seed"):
        launch.sweep_command(tmp_path, ["rvm1"], [])


def _experiment(cmd):
    return cmd[cmd.index("--multirun") + 1].removeprefix("+experiment=")


def _seeds(cmd):
    return cmd[cmd.index("--multirun") + 2]


def test_sweep_commands_run_the_up_front_methods_on_their_own_rules(tmp_path):
    commands = launch.sweep_commands(
        tmp_path, ["rvm1", "rvm1_random", "rvm1_passive", "rvm1_select_only"], [0, 1], ["seed_examples=1"], jobs=1
    )
    by = {_experiment(c): c for c in commands}
    assert len(commands) == 4 and set(by) == {"rvm1", "rvm1_random", "rvm1_passive", "rvm1_select_only"}
    for name in ("rvm1", "rvm1_random"):
        assert "stopping.max_labels=251" in by[name] and by[name][-1] == "seed_examples=1"
    passive, select_only = by["rvm1_passive"], by["rvm1_select_only"]
    assert not any("max_labels" in c for c in passive) and passive[-1] == "seed_examples=1"
    assert "stopping.max_steps=51" in select_only and not any("max_labels" in c for c in select_only)
    assert all(f"hydra.sweep.dir={tmp_path}" in c for c in commands)  # one sweep dir, one report
    assert not any(c.startswith("hydra/launcher=") for cmd in commands for c in cmd)  # each on the basic launcher
    quick = launch.sweep_commands(tmp_path, ["rvm1", "rvm1_passive"], [0], quick=True, jobs=1)
    by = {_experiment(c): c for c in quick}
    assert len(quick) == 2 and "stopping.max_labels=51" in by["rvm1"]
    assert not any("max_labels" in c for c in by["rvm1_passive"])


def test_the_longest_runs_start_first_and_a_long_method_is_split_over_the_slots(tmp_path):
    """Multiruns start in the order of their estimated seconds (the methods' ``seconds``), so the slots stay busy
    to the end; a method that would take more than a 4 x jobs-th of the whole runs in several multiruns."""
    spec = methods.task_comparison("rvm1")
    names = ["rvm1", "rvm1_passive", "rvm1_random"]
    assert spec.seconds("rvm1") < spec.seconds("rvm1_random") < spec.seconds("rvm1_passive")
    jobs = launch.sweep_jobs(tmp_path, names, range(5), jobs=2)
    estimates = [e for e, _ in jobs]
    assert estimates == sorted(estimates, reverse=True)
    assert _experiment(jobs[-1][1]) == "rvm1"  # the shortest last
    ran = {}
    for estimate, cmd in jobs:
        seeds = [int(s) for s in _seeds(cmd).removeprefix("seed=").split(",")]
        ran.setdefault(_experiment(cmd), []).extend(seeds)
        assert estimate == pytest.approx(spec.seconds(_experiment(cmd)) * len(seeds))
    assert {m: sorted(s) for m, s in ran.items()} == {m: [0, 1, 2, 3, 4] for m in names}  # every run, once
    share = sum(spec.seconds(m) for m in names) * 5 / 8  # a 4 x jobs-th of the whole
    assert all(e <= max(share, spec.seconds(_experiment(c))) for e, c in jobs)
    assert len([c for _, c in jobs if _experiment(c) == "rvm1_passive"]) >= 2
    alone = launch.sweep_jobs(tmp_path, ["rvm1_passive"], range(5), jobs=2)  # one method still fills both slots
    assert [_seeds(c) for _, c in alone] == ["seed=0", "seed=1", "seed=2", "seed=3", "seed=4"]
    one_slot = launch.sweep_jobs(tmp_path, ["rvm1_passive"], range(5), jobs=1)
    assert [_seeds(c) for _, c in one_slot] == ["seed=0,1,2,3,4"]  # nothing to fill: one process


def test_seeds_split_into_runs_of_consecutive_seeds():
    assert launch.split_seeds([0, 1, 2, 3, 4], 2) == [[0, 1, 2], [3, 4]]
    assert launch.split_seeds([0, 1, 2, 3, 4], 1) == [[0, 1, 2, 3, 4]]
    assert launch.split_seeds([5, 6], 9) == [[5], [6]]


def test_a_method_on_a_real_code_runs_quick_with_its_own_input_units(tmp_path):
    """A method's own quick overrides replace the quick budget's of the same key; the rest keep the quick budget
    unchanged."""
    assert launch.quick_budget() == launch.QUICK_BUDGET
    own = launch.quick_budget(["task.input_code.units=1"])
    assert "task.input_code.units=1" in own and "task.input_code.units=4" not in own
    assert len(own) == len(launch.QUICK_BUDGET)
    quick = launch.sweep_commands(tmp_path, ["rvm1", "rvm1_movement", "rvm1_random"], [0], quick=True, jobs=1)
    by = {_experiment(c): c for c in quick}
    assert len(quick) == 3
    assert "task.input_code.units=4" in by["rvm1"] and "task.input_code.units=4" in by["rvm1_random"]
    real = by["rvm1_movement"]
    assert "task.input_code.units=1" in real
    assert "task.input_code.units=4" not in real and "stopping.max_labels=51" in real


def test_without_peers_the_sweep_runs_only_our_methods(tmp_path):
    """--peers is opt-in: the default methods hold no peer, and a peer's name never reaches Hydra."""
    from selfteach.analysis.peers import is_peer

    every = methods.task_comparison("rvm1").experiments
    assert not any(is_peer(m) for m in every)
    assert is_peer("skactiveml_gsi") and is_peer("skactiveml_random_std") and not is_peer("rvm1_igs")
    cmds = launch.sweep_commands(tmp_path, every, [0])
    assert not any("skactiveml" in c for cmd in cmds for c in cmd)


def test_missing_runs_are_the_ones_without_a_summary(tmp_path):
    for name in ("rvm1_seed0", "rvm1_seed1", "rvm1_random_seed1"):
        (tmp_path / name).mkdir()
    (tmp_path / "rvm1_seed0" / "summary.json").write_text("{}")
    (tmp_path / "rvm1_random_seed1" / "summary.json").write_text("{}")
    # rvm1_seed1 started but did not finish: it runs again
    assert launch.missing_runs(tmp_path, ["rvm1", "rvm1_random"], [0, 1]) == {"rvm1": [1], "rvm1_random": [0]}


def test_a_resumed_comparison_runs_only_what_is_missing(tmp_path, monkeypatch):
    (tmp_path / "rvm1_seed0").mkdir()
    (tmp_path / "rvm1_seed0" / "summary.json").write_text("{}")
    (tmp_path / "rvm1_random_seed0").mkdir()
    (tmp_path / "rvm1_random_seed0" / "summary.json").write_text("{}")
    ran = []

    class Done:  # a run that finished at once
        def __init__(self, cmd, *args, **kwargs):
            ran.append(list(cmd))

        def wait(self, timeout=None):
            return 0

    monkeypatch.setattr(launch.subprocess, "Popen", Done)
    rc = launch.run_sweep(tmp_path, ["rvm1", "rvm1_random", "rvm1_passive"], [], [0, 1], jobs=1, resume=True)
    assert rc == 0
    multiruns = {(_experiment(c), _seeds(c)) for c in ran}
    # rvm1 and rvm1_random miss seed 1; rvm1_passive misses both, under its own rules
    assert multiruns == {("rvm1", "seed=1"), ("rvm1_random", "seed=1"), ("rvm1_passive", "seed=0,1")}
    ran.clear()
    launch.run_sweep(tmp_path, ["rvm1"], [], [0, 1], jobs=1)  # without resume: everything again
    assert [c[c.index("--multirun") + 2] for c in ran] == ["seed=0,1"]


def test_progress_says_how_many_runs_finished_and_how_long_is_left():
    assert launch.progress_line(0, 10, 60.0) == "compare: 0/10 runs finished, 1.0 min so far"
    assert launch.progress_line(2, 10, 120.0) == "compare: 2/10 runs finished, 2.0 min so far, about 8.0 min left"
    # resumed with 4 done already: the estimate comes from this session's 2 runs in 2 min
    assert launch.progress_line(6, 10, 120.0, already=4) == (
        "compare: 6/10 runs finished, 2.0 min so far, about 4.0 min left"
    )
    assert launch.progress_line(10, 10, 600.0) == "compare: 10/10 runs finished, 10.0 min so far"


def test_progress_counts_only_the_comparisons_own_runs(tmp_path):
    """A sweep directory may hold other runs (an earlier comparison, a copied run): they are not this one's."""
    for name in ("rvm1_seed0", "rvm1_seed1", "other_seed0", "other_seed1", "rvm1_random_seed7"):
        (tmp_path / name).mkdir()
        (tmp_path / name / "summary.json").write_text("{}")
    (tmp_path / "rvm1_random_seed0").mkdir()  # started, not finished
    progress = launch._Progress(tmp_path, ["rvm1", "rvm1_random"], [0, 1], already=0)
    assert (progress.total, progress.done()) == (4, 2)
    assert progress.line().startswith("compare: 2/4 runs finished")


NINE = "rvm1,rvm1_plus,rvm1_reach,rvm1_committee,rvm1_random,rvm1_igs,rvm1_select_only,rvm1_passive,rvm1_sgd"


SWEEP = [
    "hydra.sweep.subdir=${name}_seed${seed}",
    "logging.console=false",
    "logging.checkpoint=false",
    "logging.figures=false",
]


def test_the_nine_method_set_runs_under_its_budgets_and_the_up_front_rules():
    """The nine methods of the benchmarked comparison (docs/BENCHMARKS.md), by name: the label budget for seven,
    their own rules for the two that label the whole grid first (configs/comparison/rvm1.yaml); on one slot one
    multirun a method, the longest first."""
    spec = methods.task_comparison("rvm1")
    names = methods.choose_methods(spec, NINE)
    assert names == NINE.split(",")
    assert all(spec.seconds(m) for m in names)  # every one has its estimate
    head = ["python", "-m", "selfteach", "--multirun"]
    seeds, where = "seed=0,1,2,3,4", "hydra.sweep.dir=DIR"
    budget = [
        "stopping.max_labels=251",
        "stopping.target_g=1.1",
        "stopping.max_seconds=900",
        "stopping.final_fit=true",
        "adaptation.step_iterations=null",
    ]
    rules = {
        "rvm1_select_only": ["stopping.max_steps=51", "stopping.target_g=1.1", "stopping.max_seconds=900"],
        "rvm1_passive": ["stopping.max_seconds=900"],
    }
    assert launch.sweep_commands("DIR", names, range(5), ["x=1"], jobs=1, python="python") == [
        [*head, f"+experiment={m}", seeds, where, *SWEEP, *rules.get(m, budget), "x=1"]
        for m in sorted(names, key=lambda m: -spec.seconds(m))
    ]
    ran = []
    for estimate, cmd in launch.sweep_jobs("DIR", names, range(5), ["x=1"], jobs=2, python="python"):
        method, group = _experiment(cmd), _seeds(cmd).removeprefix("seed=").split(",")
        assert cmd == [*head, f"+experiment={method}", _seeds(cmd), where, *SWEEP, *rules.get(method, budget), "x=1"]
        assert estimate == spec.seconds(method) * len(group)
        ran += [(method, int(s)) for s in group]
    assert sorted(ran) == sorted((m, s) for m in names for s in range(5))  # every run once, on two slots


def test_a_comparison_terminated_ends_the_runs_it_started(tmp_path):
    """A SIGTERM to the process running the commands terminates and reaps its subprocesses before it exits, and
    the commands still waiting for a slot never start."""
    pidfile, later = tmp_path / "run.pid", tmp_path / "later"
    run = f"import os, time; open({str(pidfile)!r}, 'w').write(str(os.getpid())); time.sleep(60)"
    queued = f"open({str(later)!r}, 'w').write('started')"
    script = (
        "import sys; from selfteach.analysis.launch import run_commands; "
        f"sys.exit(run_commands([[sys.executable, '-c', {run!r}], [sys.executable, '-c', {queued!r}]], jobs=1))"
    )
    parent = subprocess.Popen([sys.executable, "-c", script], env={**os.environ, "PYTHONPATH": str(ROOT)})
    deadline = time.monotonic() + 60
    while not (pidfile.exists() and pidfile.read_text()):
        assert time.monotonic() < deadline and parent.poll() is None, "the run never started"
        time.sleep(0.05)
    child = int(pidfile.read_text())
    parent.send_signal(signal.SIGTERM)
    assert parent.wait(timeout=8) == 128 + signal.SIGTERM  # terminated at once, not killed after 10 s
    with pytest.raises(ProcessLookupError):  # terminated and reaped: no such process
        os.kill(child, 0)
    assert not later.exists()  # the queued command did not start


def test_on_a_launcher_the_methods_of_one_budget_share_a_multirun_over_every_seed(tmp_path):
    """--launcher: the launcher runs a multirun's jobs at once, so the methods under one set of overrides go in
    one multirun (none split by seeds) and the launcher's config is named in it; a method under overrides of its
    own, or under its own rules, has one of its own."""
    spec = methods.task_comparison("rvm1")
    commands = launch.sweep_commands(
        tmp_path, ["rvm1", "rvm1_random", "rvm1_passive"], range(8), ["x.y=1"], jobs=4, spec=spec, launcher="ray"
    )
    assert [(_experiment(c), _seeds(c)) for c in commands] == [  # the longest first: 75 s a run against 5 + 30
        ("rvm1_passive", "seed=0,1,2,3,4,5,6,7"),
        ("rvm1,rvm1_random", "seed=0,1,2,3,4,5,6,7"),
    ]
    assert all(c[-1] == "hydra/launcher=ray_cpu" and "x.y=1" in c for c in commands)
    assert not any("hydra.launcher.n_jobs" in a for c in commands for a in c)  # not joblib's
    units = methods.budget_runs(methods.task_comparison("planar3_lessons"), ["planar3_movement"], (11, 21))
    lessons = launch.sweep_commands(tmp_path, list(units.methods), [0, 1], jobs=1, spec=units, launcher="slurm_cpu")
    assert len(lessons) == 2 and all("hydra/launcher=slurm_cpu" in c and "seed=0,1" in c for c in lessons)
    with pytest.raises(ValueError, match="no launcher 'rya'.*ray_cpu"):
        launch.sweep_commands(tmp_path, ["rvm1"], [0], spec=spec, launcher="rya")


def test_compare_names_its_launcher_once(monkeypatch, tmp_path):
    """hydra/launcher=<name> among the overrides is --launcher: it goes to each multirun once, not to each run."""
    from selfteach.analysis import compare

    seen = {}

    def sweep(sweep_dir, methods, peers, seeds, overrides, jobs, quick, spec, resume, progress, launcher):
        seen.update(overrides=overrides, jobs=jobs, launcher=launcher)
        return 1

    monkeypatch.setattr(compare, "run_sweep", sweep)
    monkeypatch.setattr(compare, "write_report", lambda *a, **k: tmp_path / "report.md")
    compare.main(["--methods", "rvm1", "hydra/launcher=ray", "hydra.launcher.ray.init.num_cpus=2"])
    assert seen == {"overrides": ["hydra.launcher.ray.init.num_cpus=2"], "jobs": 1, "launcher": "ray_cpu"}
    compare.main(["--methods", "rvm1", "--launcher", "slurm", "--jobs", "3"])
    assert (seen["launcher"], seen["jobs"]) == ("slurm_cpu", 3)
    compare.main(["--methods", "rvm1"])
    assert (seen["launcher"], seen["jobs"]) == (None, 2)


@pytest.mark.slow
def test_a_tiny_comparison_runs_on_a_local_ray(tmp_path):
    """Two methods x one seed, smoke-sized, on the sweeps' Ray launcher (a local Ray of 2 CPUs): both runs finish
    in the sweep dir, the report reads them, and a run's records are those of the same run without Ray."""
    pytest.importorskip(
        "hydra_plugins.hydra_ray_launcher", reason="hydra-ray-launcher is not installed (pip install -e '.[cluster]')"
    )
    from helpers import records

    from selfteach.analysis import compare
    from selfteach.cli import compose_settings
    from selfteach.run.experiment import run_experiment

    sweep = tmp_path / "sweep"
    argv = ["--quick", "--methods", "rvm1,rvm1_random", "--seeds", "1", "--launcher", "ray", "--sweep-dir", str(sweep)]
    # no wall-clock stop in either run: a loaded machine would cut the Ray run where the run by hand goes on
    unhurried = "stopping.max_seconds=600"
    assert compare.main([*argv, "hydra.launcher.ray.init.num_cpus=2", unhurried]) == 0
    assert sorted(p.parent.name for p in sweep.glob("*/summary.json")) == ["rvm1_random_seed0", "rvm1_seed0"]
    assert (sweep / "multirun.yaml").is_file()  # one multirun ran both
    assert "hydra_ray_launcher" in (sweep / "multirun.yaml").read_text()
    text = (sweep / "report.md").read_text()
    assert "| `rvm1` |" in text and "| `rvm1_random` |" in text
    by_hand = tmp_path / "by_hand"
    run_experiment(
        compose_settings(["+experiment=rvm1", "seed=0", *launch.SWEEP_OVERRIDES, *launch.QUICK_BUDGET, unhurried]),
        by_hand,
    )
    assert records(sweep / "rvm1_seed0") == records(by_hand) and len(records(by_hand)) > 1
