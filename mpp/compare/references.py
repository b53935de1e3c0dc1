"""The fronts a campaign compares against: stored, cached or computed once.

A mission's exact front is looked up in this order: a stored front file given for it
(e.g. ``instances/fronts/``), the on-disk `Cache` (keyed by the mission's content and
the objectives, so a renamed or reformatted file hits the same entry), else it is
computed with `mpp.mobb.exact_front` (its sub-solves on the campaign's workers) and, when
proven, cached. A front not proven within its budget is not cached; the campaign then
compares against the best known front: the non-dominated union of the points the exact
solver found and every run's points (`best_known`).
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from pathlib import Path

from mpp.cache import Cache
from mpp.distributed import canonical, payload
from mpp.errors import MppError
from mpp.front import Front, nondominated
from mpp.model import Instance

CACHE_FORMAT = "mpp-compare-front/1"
"""Part of every cache key: a change of the cached form changes it."""


@dataclass(frozen=True)
class Reference:
    """A mission's exact front as found, and where it came from."""

    front: Front
    source: str
    """``stored <file> (sha256 ...)``, ``cache`` or ``computed (...)``."""

    @property
    def proven(self) -> bool:
        return self.front.exact


def default_cache() -> Cache:
    """``$XDG_CACHE_HOME/mpp/fronts`` (``~/.cache/mpp/fronts``)."""
    base = os.environ.get("XDG_CACHE_HOME") or Path("~/.cache").expanduser()
    return Cache(Path(base) / "mpp" / "fronts")


def cache_key(instance: Instance, objectives: Sequence[str]) -> str:
    """The cache key of the front of ``instance``'s content on ``objectives``."""
    return Cache.key(CACHE_FORMAT, canonical(payload(instance)), ",".join(objectives))


def stored(path: str | os.PathLike, instance: Instance, objectives: Sequence[str]
           ) -> Reference:
    """The front file ``path`` as the reference of ``instance`` (its plans are read
    against the mission, so a file of another mission is refused)."""
    from mpp.io import load_front

    front = load_front(path, instance)
    if front.objectives != tuple(objectives):
        raise MppError(f"{path}: a front on {', '.join(front.objectives)}, not on "
                       f"{', '.join(objectives)}")
    digest = hashlib.sha256(Path(path).read_bytes()).hexdigest()[:12]
    return Reference(front, f"stored {Path(path).name} (sha256 {digest})")


def exact(instance: Instance, objectives: Sequence[str], *, cache: Cache | None,
          time_limit: float | None, max_subsolves: int | None, workers: int | None,
          executor: Executor | None) -> Reference:
    """The exact front from ``cache``, or computed (and cached when proven)."""
    from mpp.io import front_from_dict, front_to_dict
    from mpp.mobb import exact_front

    key = cache_key(instance, objectives)
    data = cache.get(key) if cache is not None else None
    if data is not None:
        return Reference(front_from_dict(json.loads(data), instance), "cache")
    front = exact_front(instance, objectives, time_limit=time_limit, workers=workers,
                        max_subsolves=max_subsolves, executor=executor)
    if cache is not None and front.exact:
        text = json.dumps(front_to_dict(front, instance), sort_keys=True)
        cache.put(key, text.encode("utf-8"))
    return Reference(front, f"computed ({front.stats['subsolves']} sub-solves, "
                            f"{front.seconds:.1f} s)")


def best_known(reference: Front, others: Sequence[Sequence[Sequence[float]]]
               ) -> tuple[tuple[float, ...], ...]:
    """The reference's points if it is proven, else the non-dominated union of its points
    and ``others`` (each run's points)."""
    if reference.exact:
        return reference.points
    union = [tuple(map(float, p)) for p in reference.points]
    union += [tuple(map(float, p)) for points in others for p in points]
    return tuple(union[i] for i in nondominated(union))
