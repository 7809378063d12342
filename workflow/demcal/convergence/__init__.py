"""Convergence study: refinement ladders of a profile (`ladders`), the paired verdicts on the
shifts they cause (`verdicts`), and its figure (`figures`)."""
from demcal.convergence.ladders import (BASE, COST_EXPONENT, KNOB_MINIMUM, cost_multiplier,  # noqa: F401
                                        refinement_factors, variant_name, variants)
from demcal.convergence.verdicts import (convergence_table, ladder_markdown, ladder_table,  # noqa: F401
                                         paired_shift, profile_verdicts, seeds_to_decide, t95, to_markdown)
