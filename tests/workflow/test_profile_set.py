"""`demcal repose --profile-set KEY=VALUE` (convergence studies): checked before any simulation."""
import pytest

from demcal.config import load_config
from demcal.errors import UserError
from demcal.sim.params import repose_params, with_profile_overrides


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
