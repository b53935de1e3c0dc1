"""The exception hierarchy of mpp: every error the package raises on purpose."""


class MppError(Exception):
    """Base class of the errors mpp raises for bad input or impossible requests."""


class InstanceError(MppError):
    """An instance file is malformed; the message names the element and the rule."""


class PlanError(MppError):
    """A plan (or front) file is malformed or refers to elements the instance lacks."""


class InfeasibleError(MppError):
    """A well-formed mission has no feasible plan under the requested constraints."""


class NoPlanError(MppError):
    """No feasible plan was found within the budget (which proves nothing)."""


class OutputError(MppError):
    """An output file or folder cannot be written, or writing it would lose what is there."""
