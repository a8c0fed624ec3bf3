"""The one error an evaluator raises for its user: it cannot start where it was asked to run."""


class EvaluatorError(ValueError):
    """The backend is missing or unreachable, or cannot hold the workers asked for; one line, no traceback."""
