"""Command-line options shared by the one-run CLIs (`demcal repose`, `demcal bending`): the same
config, profile, seed and factor levels select a run in both."""


def add_run_selection(p) -> None:
    p.add_argument("--config", default=None, help="study config (default config/config.yaml)")
    p.add_argument("--profile", required=True, help="fidelity profile: tiny, quick, standard, paper")
    p.add_argument("--seed", type=int, required=True)
    p.add_argument("--set", action="append", default=[], metavar="FACTOR=VALUE",
                   help="a factor's level in actual units, e.g. --set X9=0.53 (repeatable)")
