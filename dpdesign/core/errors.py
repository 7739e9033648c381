"""Exception hierarchy of dpdesign, each class mapped to a CLI exit code.

Exit codes (stable, documented in README):

* 0: success; for checks, the check passed
* 1: a check failed (``rmax check`` below the limit, ``regress`` drift)
* 2: bad input (spec file, gain file, command-line argument)
* 3: numerical trouble (solver error or inaccurate result that could not be
  resolved by rescaling, retrying or falling back to another solver)
* 4: the design problem is infeasible (certified or numerically reported)
* 5: the user's time budget ran out before the synthesis finished (``--time-limit``,
  ``design.time_limit_s``): neither a success nor an infeasibility
"""

from __future__ import annotations


class DpdesignError(Exception):
    """Base class of every error dpdesign reports to a user."""

    exit_code = 2

    def __init__(self, message: str):
        super().__init__(message)
        self.message = message

    def __str__(self) -> str:  # pragma: no cover - trivial
        return self.message

    def __reduce__(self):
        """Picklable whatever the subclass's constructor takes, so that an error raised in a
        worker process reaches the parent intact (with every attribute, e.g. ``key``)."""
        return restore_error, (type(self), dict(self.__dict__))


def restore_error(cls: type[DpdesignError], state: dict) -> DpdesignError:
    """The error of :meth:`DpdesignError.__reduce__`, rebuilt from its attributes."""
    err = cls.__new__(cls)
    Exception.__init__(err, state.get("message", ""))
    err.__dict__.update(state)
    return err


class InputError(DpdesignError):
    """Bad input: a spec or gain file that cannot be used as given."""

    exit_code = 2

    def __init__(self, file: str | None, key: str | None, expected: str, found: str | None = None):
        self.file = file
        self.key = key
        self.expected = expected
        self.found = found
        where = f"{file}" if file else "<input>"
        if key:
            where += f": at '{key}'"
        msg = f"{where}: expected {expected}"
        if found is not None:
            msg += f"; found {found}"
        super().__init__(msg)


class SpecError(InputError):
    """A design or vessel spec failed validation."""


class GainFileError(InputError):
    """A gain file failed validation."""


class NumericalError(DpdesignError):
    """A solver failed or returned an inaccurate result that could not be repaired."""

    exit_code = 3


class InfeasibleError(DpdesignError):
    """The requested design or certificate does not exist (or was not found)."""

    exit_code = 4
    # set by the raiser where known (annotations only: an error without them has none)
    file: str                   # the spec file
    key: str                    # the key in it
    diagnosis: dict             # the LMI synthesis's diagnosis (control.lmi.diagnosis)


class NotCertifiedError(NumericalError):
    """A solver claimed success but the float64 re-check of the certificate failed."""


class TimeLimitError(DpdesignError):
    """The user's time budget ran out before the synthesis finished: not numerical trouble and
    not an infeasibility.  ``best``: the best certified design found by then (or None); its
    certified bound is then in the message, but it is not the answer of the design problem."""

    exit_code = 5

    def __init__(self, message: str, best=None):
        super().__init__(message)
        self.best = best


class ImplausibleInputError(InputError):
    """A computation failed on an input that had been warned about as implausible (a likely unit
    mistake, :mod:`dpdesign.modelling.plausibility`): the failure is blamed on that input, not
    reported as a property of the design.  ``failure``: the message of the error it replaces."""

    def __init__(self, file: str | None, key: str, value: str, suggestion: str, failure: str):
        self.failure = failure
        super().__init__(file, key, f"a plausible value ({suggestion})",
                         f"{value}, an implausible input with which the computation failed: {failure}. "
                         "That failure is a numerical artefact of the input, not a property of the design")


class StrictWarningError(DpdesignError):
    """A warning made an error by ``--strict`` (exit 2, bad input)."""

    exit_code = 2
