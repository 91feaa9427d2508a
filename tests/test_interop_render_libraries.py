"""Off-screen rendering: a missing system library is named in one line before VTK is called."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from workbench.study import render


@pytest.fixture()
def no_vtk(monkeypatch):
    def fail():
        raise AssertionError("VTK was called although a library is missing")

    monkeypatch.setattr(render, "_pv", fail)
    monkeypatch.setattr(render.sys, "platform", "linux")


def test_the_loader_check_finds_present_and_absent_libraries():
    assert render._library_loadable("c", "libc.so.6")
    assert not render._library_loadable("no_such_library_h14b", "libno_such_library_h14b.so.9")


def test_missing_egl_is_one_clear_line(monkeypatch, tmp_path, no_vtk):
    monkeypatch.setattr(render, "_library_loadable", lambda name, soname: name != "EGL")
    monkeypatch.setattr(render, "_mesa_driver_present", lambda: True)
    with pytest.raises(render.RenderUnavailable) as err:
        render.render_case(None, {"element_von_mises_pa": np.zeros(1)}, tmp_path)
    msg = str(err.value)
    assert "\n" not in msg
    assert "libEGL.so.1 (package libegl1)" in msg and "libGL.so.1" not in msg
    assert "apt-get install libgl1 libegl1 libgl1-mesa-dri" in msg
    assert "study.render = false" in msg
    assert not list(tmp_path.iterdir())


def test_missing_mesa_driver_on_a_headless_machine(monkeypatch, no_vtk):
    monkeypatch.setattr(render, "_library_loadable", lambda name, soname: True)
    monkeypatch.setattr(render, "_mesa_driver_present", lambda: False)
    monkeypatch.delenv("DISPLAY", raising=False)
    assert render.missing_render_libraries() == [
        "the Mesa DRI drivers, swrast_dri.so (package libgl1-mesa-dri)"
    ]
    monkeypatch.setenv("DISPLAY", ":0")  # with an X server the GLX driver of the display is used
    assert render.missing_render_libraries() == []


def test_driver_search_honours_libgl_drivers_path(monkeypatch, tmp_path):
    monkeypatch.setattr(render, "MESA_DRI_GLOBS", ())
    monkeypatch.setenv("LIBGL_DRIVERS_PATH", str(tmp_path))
    assert not render._mesa_driver_present()
    (tmp_path / "swrast_dri.so").write_bytes(b"")
    assert render._mesa_driver_present()


def test_a_present_but_broken_library_is_refused_not_a_segfault(monkeypatch, tmp_path, no_vtk):
    """Issue 21: libEGL in the loader cache but not loadable killed a rendering study with a
    segmentation fault and nothing on stderr. The check renders once in a child process, so
    the native crash happens there and becomes one line naming the signal."""
    monkeypatch.setattr(render, "_library_loadable", lambda name, soname: True)
    monkeypatch.setattr(render, "_mesa_driver_present", lambda: True)
    monkeypatch.setattr(render, "_probe_result", {})
    monkeypatch.delenv(render.PROBE_PASSED_ENV, raising=False)
    crash = "import os, signal; os.kill(os.getpid(), signal.SIGSEGV)"
    monkeypatch.setattr(render, "PROBE_SCRIPT", crash)
    with pytest.raises(render.RenderUnavailable) as err:
        render.render_case(None, {"element_von_mises_pa": np.zeros(1)}, tmp_path)
    msg = str(err.value)
    assert "\n" not in msg
    assert "killed by signal SIGSEGV" in msg and "study.render = false" in msg
    assert not list(tmp_path.iterdir())
    assert render.PROBE_PASSED_ENV not in render.os.environ


def test_the_probe_reports_exit_codes_and_passes_on_this_machine(monkeypatch):
    monkeypatch.setattr(render, "_probe_result", {})
    assert render.probe_render("raise SystemExit('no EGL display')") == (
        "exited with 1: no EGL display"
    )
    assert render.probe_render("import time; time.sleep(5)", timeout_s=0.5) == (
        "did not finish within 0.5 s"
    )
    if render.missing_render_libraries():  # pragma: no cover - a machine without Mesa/EGL
        pytest.skip("no off-screen rendering on this machine")
    monkeypatch.delenv(render.PROBE_PASSED_ENV, raising=False)
    assert render.probe_render() is None


def test_a_rendering_study_is_refused_before_any_case_runs(monkeypatch, tmp_path):
    """The probe runs in the study's parent before the first case, not after its dynamics."""
    from workbench.study import runner
    from workbench.study.study import load_study

    monkeypatch.setattr(render, "missing_render_libraries", lambda: [])
    monkeypatch.setattr(render, "probe_render", lambda: "was killed by signal SIGSEGV")

    def no_case(*a, **k):
        raise AssertionError("a case ran although rendering cannot work")

    monkeypatch.setattr(runner, "map_unordered", no_case)
    study = load_study(Path(__file__).parents[1] / "studies" / "crack_depth.toml", quick=True)
    assert study.settings.render
    with pytest.raises(render.RenderUnavailable, match="SIGSEGV"):
        runner.run_study(study, results_root=tmp_path, progress=False)
