"""The one error type the report raises for bad input: its message is the whole line shown."""


class ReportError(Exception):
    """Bad input (manifest, image file, size): the message names the field or file."""
