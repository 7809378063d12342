"""Mismatch diagnosis: where (segment by segment) a calibrated simulation misses the recordings.

segments.py   the Segment record every test builds, and curve helpers
pile.py, compression.py, bending.py   segment definitions per laboratory test
noise.py      standardised residual against the combined seed + replicate noise
runs.py       Wald-Wolfowitz runs test for sign clustering along a curve
locate.py     all tests of all segments, the multiple-testing correction, plain-words summary
"""
