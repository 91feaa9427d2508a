"""Adversarial sweep of the eight commands: bad inputs and file-system faults, each classified.

    python tests/fault_sweep.py [--out DIR] [--json FILE]

Not a pytest module (the fault-injection tests are ``tests/test_faults_*.py``); it is the
measurement behind the counts of docs/reliability.md. Every case runs ``workbench.commands.main.main``
in this process with a 300 s alarm and is classified by what happened:

- ``refusal``  exit 2 (1 for a study whose every case is refused) with one stderr line;
- ``handled``  a fault after the work (full disk) turned into one line with the result kept;
- ``accepted`` a valid request that must run (exit 0), e.g. an empty case file;
- bad outcomes: ``traceback``, ``internal`` (exit 3), ``crash`` (signal), ``hang`` (alarm),
  ``vague`` (several lines, or an expected word missing), ``silent`` (exit 0 where a
  refusal was expected).

File-system cases on a read-only and a full tmpfs need root and ``mount``; without them they
are skipped (and counted as such). Prints one line per case and a summary table.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

COARSE = ["--size", "3", "--front-size", "0.3"]
SIM = ["simulate", "--rigid-cage", "--duration", "0.001", "--no-progress"]
GOOD_KINDS = ("refusal", "handled", "accepted")


def build_cases(d: Path) -> list[tuple[str, str, list[str], str, list[str]]]:
    """(class, tag, argv, expected kind, words) for every case; inputs written under ``d``."""

    def w(name, text) -> str:
        p = d / name
        if isinstance(text, bytes):
            p.write_bytes(text)
        else:
            p.write_text(text, encoding="utf-8")
        return str(p)

    cases = []

    def add(cls, tag, argv, kind="refusal", words=()):
        cases.append((cls, tag, list(argv), kind, list(words)))

    # ---- class 8 / 5: options of the mesh and its crack
    opts = {
        "--crack-depth": ["0", "-1", "nan", "inf", "1e9"],
        "--crack-angle": ["-5", "90", "nan", "1e9"],
        "--crack-width": ["-0.1", "nan", "100", "5"],
        "--crack-pocket": ["-1", "25"],
        "--crack-corner": ["4", "-1"],
        "--size": ["0", "-1", "nan", "inf"],
        "--front-size": ["0", "nan", "10"],
    }
    for opt, vals in opts.items():
        for v in vals:
            add("8", f"mesh{opt}={v}", ["mesh", f"{opt}={v}"], words=[opt])
    for opt in ("--crack-depth", "--crack-pocket", "--size"):
        add("8", f"mesh{opt}=abc", ["mesh", f"{opt}=abc"], words=[opt])  # argparse's refusal
    add("8", "mesh_no_crack_and_depth", ["mesh", "--no-crack", "--crack-depth", "1"])
    add("8", "mesh_config_twice", ["mesh", "a.toml", "--config", "b.toml"])
    add("8", "mesh_config_missing", ["mesh", str(d / "missing.toml")], words=["missing.toml"])
    # ---- class 8 / 5: case files
    bodies = {
        "unknown_key": ("[cage]\nfoo = 1\n", "cage.foo"),
        "bad_type": ("[cage]\nwidth_mm = 'wide'\n", "cage.width_mm"),
        "bad_toml": ("[cage\n", "TOML"),
        "neg_pockets": ("[cage]\nn_pockets = -3\n", "n_pockets"),
        "nan_E": ("[cage_material]\nyoungs_modulus_mpa = nan\n", "cage_material"),
        "partial_material": ("[cage_material]\npoisson_ratio = 0.3\n", "required"),
        "rollers": ("[bearing]\nn_rollers = 2\n", "n_rollers"),
        "cracks_not_list": ("cracks = 5\n", "cracks"),
        "crack_location": ("[[cracks]]\nlocation = 'middle'\n", "location"),
        "threads0": ("[mesh]\nthreads = 0\n", "threads"),
        "algorithm": ("[mesh]\nalgorithm = 'magic'\n", "algorithm"),
        "ramp": ("[operating]\nspeed_ramp_s = -1\n", "speed_ramp_s"),
        "speed_nan": ("[operating]\ninner_speed_rpm = nan\n", "inner_speed_rpm"),
        "speed_1e9": ("[operating]\ninner_speed_rpm = 1e9\n", "n*dm"),
        "load_zero": ("[operating]\nradial_load_n = 0.0\n", "radial_load_n"),
        "reduction_modes": ("[reduction]\nn_modes = -1\n", "n_modes"),
        "duration": ("[dynamics]\nduration_s = -1\n", "duration_s"),
        "rate": ("[dynamics]\noutput_rate_hz = 0\n", "output_rate_hz"),
        "fracture_key": ("[fracture]\nfoo = 1\n", "fracture.foo"),
        "top_array": ("x = [1, 2]\n", "x"),
        "binary": (bytes(range(256)) * 4, "UTF-8"),
        "latin1": ('[cage]\nname = "caf\xe9"\n'.encode("latin-1"), "UTF-8"),
        "nul": ("[cage]\x00\n", "NUL"),
    }
    for name, (body, word) in bodies.items():
        p = w(f"cfg_{name}.toml", body)
        add("8", f"config_{name}/mesh", ["mesh", p], words=[word])
        add("8", f"config_{name}/simulate", [*SIM, p], words=[word])
    add("8", "config_folder", ["mesh", "--config", str(d)], words=["is a folder"])
    add("5", "config_empty", ["mesh", *COARSE, w("cfg_empty.toml", "")], kind="accepted")
    add(
        "5",
        "config_huge_load/mesh",
        ["mesh", *COARSE, w("cfg_load.toml", "[operating]\nradial_load_n = 1e12\n")],
        kind="accepted",  # meshing does not use the load ...
    )
    add("5", "config_huge_load/simulate", [*SIM, str(d / "cfg_load.toml")])  # ... the dynamics do
    # ---- class 5: modes
    for a, word in (
        (["--count", "0"], "--count"),
        (["--count", "100000"], "--count"),
        (["--sigma", "1e12"], "--sigma"),
        (["--sigma", "nan"], "--sigma"),
        (["--sigma", "0"], "--sigma"),
        (["--rigid-below-hz", "-1"], "--rigid-below-hz"),
        (["--rigid-below-hz", "nan"], "--rigid-below-hz"),
    ):
        add("5", f"modes{a[0]}={a[1]}", ["modes", *COARSE, *a], words=[word])
    # ---- class 2: size guards
    add("2", "mesh_size_0.1", ["mesh", "--size", "0.1"], words=["GiB", "--force"])
    add("2", "mesh_front_0.001", ["mesh", "--front-size", "0.001"], words=["GiB"])
    add("2", "modes_size_0.05", ["modes", "--size", "0.05", "--front-size", "0.03"], words=["GiB"])
    add("2", "simulate_rate_1e12", [*SIM, "--rate", "1e12"], words=["--rate", "GiB"])
    add("2", "simulate_duration_1e12", [*SIM, "--duration", "1e12"], words=[" h "])
    add("2", "simulate_warmup_100", [*SIM, "--warmup", "100"], words=["--warmup", " h "])
    add(
        "2",
        "reduce_fixed_cutoff_1e9",
        ["reduce", *COARSE, "--fixed-interface-cutoff-hz", "1e9"],
        words=[" h "],
    )
    add(
        "2",
        "specimen_tip_1e-7",
        ["specimen", "sent", "--a-over-w", "0.3", "--tip-over-a", "1e-7"],
        words=["GiB"],
    )
    add("2", "specimen_penny_tip_1e-6", ["specimen", "penny", "--tip-over-a", "1e-6"])
    # ---- reduce / simulate / specimen options
    for a in (
        ["--modes", "-1"],
        ["--modes", "100000"],
        ["--fixed-interface-cutoff-hz", "-5"],
        ["--fixed-interface-cutoff-hz", "nan"],
        ["--modes-cutoff-hz", "-1"],
        ["--guide-patches", "-1"],
        ["--guide-patches", "1000"],
        ["--guide-patches", "65"],
        ["--guide-patches", "nan"],
        ["--export", str(d / "afile")],
        ["--reduced-dir", str(d / "afile")],
    ):
        add("8", f"reduce{a[0]}={Path(a[1]).name}", ["reduce", *COARSE, "--modes", "4", *a])
    for a in (
        ["--duration", "0"],
        ["--duration", "-1"],
        ["--duration", "nan"],
        ["--rate", "0"],
        ["--rate", "-5"],
        ["--rate", "nan"],
        ["--rate", "1"],
        ["--damping", "-1"],
        ["--damping", "nan"],
        ["--warmup", "-1"],
        ["--modes-cutoff-hz", "-1"],
        ["--method", "euler"],
    ):
        add("8", f"simulate{a[0]}={a[1]}", [*SIM, *a])
    for a in (
        ["sent", "--a-over-w", "0"],
        ["sent", "--a-over-w", "0.95"],
        ["sent", "--a-over-w", "nan"],
        ["sent", "--a-over-w", "0.3", "--stress", "-1"],
        ["sent", "--a-over-w", "0.3", "--tip-over-a", "0"],
        ["sent", "--a-over-w", "0.3", "--tip-over-a", "0.5"],
        ["inclined", "--angle", "95"],
        ["inclined", "--angle", "nan"],
        ["edge", "--a-over-w", "0.5"],
        ["penny", "--stress", "nan"],
        ["surface", "--tip-over-a", "-1"],
    ):
        add("8", f"specimen_{'_'.join(a)}", ["specimen", *a])
    # ---- class 5 / 8: life
    L = ["life", "--a0", "0.1"]
    life = [
        (["--sigma-max", "0"], "--sigma-max"),
        (["--sigma-max", "-1"], "--sigma-max"),
        (["--sigma-max", "nan"], "--sigma-max"),
        (["--sigma-max", "100", "--R", "2"], "R"),
        (["--sigma-max", "100", "--sigma-min", "200"], "sigma"),
        (["--sigma-max", "100", "--material", ""], "material"),
        (["--sigma-max", "100", "--material", "cheese"], "material"),
        (["--sigma-max", "100", "--geometry", "tabulated"], "--y-table"),
        (["--sigma-max", "100", "--y-table", str(d / "none.csv")], "--y-table"),
        (["--sigma-max", "100", "--y-table", w("ybad.csv", "a_mm,Y\n1,x\n")], "--y-table"),
        (["--sigma-max", "100", "--y-table", w("yempty.csv", "a_mm,Y\n")], "--y-table"),
        (["--sigma-max", "100", "--paris-C", "1e-11"], "--paris"),
        (["--sigma-max", "100", "--paris-units", "furlong"], "--paris-units"),
        (["--sigma-max", "100", "--delta-K-th", "-1"], "--delta-K-th"),
        (["--sigma-max", "100", "--yield-strength", "0"], "--yield-strength"),
        (["--sigma-max", "100", "--ligament", "-1"], "--ligament"),
        (["--sigma-max", "100", "--geometry-factor", "nan"], "--geometry-factor"),
        (["--history", str(d / "none.txt")], "--history"),
        (["--history", w("h_empty.txt", "")], "--history"),
        (["--history", w("h_text.txt", "stress\n10\nabc\n20\n")], "line 3"),
        (["--history", w("h_two.csv", "0,10\n1,200\n")], "2 columns"),
        (["--history", w("h_hdr.csv", "t,s\n0,10\n1,200\n")], "stress_mpa"),
        (["--history", w("h_const.txt", "50\n50\n50\n")], "constant"),
        (["--history", w("h_nan.txt", "10\nnan\n20\n")], "finite"),
        (["--history", w("h_bin.txt", b"\xff\xfe\x00")], "UTF-8"),
        (["--sigma-max", "100", "--history", w("h_ok.txt", "1\n5\n")], "--history"),
    ]
    for a, word in life:
        add("5", f"life_{'_'.join(Path(x).name for x in a)}", [*L, *a], words=[word])
    add("8", "life_no_a0", ["life", "--sigma-max", "100"], words=["--a0"])
    add("8", "life_a0_nan", ["life", "--a0", "nan", "--sigma-max", "100"], words=["--a0"])
    add("8", "life_action", ["life", "frobnicate"], words=["frobnicate"])
    add("8", "life_materials_file", ["life", "materials", "x"])
    add("8", "calibrate_no_file", ["life", "calibrate"])
    add("8", "calibrate_missing", ["life", "calibrate", str(d / "none.csv")])
    table = "case,table,a0_mm,sigma_max_mpa,cycles,propagates\n"
    add("8", "calibrate_columns", ["life", "calibrate", w("cal_cols.csv", "case,a0_mm\nx,1\n")])
    add(
        "5",
        "calibrate_nan_row",
        ["life", "calibrate", w("cal_nan.csv", table + "a,4,nan,10,1e6,yes\n")],
    )
    calib = str(ROOT / "tests" / "data" / "paper_tables.csv")
    add("5", "calibrate_K_C_0", ["life", "calibrate", calib, "--K-C", "0"], words=["--K-C"])
    add("5", "calibrate_K_C_1", ["life", "calibrate", calib, "--K-C", "1"], words=["no life"])
    add("8", "calibrate_units", ["life", "calibrate", calib, "--units", "parsecs"])
    add(
        "5",
        "life_paris_C_1e300",
        [*L, "--sigma-max", "100", "--paris-C", "1e300", "--paris-m", "3", "--no-threshold"],
        kind="accepted",
    )  # runs, with the warning checked in the tests
    # ---- class 6 / 8: studies
    S = '[study]\nname = "{}"\nparameter = "cracks[0].depth_mm"\nvalues = [1.0]\n'
    res = ["--results", str(d / "results"), "--no-progress"]
    for tag, name in {
        "dotdot": "..",
        "up": "../escape",
        "abs": "/tmp/abs",
        "hidden": ".hidden",
        "slash": "a/b",
        "backslash": "a\\\\b",
        "long": "x" * 200,
        "empty": "",
    }.items():
        add(
            "6",
            f"study_name_{tag}",
            ["study", w(f"st_name_{tag}.toml", S.format(name)), *res],
            words=["study.name"],
        )
    sb = '[study]\nname = "s"\n'
    pv = "parameter = 'cracks[0].depth_mm'\nvalues = [1]\n"
    studies = {
        "no_study": "x = 1\n",
        "study_str": "study = 'x'\n",
        "no_name": "[study]\n" + pv,
        "no_values": sb,
        "bad_param": sb + "parameter = 'cage.nothing'\nvalues = [1]\n",
        "param_syntax": sb + "parameter = '!!'\nvalues = [1]\n",
        "labels": sb + pv.replace("[1]", "[1, 2]") + "labels = ['a']\n",
        "chain": sb + "chain = 'magic'\n" + pv,
        "both": sb + pv + "cases = [{label = 'a'}]\n",
        "measure": sb + "sigma_measure = 'x'\n" + pv,
        "cycle": sb + "stress_cycle = 'x'\n" + pv,
        "material": sb + "material = 'cheese'\n" + pv,
        "duration": sb + "duration_s = -1\n" + pv,
        "quick_table": sb + pv + "quick = 3\n",
        "cases_bad": sb + "cases = [1, 2]\n",
        "static": sb + pv + "[study.static]\npocket_force_n = -1\n",
        "index": sb + "parameter = 'cracks[5].depth_mm'\nvalues = [1]\n",
        "value_type": sb + pv.replace("[1]", "['deep']"),
        "base": sb + pv + "[cage]\nwidth_mm = -1\n",
        "paper": sb + pv + "paper = 'no_such_paper'\n",
        "binary": bytes(range(256)),
        "latin1": (sb + 'title = "caf\xe9"\n').encode("latin-1"),
    }
    for name, body in studies.items():
        add("8", f"study_{name}", ["study", w(f"st_{name}.toml", body), *res])
    add("8", "study_missing", ["study", str(d / "none.toml")])
    add("8", "study_folder", ["study", str(d)], words=["folder"])
    depth = str(ROOT / "studies" / "crack_depth.toml")
    add("8", "study_jobs_0", ["study", depth, "--jobs", "0"], words=["--jobs"])
    add("8", "study_jobs_neg", ["study", depth, "--jobs", "-3"], words=["--jobs"])
    add(
        "8",
        "study_scheduler",
        [
            "study",
            depth,
            "--quick",
            "--scheduler",
            "tcp://127.0.0.1:1",
            "--results",
            str(d / "results_sched"),
        ],
        words=["scheduler"],
    )
    # ---- verify
    add("5", "verify_only_empty", ["verify", "--only", ""], words=["--only"])
    add("5", "verify_only_commas", ["verify", "--only", ","], words=["--only"])
    add("8", "verify_only_nothing", ["verify", "--only", "nothing_matches"], words=["--only"])
    add("4", "verify_params_folder", ["verify", "--write-parameters", str(d)], words=["folder"])
    add("4", "verify_params_txt", ["verify", "--write-parameters", str(d / "afile")])
    return cases


def build_fs_cases(d: Path, ro: Path | None, full: Path | None):
    """Class 4: output paths that are folders, lie under a file, are read-only or full."""
    cases = []
    afile = d / "afile"
    places = [(afile, "file"), (afile / "sub", "under_file"), (d, "dir")]
    if ro is not None:
        places.append((ro, "ro"))
    if full is not None:
        places.append((full, "full"))
    for where, tag in places:
        fault = "handled" if tag == "full" else "refusal"

        def target(name, where=where, tag=tag):
            return str(where if tag in ("file", "dir") else where / name)

        cases += [
            ("4", f"mesh_export_{tag}", ["mesh", *COARSE, "--export", target("m.vtu")], fault, []),
            ("4", f"simulate_output_{tag}", [*SIM, "--output", target("r.nc")], fault, []),
            (
                "4",
                f"verify_docs_{tag}",
                ["verify", "--only", "life.units", "--no-progress", "--write-docs", target("v.md")],
                fault,
                [],
            ),
            (
                "4",
                f"verify_params_{tag}",
                ["verify", "--write-parameters", target("p.md")],
                fault,
                [],
            ),
            (
                "4",
                f"mesh_cache_dir_{tag}",
                [
                    "mesh",
                    "--size",
                    "2.95",
                    "--front-size",
                    "0.3",
                    "--cache-dir",
                    str(afile if tag == "dir" else where),
                ],
                fault,
                [],
            ),
        ]
        if tag != "dir":
            cases.append(
                (
                    "4",
                    f"study_results_{tag}",
                    [
                        "study",
                        str(ROOT / "studies" / "crack_depth.toml"),
                        "--quick",
                        "--no-progress",
                        "--results",
                        target("results"),
                    ],
                    fault,
                    [],
                )
            )
    for ext in ("m.foo", "m", "m.vtu.bak"):
        cases.append(
            (
                "4",
                f"mesh_export_ext_{ext}",
                ["mesh", *COARSE, "--export", str(d / ext)],
                "refusal",
                ["extension"],
            )
        )
    return cases


def classify(rc, err: str, kind: str, words: list[str]) -> str:
    lines = [x for x in err.strip().splitlines() if not x.startswith("WARNING")]
    lines = [x for x in lines if "warnings.warn" not in x and "|" not in x[:60]]  # tqdm bars
    if "Traceback" in err:
        return "traceback"
    if rc == 3:
        return "internal"
    if isinstance(rc, int) and (rc < 0 or rc >= 128):
        return "crash"
    if kind == "accepted":
        return "accepted" if rc == 0 else "vague" if rc in (1, 2) else "crash"
    if rc == 0:
        return "silent"
    if rc in (1, 2) and len(lines) == 1 and all(wd in lines[0] for wd in words):
        # a fault after (or during) the work, on one line naming the path and the errno
        return "handled" if kind == "handled" else "refusal"
    return "vague"


def _alarm(signum, frame):
    raise TimeoutError("hang")


def run(cases, log):
    from workbench.commands.main import main

    out = []
    signal.signal(signal.SIGALRM, _alarm)
    for cls, tag, argv, kind, words in cases:
        err, std = io.StringIO(), io.StringIO()
        signal.alarm(300)
        try:
            with contextlib.redirect_stderr(err), contextlib.redirect_stdout(std):
                try:
                    rc = main(argv)
                except SystemExit as exit_:
                    rc = exit_.code if isinstance(exit_.code, int) else 2
            got = classify(rc, err.getvalue(), kind, words)
        except TimeoutError:
            rc, got = None, "hang"
        finally:
            signal.alarm(0)
        e = err.getvalue().strip().splitlines()
        out.append(
            {
                "class": cls,
                "tag": tag,
                "expected": kind,
                "got": got,
                "rc": rc,
                "message": e[-1] if e else "",
            }
        )
        print(f"{got:9s} [{cls}] {tag:40s} {(e[-1] if e else '')[:150]}", file=log, flush=True)
    return out


def mount_tmpfs(where: Path, options: str) -> bool:
    where.mkdir(parents=True, exist_ok=True)
    done = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(where)], capture_output=True
    )
    return done.returncode == 0


def main_(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=None, help="scratch folder (default: a temp folder)")
    ap.add_argument("--json", default=None, help="write every case's outcome here")
    args = ap.parse_args(argv)
    d = Path(args.out or tempfile.mkdtemp(prefix="wb_faults_"))
    d.mkdir(parents=True, exist_ok=True)
    os.environ["WORKBENCH_CACHE"] = str(d / "cache")
    (d / "afile").write_text("x")
    ro, full = d / "ro", d / "full"
    have_ro = mount_tmpfs(ro, "ro,size=64k")
    have_full = mount_tmpfs(full, "size=64k")
    if have_full:  # fill it: every write to it fails with ENOSPC
        with contextlib.suppress(OSError), open(full / "filler", "wb") as fh:
            while True:
                fh.write(b"\0" * 4096)
                fh.flush()
    try:
        cases = build_cases(d) + build_fs_cases(
            d, ro if have_ro else None, full if have_full else None
        )
        results = run(cases, sys.stdout)
    finally:
        for m, ok in ((ro, have_ro), (full, have_full)):
            if ok:
                subprocess.run(["umount", str(m)], capture_output=True)
    counts: dict[str, dict[str, int]] = {}
    for r in results:
        counts.setdefault(r["class"], {}).setdefault(r["got"], 0)
        counts[r["class"]][r["got"]] += 1
    kinds = sorted({r["got"] for r in results}, key=lambda k: (k not in GOOD_KINDS, k))
    print("\nclass  tried  " + "  ".join(f"{k:>9s}" for k in kinds))
    for cls in sorted(counts):
        n = sum(counts[cls].values())
        print(f"{cls:>5s}  {n:5d}  " + "  ".join(f"{counts[cls].get(k, 0):9d}" for k in kinds))
    total = {k: sum(c.get(k, 0) for c in counts.values()) for k in kinds}
    print(f"  all  {len(results):5d}  " + "  ".join(f"{total[k]:9d}" for k in kinds))
    if not (have_ro and have_full):
        print("(read-only / full tmpfs cases skipped: mount not permitted)")
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1) + "\n")
    return 0 if all(r["got"] in GOOD_KINDS for r in results) else 1


if __name__ == "__main__":
    sys.exit(main_())
