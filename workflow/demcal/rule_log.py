"""Send a Snakemake `script:` rule's stdout/stderr to its log file."""
import sys


def to_log(smk):
    fh = open(smk.log[0], "w", buffering=1)
    sys.stdout = sys.stderr = fh
    return fh
