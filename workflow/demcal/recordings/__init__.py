"""Laboratory recordings as input: a folder with recordings.yaml (format: docs/recordings.md).

load.load_recordings reads and validates everything (photos measured, curves checked) so a bad
recording stops the user with one UserError naming the file and the field, before any simulation.
"""
from demcal.recordings.load import Recordings, load_recordings  # noqa: F401
