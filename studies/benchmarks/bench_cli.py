"""Benchmark of the command line's start: ``workbench --help`` and every command's ``--help``.

Workbench: this tree. Baseline (same run): the tree of a named commit (default 0c5d2cc, the
last commit whose ``build_parser`` imported every command's module), extracted with
``git archive`` into a temporary folder. Each figure is the median wall time of ``--repeat``
runs of ``python -m workbench.commands ARGS`` (``workbench.cli`` in a baseline tree from before
the commands wing) in a fresh interpreter (and its CPU time, user +
system, which a loaded machine inflates less) (PYTHONPATH = the tree), the
two trees alternating so that both see the same load; the load average is printed with them.
The interpreter start alone (``python -c pass``) is printed too: it is part of every figure.

    python studies/benchmarks/bench_cli.py [--baseline REV] [--repeat N]

Prints one JSON line per command and one summary line.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _time(tree: Path, args: list[str]) -> tuple[float, float]:
    """(wall s, CPU s) of one run: the CPU time is what a loaded machine inflates least."""
    env = dict(os.environ, PYTHONPATH=str(tree), MPLBACKEND="Agg")
    t, c = time.perf_counter(), _cpu()
    subprocess.run(
        [sys.executable, *args], cwd=tree, env=env, stdout=subprocess.DEVNULL, check=False
    )
    return time.perf_counter() - t, _cpu() - c


def _entry(tree: Path) -> str:
    """The module that runs ``workbench`` in ``tree`` (the commands wing, or the former
    ``workbench.cli`` of an older baseline)."""
    return (
        "workbench.commands"
        if (tree / "workbench/commands/__main__.py").is_file()
        else "workbench.cli"
    )


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--baseline", default="0c5d2cc", help="commit of the baseline tree")
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    from workbench.commands.main import COMMANDS

    with tempfile.TemporaryDirectory() as tmp:
        base = Path(tmp)
        archive = subprocess.run(
            ["git", "-C", str(ROOT), "archive", a.baseline], capture_output=True, check=True
        ).stdout
        subprocess.run(["tar", "-x", "-C", str(base)], input=archive, check=True)
        rows = []
        python_start = statistics.median(_time(ROOT, ["-c", "pass"])[0] for _ in range(a.repeat))
        for name in [None, *(c.name for c in COMMANDS)]:
            args = [*([name] if name else []), "--help"]
            now, before = [], []
            for _ in range(a.repeat):
                before.append(_time(base, ["-m", _entry(base), *args]))
                now.append(_time(ROOT, ["-m", _entry(ROOT), *args]))
            row = {
                "command": f"workbench {name + ' ' if name else ''}--help",
                "seconds": round(statistics.median(w for w, _ in now), 3),
                "baseline_s": round(statistics.median(w for w, _ in before), 3),
                "cpu_s": round(statistics.median(c for _, c in now), 3),
                "baseline_cpu_s": round(statistics.median(c for _, c in before), 3),
                "load_avg_1min": round(os.getloadavg()[0], 2),
            }
            row["speedup"] = round(row["baseline_s"] / row["seconds"], 1)
            rows.append(row)
            print(json.dumps(row), flush=True)
    worst = max(rows, key=lambda r: r["seconds"])
    print(
        json.dumps(
            {
                "python_start_s": round(python_start, 3),
                "slowest": worst["command"],
                "slowest_s": worst["seconds"],
                "baseline": a.baseline,
                "all_within_0.5_s": all(r["seconds"] <= 0.5 for r in rows),
            }
        )
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
