"""Stress nephograms rendered off-screen by PyVista (``Plotter(off_screen=True)`` + ``screenshot``).

Three views of one case, von Mises stress in MPa per element (cell data, no
smoothing, as the element results of an FE code), unlit in a perceptually uniform map, one
colour range for the three views, the crack root marked, the colour bar beside the part:

- ``nephogram_cage.png``   the whole cage, seen obliquely, the cracked pocket in front;
- ``nephogram_pocket.png`` the cracked pocket and its root, elements within
  ``pocket_radius`` of the crack root, seen from outside along the radius;
- ``nephogram_tip.png``    a zoom on the crack tip (notch root), elements within
  ``tip_radius``, colour scale of that zone.

The field is whatever the pipeline stored as ``element_von_mises_pa`` (see
``workbench.study.pipeline``: reduced stress modes x q at the instant of max
root stress, or the FE static solve of the ``static`` chain).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import glob
import os
import sys
from pathlib import Path

import numpy as np

from workbench.errors import WorkbenchError

WINDOW = (800, 600)
VTK_TETRA = 10

# The system libraries the PyPI VTK wheel needs to render off-screen on Linux (it dlopen()s them, so a
# missing one shows only at the first render, as a VTK error). On a headless machine VTK renders
# through EGL with Mesa's software rasteriser: libEGL.so.1 and libGL.so.1 (glvnd) and the Mesa DRI
# drivers (swrast_dri.so). .ci/run installs these Debian/Ubuntu packages; README "System libraries".
RENDER_LIBRARIES = (  # (ctypes name, soname, Debian/Ubuntu package)
    ("EGL", "libEGL.so.1", "libegl1"),
    ("GL", "libGL.so.1", "libgl1"),
)
MESA_DRI_GLOBS = (
    "/usr/lib/x86_64-linux-gnu/dri/*_dri.so",
    "/usr/lib/aarch64-linux-gnu/dri/*_dri.so",
    "/usr/lib64/dri/*_dri.so",
    "/usr/lib/dri/*_dri.so",
)
APT_PACKAGES = "libgl1 libegl1 libgl1-mesa-dri libxrender1 libxcursor1 libxft2 libxinerama1"


class RenderUnavailable(WorkbenchError):
    """Off-screen rendering cannot work on this machine (a system library is missing)."""


def _library_loadable(name: str, soname: str) -> bool:
    """True if the dynamic loader finds the library (what VTK's dlopen() will do)."""
    if ctypes.util.find_library(name):
        return True
    try:
        ctypes.CDLL(soname)
    except OSError:
        return False
    return True


def _mesa_driver_present() -> bool:
    extra = os.environ.get("LIBGL_DRIVERS_PATH", "").split(":")
    patterns = [os.path.join(d, "*_dri.so") for d in extra if d] + list(MESA_DRI_GLOBS)
    return any(glob.glob(p) for p in patterns)


def missing_render_libraries() -> list[str]:
    """The system libraries off-screen rendering needs that this machine lacks ("soname (package)")."""
    if not sys.platform.startswith("linux"):
        return []  # the macOS and Windows VTK wheels bring their own OpenGL path
    missing = [
        f"{soname} (package {package})"
        for name, soname, package in RENDER_LIBRARIES
        if not _library_loadable(name, soname)
    ]
    if not os.environ.get("DISPLAY") and not _mesa_driver_present():
        missing.append("the Mesa DRI drivers, swrast_dri.so (package libgl1-mesa-dri)")
    return missing


def check_render_libraries() -> None:
    """Raise ``RenderUnavailable`` with a one-line message naming what is missing or what broke,
    before VTK is called in this process.

    Two checks: the libraries are found (a cheap look-up), and one tiny off-screen image renders in
    a child process (``probe_render``). The second catches what the first cannot: a library in the
    loader cache that cannot be loaded or initialised (a broken driver, a wrong architecture), where
    VTK's render would kill the study with a segmentation fault and nothing on stderr."""
    missing = missing_render_libraries()
    if missing:
        raise RenderUnavailable(
            f"off-screen rendering needs {', '.join(missing)}, not found on this machine:"
            f" install them (Debian/Ubuntu: apt-get install {APT_PACKAGES}) or set"
            " study.render = false"
        )
    failure = probe_render()
    if failure is None:
        os.environ[PROBE_PASSED_ENV] = (
            "1"  # the study's workers, started after, need not probe again
        )
    else:
        raise RenderUnavailable(
            f"off-screen rendering fails on this machine: a test render in a child process {failure}"
            f" (a system library is present but broken; reinstall {APT_PACKAGES}) or set"
            " study.render = false"
        )


# The child's script: the smallest render through the same path as the nephograms (PyVista off
# screen, one screenshot). Run with ``sys.executable -c`` and PYVISTA_OFF_SCREEN=true.
PROBE_SCRIPT = (
    "import pyvista as pv\n"
    "pl = pv.Plotter(off_screen=True, window_size=(32, 32))\n"
    "pl.add_mesh(pv.Cube())\n"
    "img = pl.screenshot(None, return_img=True)\n"
    "pl.close()\n"
    "assert img.shape[0] == 32, img.shape\n"
)
PROBE_TIMEOUT_S = 120.0
PROBE_PASSED_ENV = (
    "WORKBENCH_RENDER_PROBED"  # set by ``check_render_libraries`` for child processes
)
_probe_result: dict[str, str | None] = {}


def probe_render(script: str | None = None, timeout_s: float = PROBE_TIMEOUT_S) -> str | None:
    """Render one 32 x 32 image in a child process: None when it works, else what happened
    ("was killed by signal SIGSEGV", "exited with 1: <last line of stderr>", "did not finish
    within 120 s"). The answer for the default script is kept for the life of the process
    (one probe per study, about a second)."""
    import signal
    import subprocess

    key = script or PROBE_SCRIPT
    if key in _probe_result:
        return _probe_result[key]
    if script is None and os.environ.get(PROBE_PASSED_ENV) == "1":
        return None  # a study's parent process probed before starting this worker
    try:
        proc = subprocess.run(
            [sys.executable, "-c", key],
            capture_output=True,
            text=True,
            timeout=timeout_s,
            env={**os.environ, "PYVISTA_OFF_SCREEN": "true"},
        )
    except subprocess.TimeoutExpired:
        answer: str | None = f"did not finish within {timeout_s:g} s"
    else:
        if proc.returncode == 0:
            answer = None
        elif proc.returncode < 0:
            try:
                name = signal.Signals(-proc.returncode).name
            except ValueError:
                name = str(-proc.returncode)
            answer = f"was killed by signal {name}"
        else:
            lines = [ln for ln in proc.stderr.strip().splitlines() if ln.strip()]
            answer = f"exited with {proc.returncode}: {lines[-1] if lines else 'no message'}"
    _probe_result[key] = answer
    return answer


def _pv():
    os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")
    import pyvista as pv

    pv.OFF_SCREEN = True
    try:  # VTK warns about the missing X server on a headless machine; the image is rendered anyway
        from vtkmodules.vtkCommonCore import vtkObject

        vtkObject.GlobalWarningDisplayOff()
    except ImportError:
        pass
    return pv


def tet_grid(
    points: np.ndarray,
    tets: np.ndarray,
    cell_values: np.ndarray | None = None,
    name: str = "von Mises (MPa)",
):
    pv = _pv()
    tets = np.asarray(tets, dtype=np.int64)
    cells = np.hstack([np.full((len(tets), 1), 4, dtype=np.int64), tets]).ravel()
    grid = pv.UnstructuredGrid(
        cells, np.full(len(tets), VTK_TETRA, dtype=np.uint8), np.asarray(points, dtype=float)
    )
    if cell_values is not None:
        grid.cell_data[name] = np.asarray(cell_values, dtype=float)
    return grid


def _crack_root_point(mesh, arrays) -> np.ndarray:
    front = arrays.get("front_points_m")
    if front is not None and len(front):
        return np.asarray(front, dtype=float).mean(axis=0)
    ids = arrays.get("root_element_ids")
    if ids is not None and len(ids):
        return mesh.points[mesh.tets[ids]].reshape(-1, 3).mean(axis=0)
    return mesh.points.mean(axis=0)


def _screenshot(pl, *points: np.ndarray):
    """(image, pixel (column, row) of each world point in it, None when off the image)."""
    img = np.asarray(pl.screenshot(None, return_img=True))
    where: list[tuple[float, float] | None] = []
    try:
        ren = pl.renderer
        h, w = img.shape[:2]
        sx, sy = w / pl.window_size[0], h / pl.window_size[1]
        for point in points:
            ren.SetWorldPoint(float(point[0]), float(point[1]), float(point[2]), 1.0)
            ren.WorldToDisplay()
            x, y, _ = ren.GetDisplayPoint()
            col, row = x * sx, h - y * sy
            where.append((float(col), float(row)) if 0 <= col < w and 0 <= row < h else None)
    finally:
        pl.close()
    return (img, *where)


# the colour map of the nephograms: perceptually uniform (viridis; Crameri et al., Nat. Commun.
# 11, 5444 (2020) on why rainbow maps such as jet misrepresent a field)
CMAP = "viridis"
CRACK_COLOUR = "#e6007e"  # magenta: not in viridis


def _compose(
    shot, path: Path, clim, cmap: str, title: str, subtitle: str, extend: str = "neither"
) -> None:
    """The rendered view beside a colour bar (outside the part), with the title, the measure and
    the instant, and an arrow at the crack root (drawn over the image: never hidden by the
    part), as one PNG (matplotlib, written atomically)."""
    img, crack = shot[0], shot[1]
    peak = shot[2] if len(shot) > 2 else None
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    from workbench.storage import atomic_write_bytes

    h, w = img.shape[:2]
    fig = plt.figure(figsize=(w / 100 + 1.6, h / 100 + 0.9), dpi=100, layout="constrained")
    gs = fig.add_gridspec(1, 2, width_ratios=[w / 100, 0.35])
    ax = fig.add_subplot(gs[0, 0])
    ax.imshow(img)
    ax.set_axis_off()
    near = (
        peak is not None and crack is not None and np.hypot(*np.subtract(peak, crack)) <= 0.03 * w
    )
    if crack is not None:
        dx = 0.12 * w if crack[0] < 0.75 * w else -0.12 * w
        ax.annotate(
            "crack root (max)" if near else "crack root",
            xy=crack,
            xytext=(crack[0] + dx, crack[1] - 0.14 * h),
            color=CRACK_COLOUR,
            fontsize=12,
            fontweight="bold",
            bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "none", "alpha": 0.85},
            arrowprops={"arrowstyle": "->", "color": CRACK_COLOUR, "lw": 2, "shrinkB": 4},
        )
    if peak is not None and not near:
        ax.annotate(
            "max",
            xy=peak,
            xytext=(
                peak[0] - 0.1 * w if peak[0] > 0.2 * w else peak[0] + 0.1 * w,
                peak[1] + 0.12 * h,
            ),
            color="black",
            fontsize=11,
            fontweight="bold",
            bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "none", "alpha": 0.85},
            arrowprops={"arrowstyle": "->", "color": "black", "lw": 1.5, "shrinkB": 3},
        )
    cax = fig.add_subplot(gs[0, 1])
    fig.colorbar(
        ScalarMappable(norm=Normalize(*clim), cmap=cmap),
        cax=cax,
        label="von Mises stress (MPa)",
        extend=extend,
    )
    fig.suptitle(title, fontsize=13)
    ax.set_title(subtitle, fontsize=10)
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    atomic_write_bytes(path, buf.getvalue())


def _plotter(pv):
    pl = pv.Plotter(off_screen=True, window_size=WINDOW)
    pl.set_background("white")
    return pl


def _add_field(pl, part, clim, show_edges: bool = False):
    """The element field, unlit (the colours are the map's), with the part's feature edges."""
    pl.add_mesh(
        part,
        scalars="von Mises (MPa)",
        cmap=CMAP,
        clim=clim,
        lighting=False,
        show_edges=show_edges,
        edge_color="#595959",
        line_width=0.5,
        show_scalar_bar=False,
    )
    try:
        pl.add_mesh(part.extract_feature_edges(30.0), color="black", line_width=1.0)
    except Exception:  # outlines help reading; a failure to extract them is not a failed image
        pass


def render_case(
    mesh,
    arrays: dict,
    out_dir: str | Path,
    title: str = "",
    pocket_radius_m: float = 6e-3,
    tip_radius_m: float | None = None,
    instant_s: float | None = None,
    field_note: str = "",
) -> dict[str, str]:
    """Write the three nephograms of a case; returns {name: file name}.

    The three views share one colour range (the element field's minimum to maximum over the
    whole cage), so a colour means the same stress in each; the field is drawn unlit in a
    perceptually uniform map (``CMAP``), the colour bar beside the part, the crack root marked,
    and the measure, the instant (``instant_s``) and the view's maximum written on the image.

    Raises ``RenderUnavailable`` (one line naming the missing system libraries) before VTK is called.
    """
    check_render_libraries()
    pv = _pv()
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    vm = np.asarray(arrays["element_von_mises_pa"], dtype=float) / 1e6
    grid = tet_grid(mesh.points, mesh.tets, vm)
    root = _crack_root_point(mesh, arrays)
    r_xy = np.hypot(root[0], root[1]) or 1.0
    e_r = np.array([root[0] / r_xy, root[1] / r_xy, 0.0])
    centroids = mesh.points[mesh.tets].mean(axis=1)
    dist = np.linalg.norm(centroids - root, axis=1)
    # one colour range for the three views: from the field's minimum to its maximum within the
    # pocket view (the crack's neighbourhood); a larger stress elsewhere (a contact patch)
    # saturates, and the colour bar and the subtitle say so
    near = dist <= pocket_radius_m
    top = float(np.nanmax(vm[near])) if near.any() else float(np.nanmax(vm))
    clim = (float(np.nanmin(vm)), top)
    if not clim[1] > clim[0]:
        clim = (clim[0], clim[0] + 1.0)
    saturated = float(np.nanmax(vm)) > clim[1] * (1 + 1e-9)
    instant = "" if instant_s is None else f" at t = {1e3 * float(instant_s):.2f} ms"
    what = f"von Mises stress per element{instant}" + (f" ({field_note})" if field_note else "")
    # the arrow "max" points at the element of the view's maximum (it may lie on a hidden face)
    files = {}

    # whole cage
    surf = grid.extract_surface(algorithm="dataset_surface")
    pl = _plotter(pv)
    _add_field(pl, surf, clim)
    centre = np.array([0.0, 0.0, 0.0])
    R = float(np.hypot(mesh.points[:, 0], mesh.points[:, 1]).max())
    pl.camera.focal_point = centre
    pl.camera.position = centre + 3.2 * R * e_r + np.array([0, 0, 2.2 * R])
    pl.camera.up = (0.0, 0.0, 1.0)
    _compose(
        _screenshot(pl, root, centroids[int(np.nanargmax(vm))]),
        out_dir / "nephogram_cage.png",
        clim,
        CMAP,
        f"{title}: whole cage" if title else "whole cage",
        f"{what}; max {vm.max():.1f} MPa"
        + (f" (colours saturate above {clim[1]:.1f} MPa)" if saturated else ""),
        extend="max" if saturated else "neither",
    )
    files["nephogram_cage"] = "nephogram_cage.png"

    # pocket root and crack-tip zoom: elements near the root
    if tip_radius_m is None:
        h_tip = float(
            np.cbrt(np.abs(mesh.element_volumes()[dist.argsort()[:50]]).mean() * 6 * np.sqrt(2))
        )
        tip_radius_m = max(8.0 * h_tip, 0.3e-3)
    views = (
        ("nephogram_pocket", pocket_radius_m, "cracked pocket"),
        ("nephogram_tip", tip_radius_m, "crack-root zoom"),
    )
    for name, radius, view in views:
        ids = np.flatnonzero(dist <= radius)
        if ids.size == 0:
            ids = dist.argsort()[:100]
        part = grid.extract_cells(ids).extract_surface(algorithm="dataset_surface")
        vals = part.cell_data["von Mises (MPa)"]
        pl = _plotter(pv)
        _add_field(pl, part, clim, show_edges=name == "nephogram_tip")
        pl.camera.focal_point = root
        pl.camera.position = root + 4.0 * radius * e_r
        pl.camera.up = (0.0, 0.0, 1.0)
        pl.enable_parallel_projection()
        pl.camera.parallel_scale = 0.75 * radius
        _compose(
            _screenshot(pl, root, centroids[ids[int(np.nanargmax(vm[ids]))]]),
            out_dir / f"{name}.png",
            clim,
            CMAP,
            f"{title}: {view}" if title else view,
            f"{what}; max in view {vals.max():.1f} MPa, within {1e3 * radius:.2g} mm of the root",
            extend="max" if saturated else "neither",
        )
        files[name] = f"{name}.png"
    return files


def image_is_blank(path: str | Path, min_std: float = 2.0) -> bool:
    """True if the PNG is one flat colour (its pixel standard deviation is below ``min_std``)."""
    from PIL import Image

    img = np.asarray(Image.open(path).convert("RGB"), dtype=float)
    return float(img.std()) < min_std


def compare_to_reference(path: str | Path, reference: str | Path) -> float:
    """``pyvista.compare_images`` error between an image file and a reference PNG."""
    pv = _pv()
    return float(pv.compare_images(pv.read(str(path)), pv.read(str(reference))))
