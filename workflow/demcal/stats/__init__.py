"""Statistics of the calibration: designs, screening, response surfaces, desirability, figures.

Number-making and figure-making are separate modules so Snakemake rules can call either:

* ``designs``      generation (classic PB, Box-Behnken 3-7, CCD), validation, coding, run order
* ``tables``       CSV readers whose errors name file, row and column
* ``screening``    Plackett-Burman effects / ANOVA / significance order (Lenth when saturated)
* ``rsm``          quadratic OLS in coded units, ANOVA (partial SS), fit statistics, reduction
* ``desirability`` Derringer-Suich optimisation, multi-start, the set of target-hitting solutions
* ``optimum``      which target-hitting solution to verify (``optimisation.choose``)
* ``verification`` the verification summary: simulated angles at the optimum against the target
* ``plots``        Pareto, half-normal, diagnostics, response surfaces (PNG, Agg)
* ``reanalysis``   the analysis of run tables you already have, writing every table and figure
  (``reanalyze_cli`` is `demcal reanalyze`; the workflow's analysis rules call it too)

Factor names are any identifier; model terms are ``a``, ``a:b``, ``a^2`` (with X-numbered factors
the paper's ``X4``, ``X4X6``, ``X4^2``), see ``rsm.term_name``.

See docs/designs.md for the definitions and where pyDOE3 differs from the classic tables.
"""
