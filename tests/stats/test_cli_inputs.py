"""`demcal reanalyze` refuses bad input with one line naming file, row and column."""
import subprocess
import sys

import pytest

from paper_digits import PAPER
from demcal.cli import main

PB_F = PAPER / "table1_pb_factors.csv"
BBD_F = PAPER / "table4_bbd_factors.csv"


def test_as_printed_table2_refused_via_cli(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "demcal.cli", "reanalyze",
                           "--pb-runs", str(PAPER / "table2_pb_runs_as_printed.csv"), "--pb-factors", str(PB_F),
                           "--out", str(tmp_path / "o")], capture_output=True, text=True)
    assert proc.returncode != 0
    assert "X1 and X6" in proc.stderr and "table2_pb_runs_as_printed.csv" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "o" / "pb_significance.csv").exists()


def _write(path, text):
    path.write_text(text)
    return path


def _run(capsys, *args):
    rc = main(["reanalyze", *map(str, args)])
    err = capsys.readouterr().err
    return rc, err


def _bbd_runs_with(tmp_path, old, new):
    text = (PAPER / "table5_bbd_runs.csv").read_text().replace(old, new, 1)
    return _write(tmp_path / "runs.csv", text)


@pytest.mark.parametrize("old, new, where, what", [
    ("3,-1,1,0,0,43.23", "3,-1,abc,0,0,43.23", "runs.csv, row 3 (line 4), column 'X6'", "'abc'"),  # not a number
    ("5,0,0,-1,-1,30.73", "5,0,0,-1,-2,30.73", "runs.csv, row 5 (line 6), column 'X10'", "outside"),  # level -2
])
def test_bad_cell_named_by_row_and_column(tmp_path, capsys, old, new, where, what):
    runs = _bbd_runs_with(tmp_path, old, new)
    rc, err = _run(capsys, "--bbd-runs", runs, "--bbd-factors", BBD_F, "--out", tmp_path / "o")
    assert rc == 2 and where in err and what in err


def test_missing_response_column(tmp_path, capsys):
    runs = _bbd_runs_with(tmp_path, "repose_angle_deg", "angle")
    rc, err = _run(capsys, "--bbd-runs", runs, "--bbd-factors", BBD_F, "--out", tmp_path / "o")
    assert rc == 2 and "runs.csv, header (line 1)" in err and "'repose_angle_deg'" in err


def test_other_response_column_name(tmp_path, capsys):
    runs = _bbd_runs_with(tmp_path, "repose_angle_deg", "angle")
    rc, _ = _run(capsys, "--bbd-runs", runs, "--bbd-factors", BBD_F, "--response", "angle",
                 "--no-plots", "--out", tmp_path / "o")
    assert rc == 0 and (tmp_path / "o" / "bbd_models.json").exists()


def test_unknown_factor_column(tmp_path, capsys):
    runs = _bbd_runs_with(tmp_path, "X10,", "X11,")
    rc, err = _run(capsys, "--bbd-runs", runs, "--bbd-factors", BBD_F, "--out", tmp_path / "o")
    assert rc == 2 and "runs.csv, header (line 1), column 'X11'" in err and "unknown factor" in err


def test_unknown_factor_name_in_factor_table(tmp_path, capsys):
    # factor ids may be any identifier now (Z9 is fine, see test_free_names.py); '9Z' is not one
    f = _write(tmp_path / "f.csv", BBD_F.read_text().replace("X9,", "9Z,"))
    rc, err = _run(capsys, "--bbd-runs", PAPER / "table5_bbd_runs.csv", "--bbd-factors", f, "--out", tmp_path / "o")
    assert rc == 2 and "f.csv, row 3 (line 4), column 'factor'" in err and "identifier" in err


def test_low_not_below_high(tmp_path, capsys):
    f = _write(tmp_path / "f.csv", PB_F.read_text().replace("X5,static_friction,RRS-RRS,0.2,0.6",
                                                            "X5,static_friction,RRS-RRS,0.6,0.6"))
    rc, err = _run(capsys, "--pb-runs", PAPER / "table2_pb_runs.csv", "--pb-factors", f, "--out", tmp_path / "o")
    assert rc == 2 and "f.csv, row 5 (line 6), column 'high'" in err and "below" in err


def test_unknown_drop_term(capsys, tmp_path):
    rc, err = _run(capsys, "--bbd-runs", PAPER / "table5_bbd_runs.csv", "--bbd-factors", BBD_F,
                   "--drop", "X4,X7X9", "--out", tmp_path / "o")
    assert rc == 2 and "X7X9" in err


@pytest.mark.parametrize("args,msg", [
    (["--pb-runs", PAPER / "table2_pb_runs.csv"], "both --pb-runs and --pb-factors"),
    (["--target", "37.36", "--pb-runs", PAPER / "table2_pb_runs.csv", "--pb-factors", PB_F], "--target needs"),
    ([], "nothing to do"),
])
def test_incomplete_arguments(capsys, tmp_path, args, msg):
    rc, err = _run(capsys, *args, "--out", tmp_path / "o")
    assert rc == 2 and msg in err


def test_console_script_default_reduction(tmp_path):
    """Without --drop the reduced model is backward elimination; the entry point works end to end."""
    exe = [sys.executable, "-m", "demcal.cli"]
    proc = subprocess.run(exe + ["reanalyze", "--bbd-runs", str(PAPER / "table5_bbd_runs.csv"),
                                 "--bbd-factors", str(BBD_F), "--no-plots", "--out", str(tmp_path)],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    import json
    m = json.loads((tmp_path / "bbd_models.json").read_text())
    assert m["reduced"]["reduction"].startswith("backward elimination")
    assert "X4X9" in m["reduced"]["removed_terms"]


def test_bbd_level_not_on_the_grid(tmp_path, capsys):
    runs = _bbd_runs_with(tmp_path, "3,-1,1,0,0,43.23", "3,-1,0.5,0,0,43.23")
    rc, err = _run(capsys, "--bbd-runs", runs, "--bbd-factors", BBD_F, "--out", tmp_path / "o")
    assert rc == 2 and "runs.csv" in err and "Box-Behnken" in err and "X6" in err
