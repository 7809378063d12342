"""`demcal locate --config --seeds` simulates what the recordings need in real YADE (2 tiny repose
runs), and a second call reuses the cached runs instead of simulating again."""
import re
import json

import pytest

from demcal.cli import main
from tests.physics.yade_helpers import requires_yade

pytestmark = [pytest.mark.yade, pytest.mark.slow, requires_yade]


def test_locate_simulates_two_seeds_then_reuses_them(tmp_path, capsys):
    rec = tmp_path / "rec"
    rec.mkdir()
    (rec / "recordings.yaml").write_text("pile:\n  angle_deg: {mean: 37.36, n: 5}\n")
    argv = ["locate", "--recordings", str(rec), "--out", str(tmp_path / "out"), "--config", "config/config.yaml",
            "--profile", "tiny", "--seeds", "2", "--levels", "docs/measurements/2026-12-16-locate/levels.json"]
    assert main(argv) == 0
    err = capsys.readouterr().err
    # progress while it runs: each run named with its folder and the runs of its batch not yet done
    assert re.search(r"repose seed 101: simulating in \S+ \(2 run\(s\) of this batch not yet done\)", err), err
    assert re.search(r"repose seed 102: simulating in \S+ \(1 run\(s\) of this batch not yet done\)", err), err
    rows = json.loads((tmp_path / "out" / "located.json").read_text())["rows"]
    (angle,) = rows
    assert angle["segment"] == "repose angle" and angle["n_sim"] == 2 and 10 < angle["sim_mean"] < 70
    assert main(argv) == 0  # cached: no YADE this time
    err = capsys.readouterr().err
    assert "repose seed 101: cached" in err and "simulating" not in err
    assert json.loads((tmp_path / "out" / "located.json").read_text())["rows"][0]["sim_mean"] == angle["sim_mean"]
