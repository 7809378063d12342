"""`demcal repose --profile-set KEY=VALUE` (convergence studies): checked before any simulation."""
import pytest

from demcal.config import load_config
from demcal.errors import UserError
from demcal.sim.options import with_profile_overrides
from demcal.sim.repose_params import repose_params


def test_override_reaches_the_yade_parameters_and_leaves_the_config_alone():
    cfg = load_config()
    base = repose_params(cfg, "tiny", 1, {})
    finer = repose_params(with_profile_overrides(cfg, "tiny", ["dt_safety=0.15"]), "tiny", 1, {})
    assert base["numerics"]["dt_safety"] == 0.3 and finer["numerics"]["dt_safety"] == 0.15
    # nothing else moves: the same seed, materials, geometry and factor levels
    assert {k: v for k, v in finer.items() if k != "numerics"} == {k: v for k, v in base.items() if k != "numerics"}
    assert cfg["profiles"]["tiny"]["dt_safety"] == 0.3


@pytest.mark.parametrize("item, match", [
    ("dt_safty=0.1", "no key 'dt_safty'"),
    ("dt_safety", "KEY=VALUE"),
    ("dt_safety=fast", "not a number"),
    ("dt_safety=3", "dt_safety"),  # schema: at most 1
    ("stiffness_reduction=0.5", "stiffness_reduction"),  # schema: at least 1
])
def test_bad_overrides_name_the_key(item, match):
    with pytest.raises(UserError, match=match):
        with_profile_overrides(load_config(), "tiny", [item])


def test_adhesion_rule_under_stiffness_reduction():
    """keep_pull_off leaves the surface energies alone; keep_separation_work multiplies them by
    k^(-2/5) (JKR separation work ~ gamma^(5/3) E^(-2/3) stays); a typo is refused by the schema."""
    cfg = load_config()
    k = cfg["profiles"]["tiny"]["stiffness_reduction"]
    pull_off = repose_params(cfg, "tiny", 1, {"X9": 0.5})
    assert pull_off["pairs"]["RRS-RRS"]["surface_energy"] == pytest.approx(0.5)
    cfg2 = load_config()
    cfg2["profiles"]["tiny"]["adhesion_under_stiffness_reduction"] = "keep_separation_work"
    work = repose_params(cfg2, "tiny", 1, {"X9": 0.5})
    assert work["pairs"]["RRS-RRS"]["surface_energy"] == pytest.approx(0.5 * k ** -0.4)
    assert "adhesion_under_stiffness_reduction" not in work["numerics"]   # a scaling rule, not a knob
    for pair, p in pull_off["pairs"].items():
        assert work["pairs"][pair]["surface_energy"] == pytest.approx(p["surface_energy"] * k ** -0.4)
    # the separation work at the reduced modulus equals the pull-off rule's at the full one
    e_ratio = 1.0 / k
    assert (k ** -0.4) ** (5 / 3) * e_ratio ** (-2 / 3) == pytest.approx(1.0)
    from demcal.config import validate_config
    cfg3 = load_config()
    cfg3["profiles"]["tiny"]["adhesion_under_stiffness_reduction"] = "keep_work"
    with pytest.raises(UserError, match="adhesion_under_stiffness_reduction"):
        validate_config(cfg3, source="test")
