import json

from workbench.commands.main import main


def test_modes_json(tmp_path, capsys):
    rc = main(
        [
            "modes",
            "--no-crack",
            "--size",
            "2.5",
            "--count",
            "8",
            "--json",
            "--cache-dir",
            str(tmp_path),
        ]
    )
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    f = out["frequencies_hz"]
    assert len(f) == 8 and f == sorted(f)
    assert out["n_rigid"] == 6 and max(f[:6]) < 1.0 < f[6]
    assert out["dofs"] == 3 * out["nodes"]


def test_modes_bad_options(capsys):
    assert main(["modes", "--count", "0"]) == 2
    err = capsys.readouterr().err
    assert "--count" in err and "\n" == err[-1] and err.count("\n") == 1
    assert main(["modes", "--size", "-1"]) == 2
    assert "size_mm" in capsys.readouterr().err
