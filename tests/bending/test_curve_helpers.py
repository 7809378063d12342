"""The pure helpers of the bending script (no YADE): clusters over bonds, curve smoothing,
failure detection and the stress curve."""
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "yade_scripts"))
from demcal_yade.bend_curve import load_dropped, moving_mean, stress_curve  # noqa: E402
from demcal_yade.clusters import clusters  # noqa: E402
from demcal_yade.io import SimulationFailed  # noqa: E402


def test_clusters_join_particles_over_bonds_of_any_member():
    # particle 1 is a clump of spheres 1 and 2; a bond to either member joins it
    pids = [[0], [1, 2], [3], [4]]
    assert clusters(pids, [(0, 2), (1, 3)]) == [3, 1]
    assert clusters(pids, []) == [1, 1, 1, 1]


def test_moving_mean_averages_the_last_w_values():
    assert moving_mean([2.0, 4.0, 6.0, 8.0], 2) == [2.0, 3.0, 5.0, 7.0]


def test_failure_needs_the_drop_to_last_over_the_post_peak_travel():
    rise = [(0.001 * k, float(k), 0.0) for k in range(1, 11)]           # peak 10 N at 10 mm
    low = [(0.010 + 0.001 * k, 1.0, 0.0) for k in range(1, 6)]          # 1 N for 5 mm after it
    assert load_dropped(rise + low, 1, 0.5, 0.004)
    assert not load_dropped(rise + low, 1, 0.5, 0.006)                  # not yet far enough past the peak
    assert not load_dropped(rise, 1, 0.5, 0.004)                        # still rising


def test_stress_curve_starts_at_the_first_touch():
    samples = [(-0.001, 0.0, 0.0), (0.001, 0.0, 0.0), (0.002, 2.0, 1.0), (0.003, 4.0, 3.0), (0.004, 6.0, 5.0)]
    curve = stress_curve(samples, 1, 10.0)
    assert [round(c[0], 12) for c in curve] == [0.0, 0.001, 0.002, 0.003]
    assert [c[1] for c in curve] == [0.0, 20.0, 40.0, 60.0]
    with pytest.raises(SimulationFailed, match="never reached"):
        stress_curve([(0.001, 0.0, 0.0)] * 5, 1, 10.0)
