"""One simulation: its parameters resolved and scaled for a profile, YADE run in Debian's python3,
and the `demcal repose` / `demcal bending` commands the workflow's simulation rule calls."""
