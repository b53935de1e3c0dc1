"""Small typed readers for JSON data that raise one error naming the element and rule."""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping
from typing import Any

from mpp.errors import MppError

_MISSING: Any = object()


class Reader:
    """Reads fields of one JSON object; errors are prefixed with ``where``."""

    def __init__(self, data: Any, where: str, error: type[MppError]) -> None:
        self.where = where
        self.error = error
        if not isinstance(data, Mapping):
            self.fail(f"must be a JSON object, not {_kind(data)}")
        self.data: Mapping[str, Any] = data

    def reject_typos(self, known: tuple[str, ...]) -> None:
        """Reject a key that looks like a misspelt known key (other extra keys are kept
        for tools that annotate files, and ignored)."""
        for key in self.data:
            if key not in known:
                close = difflib.get_close_matches(str(key), known, n=1, cutoff=0.8)
                if close:
                    self.fail(f"unknown field {key!r} (did you mean {close[0]!r}?)")

    def fail(self, rule: str) -> None:
        raise self.error(f"{self.where}: {rule}")

    def has(self, key: str) -> bool:
        return key in self.data and self.data[key] is not None

    def raw(self, key: str, default: Any = _MISSING) -> Any:
        if key not in self.data or self.data[key] is None:
            if default is _MISSING:
                self.fail(f"'{key}' is required")
            return default
        return self.data[key]

    def string(self, key: str, default: Any = _MISSING) -> str:
        value = self.raw(key, default)
        if value is default and default is not _MISSING:
            return value
        if not isinstance(value, str) or not value.strip():
            self.fail(f"'{key}' must be a non-empty string, not {_kind(value)}")
        return value

    def number(
        self, key: str, default: Any = _MISSING, *, minimum: float | None = None,
        positive: bool = False,
    ) -> float:
        value = self.raw(key, default)
        if value is default and default is not _MISSING:
            return value
        return number(value, f"'{key}'", self.fail, minimum=minimum, positive=positive)

    def integer(self, key: str, default: Any = _MISSING, *, minimum: int = 0) -> int:
        value = self.raw(key, default)
        if value is default and default is not _MISSING:
            return value
        if isinstance(value, bool) or not isinstance(value, int):
            if not (isinstance(value, float) and value.is_integer()):
                self.fail(f"'{key}' must be an integer, not {_kind(value)}")
        if value < minimum:
            self.fail(f"'{key}' must be >= {minimum}, not {value}")
        return int(value)

    def boolean(self, key: str, default: Any = _MISSING) -> bool:
        value = self.raw(key, default)
        if not isinstance(value, bool):
            self.fail(f"'{key}' must be true or false, not {_kind(value)}")
        return value

    def array(self, key: str, default: Any = _MISSING) -> list:
        value = self.raw(key, default)
        if not isinstance(value, list):
            self.fail(f"'{key}' must be a JSON array, not {_kind(value)}")
        return value

    def strings(self, key: str, default: Any = _MISSING) -> list[str]:
        values = self.array(key, default)
        for v in values:
            if not isinstance(v, str) or not v:
                self.fail(f"'{key}' must hold non-empty strings, not {_kind(v)}")
        if len(set(values)) != len(values):
            self.fail(f"'{key}' lists a name twice")
        return values

    def mapping(self, key: str, default: Any = _MISSING) -> Mapping[str, Any]:
        value = self.raw(key, default)
        if not isinstance(value, Mapping):
            self.fail(f"'{key}' must be a JSON object, not {_kind(value)}")
        return value


def number(
    value: Any, what: str, fail, *, minimum: float | None = None, positive: bool = False
) -> float:
    """Check that ``value`` is a finite JSON number within the bounds."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        fail(f"{what} must be a number, not {_kind(value)}")
    try:
        value = float(value)
    except OverflowError:
        fail(f"{what} is too large")
    if not math.isfinite(value):
        fail(f"{what} must be finite, not {value}")
    if positive and value <= 0:
        fail(f"{what} must be > 0, not {value:g}")
    if minimum is not None and value < minimum:
        fail(f"{what} must be >= {minimum:g}, not {value:g}")
    return value


def _kind(value: Any) -> str:
    """A short description of a JSON value's type for error messages."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int | float):
        return f"the number {value!r}"
    if isinstance(value, str):
        return f"the string {value[:40]!r}"
    if isinstance(value, list):
        return "an array"
    if isinstance(value, Mapping):
        return "an object"
    return type(value).__name__
