"""Physics that runs inside YADE (Debian's python3 + libyade), self-contained.

Nothing here imports the venv's `demcal` package: scripts read one resolved JSON (every parameter,
SI units) and write JSON/CSV into an output folder. Modules that do not need YADE (pair naming,
JKR formulas, particle generation) import no `yade`, so the venv's tests can check them too.
"""
