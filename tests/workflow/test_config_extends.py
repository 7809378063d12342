"""A config with `extends:` means the same to `demcal repose/bending --config` as to Snakemake."""
import yaml

from demcal.config import load_config
from demcal.paths import ROOT


def test_cli_loader_resolves_extends_like_the_workflow(tmp_path):
    tiny = load_config(ROOT / "config" / "tiny.yaml")
    assert tiny["profile"] == "tiny"                      # from tiny.yaml
    assert tiny["materials"]["RRS"]["density"] == 1130.0  # from config/config.yaml, its base
    over = tmp_path / "bigger.yaml"
    over.write_text(yaml.safe_dump({"extends": str(ROOT / "config" / "tiny.yaml"),
                                    "particles": {"RRS": {"radius_max": 3.5e-3}}}))
    cfg = load_config(over)
    assert cfg["particles"]["RRS"] == {"shape": "sphere", "radius_min": 2.0e-3, "radius_max": 3.5e-3}
    assert cfg["profile"] == "tiny"
