# Python analysis package of demcal (runs in the venv; never imports yade).
__version__ = "0.1.0"
