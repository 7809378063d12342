"""The CPU seconds yade_runner records for a run are that child process' own (os.wait4), not the
wall time and not another thread's child: what benchmarks/time_to_calibration.py compares."""
from __future__ import annotations

import subprocess
import sys
import threading

import pytest

from demcal.sim.yade_runner import _run_measured

BUSY = "import time\nt = time.process_time()\nwhile time.process_time() - t < 0.6: pass\n"


def test_a_busy_child_reports_its_cpu_and_a_sleeping_one_almost_none(tmp_path):
    with open(tmp_path / "out.txt", "w") as out:
        rc, busy = _run_measured([sys.executable, "-c", BUSY], out, None)
        assert rc == 0 and busy >= 0.6
        rc, idle = _run_measured([sys.executable, "-c", "import time; time.sleep(0.8)"], out, None)
    assert rc == 0 and idle < 0.3 < busy


def test_two_children_in_threads_each_get_their_own(tmp_path):
    got = {}

    def one(name, code):
        with open(tmp_path / f"{name}.txt", "w") as out:
            got[name] = _run_measured([sys.executable, "-c", code], out, None)

    threads = [threading.Thread(target=one, args=("busy", BUSY)),
               threading.Thread(target=one, args=("idle", "import time; time.sleep(1.0)"))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert got["busy"][1] >= 0.6 and got["idle"][1] < 0.3


def test_exit_code_and_timeout(tmp_path):
    with open(tmp_path / "out.txt", "w") as out:
        assert _run_measured([sys.executable, "-c", "raise SystemExit(3)"], out, None)[0] == 3
        with pytest.raises(subprocess.TimeoutExpired):
            _run_measured([sys.executable, "-c", "import time; time.sleep(30)"], out, 0.5)
