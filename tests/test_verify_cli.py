"""``workbench verify``: runs, JSON parses with the stable keys, failures give a non-zero exit,
and a deliberately wrong input makes a real case fail."""

import json

import pytest

from workbench.commands.main import main
from workbench.verify import core
from workbench.verify.core import REGISTRY, Check, case, load_cases, run_case
from workbench.verify.report import JSON_KEYS, as_records, format_table, markdown_report

STABLE = set(JSON_KEYS)


def test_verify_json_on_a_small_selection(capsys):
    rc = main(["verify", "--only", "life.paris*,life.mts*", "--json"])
    cap = capsys.readouterr()
    assert rc == 0, cap.out
    records = json.loads(cap.out)
    assert {r["case"] for r in records} == {
        "life.paris_closed_vs_numeric",
        "life.paris_m2_log",
        "life.mts_mode_II",
    }
    for r in records:
        assert STABLE <= set(r)
        assert r["passed"] is True and r["stage"] == "life"
    # one progress line per case on stderr
    assert cap.err.count("life.") == 3


def test_verify_table_lists_every_column(capsys):
    assert main(["verify", "--only", "life.units", "--no-progress"]) == 0
    out = capsys.readouterr().out
    for word in (
        "case",
        "quantity",
        "reference",
        "computed",
        "error",
        "tolerance",
        "result",
        "source",
        "pass",
    ):
        assert word in out


@pytest.fixture
def failing_case():
    load_cases()
    name = "zz_test.always_fails"

    @case(name, stage="test", quick=True)
    def _fails():
        return [Check("one", 2.0, 1.0, "test", 1e-3, "rel")]

    @case(name + "_raises", stage="test", quick=True)
    def _raises():
        raise RuntimeError("boom")

    try:
        yield name
    finally:
        REGISTRY.pop(name, None)
        REGISTRY.pop(name + "_raises", None)


def test_failing_case_gives_non_zero_exit(capsys, failing_case):
    rc = main(["verify", "--only", failing_case + "*", "--json"])
    records = json.loads(capsys.readouterr().out)
    assert rc == 1
    assert [r["passed"] for r in records] == [False, False]
    raised = [r for r in records if r["case"].endswith("_raises")][0]
    assert "boom" in raised["message"] and raised["computed"] is None  # NaN -> null: valid JSON


def test_registered_throwaway_case_is_removed(failing_case):
    pass  # the fixture's finally must leave the registry clean for the other tests


def test_registry_clean_after_fixture():
    assert not any(n.startswith("zz_test.") for n in load_cases())


def test_unknown_pattern_is_an_error(capsys):
    assert main(["verify", "--only", "no_such_case_anywhere"]) == 2
    assert "selects no case" in capsys.readouterr().err


def test_wrong_exponent_input_fails_a_real_case():
    good = run_case("life.paris_closed_vs_numeric")
    bad = run_case("life.paris_closed_vs_numeric", exponent_error=0.05)
    assert all(r.passed for r in good)
    assert not any(r.passed for r in bad)


def _registered(name):
    load_cases()
    if name not in REGISTRY:
        pytest.skip(f"{name} has not landed yet")
    return REGISTRY[name]


def test_face_displacement_instead_of_jump_fails_the_sif_case():
    # jump_factor = 1 applies the one-face formula to the jump (the classic factor-2
    # error, workbench.fracture.sif.jump_coefficients): every K check must fail.
    # The right input (jump_factor = 2, the default) is proved by the fracture tests.
    c = _registered("fracture.inclined")
    bad = run_case(c.name, jump_factor=1.0)
    assert bad and not any(r.passed for r in bad), [(r.quantity, r.error) for r in bad]


@pytest.mark.slow
def test_face_displacement_fails_the_sent_case_and_the_right_input_passes():
    c = _registered("fracture.sent")
    assert all(r.passed for r in run_case(c.name))
    assert not any(r.passed for r in run_case(c.name, jump_factor=1.0))


def test_list_and_write_docs(tmp_path, capsys):
    assert main(["verify", "--only", "life.units", "--list"]) == 0
    assert "life.units" in capsys.readouterr().out
    out = tmp_path / "verification.md"
    assert main(["verify", "--only", "life.units", "--no-progress", "--write-docs", str(out)]) == 0
    text = out.read_text()
    assert "commit:" in text and "date:" in text and "| life.units |" in text


def test_report_helpers_on_results():
    results = run_case("life.mts_mode_II")
    recs = as_records(results)
    json.dumps(recs, allow_nan=False)
    assert "4 checks" in format_table(results)
    md = markdown_report(results, command="x", wall_seconds=0.1, commit="abc")
    assert "`abc`" in md and "## Summary by stage" in md


def test_select_quick_and_pattern():
    quick = core.select("life.*", quick=True)
    assert quick and all(c.quick for c in quick)


def test_verify_jobs_gives_the_serial_records_in_the_same_order():
    # issue 23: the verification (and validation) cases run in worker processes like the
    # studies; the records are those of the serial run, in the cases' order
    from workbench.commands.verify import selected_cases
    from workbench.verify.report import as_records, run_cases

    cases = selected_cases("life.paris_closed_vs_numeric,life.paris_m2_log,life.units", quick=True)
    assert len(cases) >= 2
    serial = as_records(run_cases(cases, progress=None))
    parallel = as_records(run_cases(cases, progress=None, jobs=2))
    for rec in serial + parallel:
        rec.pop("seconds")
    assert parallel == serial


def test_verify_jobs_out_of_range_is_refused_before_any_case(capsys):
    from workbench.commands.main import main

    assert main(["verify", "--only", "life.units", "--jobs", "0"]) == 2
    err = capsys.readouterr().err
    assert "--jobs" in err and "[1, 256]" in err
