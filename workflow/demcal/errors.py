"""Errors that reach the user as one clear line (no traceback)."""


class UserError(Exception):
    """Bad input: the message names the file, row/field and the fix."""
