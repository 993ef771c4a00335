"""The one exception type the command line turns into a single line and exit code 2."""


class PushlabError(ValueError):
    """Bad input: the message names the value and what is allowed."""
