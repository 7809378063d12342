"""Statistics of the calibration: designs, screening, response surfaces, desirability, figures.

Number-making and figure-making are separate modules so Snakemake rules can call either:

* ``designs``      generation (classic PB, Box-Behnken 3-7, CCD), validation, coding, run order
* ``tables``       CSV readers whose errors name file, row and column
* ``screening``    Plackett-Burman effects / ANOVA / significance order (Lenth when saturated)
* ``rsm``          quadratic OLS in coded units, ANOVA (partial SS), fit statistics, reduction
* ``desirability`` Derringer-Suich optimisation, multi-start, the set of target-hitting solutions
* ``plots``        Pareto, half-normal, diagnostics, response surfaces (PNG, Agg)

See docs/designs.md for the definitions and where pyDOE3 differs from the classic tables.
"""
