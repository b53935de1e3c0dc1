"""What a GA run returns: `GAResult`, with the shared `mpp.front.Front` of its plans and
per-generation `Statistics`."""

from __future__ import annotations

import csv
import io
import math
import os
from dataclasses import astuple, dataclass, field, fields
from pathlib import Path

from mpp.front import Front
from mpp.output import atomic_file


@dataclass(frozen=True, slots=True)
class GenerationStats:
    """One generation of a run."""

    generation: int
    """0 for the initial population."""
    evaluations: int
    """Plans decoded and judged by `evaluate` in this generation (cache hits excluded)."""
    feasible_share: float
    """Share of the population whose plan is feasible."""
    front_size: int
    """Distinct objective vectors on the population's feasible non-dominated front."""
    hv_gap: float
    """Hypervolume gap of that front to the exact front given to the run; NaN without one."""
    seconds: float
    """Wall-clock seconds since the start of the run."""


@dataclass(slots=True)
class Statistics:
    """Per-generation statistics of a run, with a CSV round trip."""

    rows: list[GenerationStats] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.rows)

    def __iter__(self):
        return iter(self.rows)

    def column(self, name: str) -> list:
        """One field of every row, e.g. ``column("hv_gap")``."""
        return [getattr(r, name) for r in self.rows]

    def to_csv(self, path: str | os.PathLike | None = None) -> str:
        """The rows as CSV (header first); written to ``path`` when given."""
        buf = io.StringIO()
        writer = csv.writer(buf, lineterminator="\n")
        writer.writerow([f.name for f in fields(GenerationStats)])
        writer.writerows(astuple(r) for r in self.rows)
        text = buf.getvalue()
        if path is not None:
            with atomic_file(path) as tmp:
                tmp.write_text(text)
        return text

    @classmethod
    def from_csv(cls, text_or_path: str | os.PathLike) -> Statistics:
        """Read what `to_csv` wrote (a path, or the CSV text itself)."""
        text = str(text_or_path)
        if "\n" not in text:
            text = Path(text_or_path).read_text()
        reader = csv.DictReader(io.StringIO(text))
        kinds = {f.name: f.type for f in fields(GenerationStats)}
        rows = [GenerationStats(**{k: int(v) if kinds[k] in (int, "int") else float(v)
                                   for k, v in row.items()}) for row in reader]
        return cls(rows)


@dataclass(frozen=True, slots=True)
class GAResult:
    """The outcome of `mpp.ga.nsga2`."""

    front: Front
    """The feasible non-dominated plans (method ``"moga-csp"``, ``exact`` False); its
    ``stats`` hold ``generations``, ``evaluations``, ``seconds``, ``seed``, ``converged``
    and ``interrupted``."""
    statistics: Statistics
    generations: int
    """Generations run after the initial population."""
    evaluations: int
    """Plans decoded and judged in total."""
    converged: bool
    """Whether the run stopped because the front stayed unchanged (not the cap)."""
    seconds: float
    seed: int
    interrupted: bool = False
    """Whether the run was cut short by KeyboardInterrupt (the front is then the
    population's at that moment)."""
    stopped_by_time: bool = False
    """Whether the run stopped because ``time_limit`` passed."""

    @property
    def hv_gap(self) -> float:
        """The last generation's hypervolume gap (NaN without an exact front)."""
        return self.statistics.rows[-1].hv_gap if self.statistics.rows else math.nan
