"""The base of pcdgen's Python errors, in a module of its own so that every other module can
raise it without importing another (the locations are needed by the command line's module)."""


class PcdgenError(Exception):
    """Base class of pcdgen's Python errors."""
