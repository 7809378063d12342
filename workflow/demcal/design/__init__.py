"""Design stages: the factors a stage varies, their coded <-> actual levels, and the run tables."""
