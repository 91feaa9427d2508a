"""A study uses the machine's cores by default when it has more than one case."""

import os

import pytest

from workbench.study import parallel
from workbench.study.parallel import default_jobs, map_unordered


@pytest.fixture
def cores(monkeypatch):
    def set_cores(n):
        monkeypatch.setattr(os, "sched_getaffinity", lambda pid: set(range(n)), raising=False)

    return set_cores


def test_default_jobs_is_one_per_core_and_at_most_one_per_case(cores):
    cores(2)
    assert default_jobs(4) == 2
    assert default_jobs(1) == 1
    assert default_jobs(0) == 1
    cores(8)
    assert default_jobs(4) == 4
    cores(1)
    assert default_jobs(10) == 1


def test_jobs_none_runs_in_processes_when_there_are_several_items(cores, monkeypatch):
    cores(2)
    seen = []

    class Pool:  # records the worker count instead of spawning interpreters
        def __init__(self, max_workers, **kw):
            seen.append(max_workers)
            raise RuntimeError("stop")

    monkeypatch.setattr(parallel, "ProcessPoolExecutor", Pool)
    with pytest.raises(RuntimeError, match="stop"):
        list(map_unordered(divmod, [(7, 2), (9, 4), (5, 5)], jobs=None))
    assert seen == [2]
    # a single item stays in this process
    assert list(map_unordered(divmod, [(7, 2)], jobs=None)) == [(0, (3, 1))]


def test_the_study_command_leaves_jobs_to_the_default():
    from workbench.commands.main import build_parser

    args = build_parser("study").parse_args(["study", "studies/crack_depth.toml"])
    assert args.jobs is None
    args = build_parser("study").parse_args(["study", "studies/crack_depth.toml", "--jobs", "1"])
    assert args.jobs == 1


def test_run_study_defaults_to_the_core_count(cores, monkeypatch, tmp_path):
    from workbench.study import runner
    from workbench.study.study import load_study

    cores(2)
    study = load_study("studies/crack_depth.toml", quick=True)
    got = {}

    def fake_map(func, tasks, jobs, scheduler):
        got["jobs"] = jobs
        got["progress"] = [t[3] for t in tasks]
        return iter(())

    monkeypatch.setattr(runner, "map_unordered", fake_map)
    monkeypatch.setattr(runner, "write_outputs", lambda *a: {})
    runner.run_study(study, results_root=tmp_path)
    assert got["jobs"] == 2
    assert got["progress"] == [None] * len(study.cases)  # no per-case bars from workers
