"""Errors a user can act on."""


class MissionError(ValueError):
    """A mission file (or an override of it) is invalid.

    The message names the file, the line, the key, what was expected and, for a misspelling, the
    closest valid name. ``file``, ``line`` and ``key`` are also kept as attributes.
    """

    def __init__(self, message: str, *, file: str | None = None, line: int | None = None, key: str | None = None):
        super().__init__(message)
        self.file = file
        self.line = line
        self.key = key
