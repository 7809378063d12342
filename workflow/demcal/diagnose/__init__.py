"""Mismatch diagnosis: where (segment by segment) a calibrated simulation misses the recordings.

segments.py   the Segment record every test builds, and curve helpers
pile.py, compression.py, bending.py   segment definitions per laboratory test
noise.py      standardised residual against the combined seed + replicate noise
runs.py       Wald-Wolfowitz runs test for sign clustering along a curve
locate.py     all tests of all segments, the multiple-testing correction, plain-words summary
simulated.py  simulated run folders -> pile profiles (rendered, measured like photos), curves, scalars
build.py      the segments of every test a recordings folder holds
simulate.py   N cached seeds of the tests the recordings need (demcal locate --config)
figures.py, locate_cli.py   the `demcal locate` command and its figures
photograph.py simulated repose runs -> a recordings folder (a stand-in laboratory)
decide.py     which mechanism explains the located residual (issue 16's rule, linear in the signatures)
signatures.py, signatures_cli.py   each mechanism's paired effect per segment, cached (`demcal signatures`)
baseline.py   the calibrated parameters a diagnosis may re-tune, coded, and their bounds
evidence.py   located rows -> the residual, noise, sensitivity and signature vectors decide.py weighs
diagnosis.py, diagnose_cli.py   `demcal diagnose`: locate -> weigh -> decide -> refit (re-simulated) -> write
twin.py, twin_cli.py   `demcal twin`: recordings from YADE with a hidden mechanism, concealed
twin_setting.py  strength S -> the mechanism's setting and the config overlay
conceal.py    the secant loop that re-tunes a baseline parameter to hide a headline change
instruments.py   the twin's camera (tilt, light, JPEG) and load cell + logger
"""
