"""The two ways a replay render can fail that are the user's to fix, not bugs.

The CLI turns exactly these into a one-line message and exit code 2; anything else is a bug and keeps its
traceback.
"""


class ReplayError(Exception):
    """A replay file is missing, damaged, or does not match the replay format (file, key, what was expected)."""


class RenderError(Exception):
    """The requested output cannot be produced: unsupported extension, bad size, ffmpeg missing or failing."""
