"""numba's cache of a kernel is refreshed when any source it may call has changed.

numba keys a cached function by its own source file: a caller whose callee (in another
file) changed is loaded with the old callee. ``laws._jit.njit`` stamps every cache entry
with the SHA-256 of the sources and empties a stale entry before its first call.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from workbench.dynamics.laws import _jit

pytest.importorskip("numba")


class _Cache:
    def __init__(self, path):
        self.cache_path = str(path)
        self.flushes = 0

    def flush(self):
        self.flushes += 1


class _Dispatcher:
    def __init__(self, path):
        self._cache = _Cache(path)

        def kernel():
            return None

        self.py_func = kernel


def test_a_stamp_that_differs_empties_the_cache_once(tmp_path):
    d = _Dispatcher(tmp_path)
    assert _jit.refresh_if_stale(d, "a" * 64)  # no stamp yet: flushed, stamped
    assert d._cache.flushes == 1
    assert not _jit.refresh_if_stale(d, "a" * 64)  # same sources: the cache is kept
    assert d._cache.flushes == 1
    assert _jit.refresh_if_stale(d, "b" * 64)  # the sources changed
    assert d._cache.flushes == 2
    (stamp,) = tmp_path.glob("*.sources-sha256")
    assert stamp.read_text().strip() == "b" * 64


def test_the_fingerprint_moves_with_any_source_byte(tmp_path):
    (tmp_path / "a.py").write_text("x = 1\n")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "b.py").write_text("y = 2\n")
    f0 = _jit.sources_fingerprint(tmp_path)
    (tmp_path / "sub" / "b.py").write_text("y = 3\n")
    assert _jit.sources_fingerprint(tmp_path) != f0


_CALLER = """
{imp}
from pkg.callee import g

{deco}
def f(x):
    return g(x)
"""
_CALLEE = """
{imp}

{deco}
def g(x):
    return x + {k}
"""
_DECORATORS = {
    "workbench": ("from workbench.dynamics.laws._jit import njit", "@njit"),
    "numba": ("import numba", "@numba.njit(cache=True)"),
}
_RUN = """
import sys
from pathlib import Path
sys.path.insert(0, {root!r})
from workbench.dynamics.laws import _jit
_jit.FINGERPRINT = _jit.sources_fingerprint(Path({root!r}) / "pkg")
from pkg.caller import f
print(f(1))
"""


def _run(root: Path) -> int:
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    out = subprocess.run(
        [sys.executable, "-c", _RUN.format(root=str(root))],
        capture_output=True,
        text=True,
        env=env,
        check=True,
        timeout=300,
    )
    return int(out.stdout.split()[-1])


def _edit_callee_only(root: Path) -> None:
    """The callee returns x + 2; the caller's file keeps its bytes and its mtime."""
    caller, callee = root / "pkg" / "caller.py", root / "pkg" / "callee.py"
    st = caller.stat()
    callee.write_text(callee.read_text().replace("x + 1", "x + 2"))
    os.utime(caller, ns=(st.st_atime_ns, st.st_mtime_ns))


@pytest.mark.parametrize("decorator", ["workbench", "numba"])
def test_a_changed_callee_reaches_its_cached_caller(tmp_path, decorator):
    imp, deco = _DECORATORS[decorator]
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "caller.py").write_text(_CALLER.format(imp=imp, deco=deco))
    (pkg / "callee.py").write_text(_CALLEE.format(imp=imp, deco=deco, k=1))
    assert _run(tmp_path) == 2  # compiled and cached
    _edit_callee_only(tmp_path)
    got = _run(tmp_path)
    if decorator == "workbench":
        assert got == 3
    elif got == 3:  # the control: numba alone serves the stale caller (numba PR #8396)
        pytest.skip("this numba refreshes a caller whose callee changed: the stamp is redundant")
    else:
        assert got == 2
