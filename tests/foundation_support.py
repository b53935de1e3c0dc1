"""Helpers of the foundation tests: a two-task mission on the equator and its plans.

Every position is on the equator (or a meridian) so hand-computed lengths are easy:
one degree of longitude on the WGS84 equator is ``a * pi / 180`` metres.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

DATA = Path(__file__).parent / "data"
WGS84_A = 6378137.0
"""The WGS84 semi-major axis (m): the equator's radius."""
NM_PER_EQUATOR_DEGREE = WGS84_A * math.pi / 180 / 1852
"""60.1077 NM: the length of one degree of longitude along the equator."""

TINY: dict = {
    "format": "mpp-instance/1",
    "name": "tiny",
    "uavs": [{"id": "u1", "type": "URAV", "base": [0, 0], "fuel_kg": 500}],
    "gcss": [{"id": "g1", "position": [0, 0], "max_uavs": 2,
              "types": ["URAV", "MALE", "HALE", "UCAV"], "coverage_nm": 1000}],
    "nfzs": [],
    "tasks": [
        {"id": "t1", "kind": "TP", "geometry": {"type": "Point", "coordinates": [1, 0]},
         "window": [2, 3]},
        {"id": "t2", "kind": "TP", "geometry": {"type": "Point", "coordinates": [2, 0]},
         "window": [5, 6]},
    ],
    "dependencies": [],
}
"""One URAV at (0, 0); TP tasks at 1 and 2 degrees east with windows [2, 3] and [5, 6]."""


def tiny_dict() -> dict:
    """A fresh, mutable copy of `TINY`."""
    return copy.deepcopy(TINY)


def plan_dict(tasks: dict[str, tuple[float, dict[str, str]]],
              uavs: dict[str, tuple[str, list[str]]], *, sensor: str = "EOIR_VIDEO",
              profile: str = "economy", return_profile: str = "economy") -> dict:
    """A plan: ``tasks[t] = (start_h, {uav: sensor})``, ``uavs[u] = (gcs, sequence)``."""
    return {
        "format": "mpp-plan/1",
        "tasks": {t: {"start_h": s, "uavs": {u: {"sensor": sen or sensor, "profile": profile}
                                               for u, sen in who.items()}}
                  for t, (s, who) in tasks.items()},
        "uavs": {u: {"gcs": g, "sequence": seq, "return_profile": return_profile}
                 for u, (g, seq) in uavs.items()},
    }


def tiny_plan() -> dict:
    """The feasible plan of `TINY`: u1 does t1 then t2, economy everywhere."""
    return plan_dict({"t1": (2, {"u1": ""}), "t2": (5, {"u1": ""})},
                     {"u1": ("g1", ["t1", "t2"])})
