"""The one error type for refused input, and its form for library arguments.

Every refusal names the file, the place in it (``joints[3].axis``), what was
expected and what was found, so the command line can print one line and exit 2.
A bad value passed to a library function is an :class:`ArgumentError` naming the
parameter (``twist``, ``G``, ``contacts.mu``); the command line maps it to its
flag (:meth:`ArgumentError.as_flag`).
"""
from __future__ import annotations

__all__ = ["InputError", "ArgumentError"]


class InputError(ValueError):
    """A mechanism file (or command-line value) that breaks the contract.

    Parameters
    ----------
    file : str
        The file's path as given (``"<string>"`` for text, ``"<command line>"``).
    place : str
        Where in the file: ``joints[3].axis``; empty for the whole file.
    expected : str
        What the contract asks for there.
    found : str
        What was there instead.

    Examples
    --------
    >>> e = InputError("arm.yaml", "joints[3].axis", "a nonzero 3-vector", "[0, 0, 0]")
    >>> str(e)
    'arm.yaml: joints[3].axis: expected a nonzero 3-vector, found [0, 0, 0]'
    """

    def __init__(self, file: str, place: str, expected: str, found: str) -> None:
        self.file = file
        self.place = place
        self.expected = expected
        self.found = found
        where = f"{file}: {place}" if place else f"{file}"
        super().__init__(f"{where}: expected {expected}, found {found}")


class ArgumentError(InputError):
    """A value passed to a library function that breaks its contract.

    ``parameter`` names the function's parameter (or a part of it:
    ``contacts.mu``, ``models[2]``); ``file`` is empty.

    >>> e = ArgumentError("twist", "6 finite numbers", "5 values")
    >>> str(e), e.parameter
    ('twist: expected 6 finite numbers, found 5 values', 'twist')
    >>> str(e.as_flag("--twist"))
    '<command line>: --twist: expected 6 finite numbers, found 5 values'
    """

    def __init__(self, parameter: str, expected: str, found: str) -> None:
        ValueError.__init__(self, f"{parameter}: expected {expected}, found {found}")
        self.file = ""
        self.place = parameter
        self.expected = expected
        self.found = found

    @property
    def parameter(self) -> str:
        return self.place

    def as_flag(self, flag: str) -> InputError:
        """The same refusal as the command line words it: place = the flag."""
        return InputError("<command line>", flag, self.expected, self.found)
