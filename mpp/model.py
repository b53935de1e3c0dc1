"""The immutable mission model: catalogue entries, assets, tasks, instances and plans.

Objects here are built (and validated, once) by `mpp.io`; they never change afterwards.
Mappings are `FrozenMap`s and sequences are tuples, so a model object can be shared by
solvers, cached and pickled to worker processes.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Generic, TypeVar

if TYPE_CHECKING:
    from mpp.geo import Geometry

Point = tuple[float, float]
"""A WGS84 position as ``(lon, lat)`` in degrees."""

K = TypeVar("K")
V = TypeVar("V")

OBJECTIVES: tuple[str, ...] = (
    "uavs", "flight_time_h", "fuel_kg", "distance_nm", "cost", "makespan_h",
)
"""The six objectives of MODEL.md, all minimised, in their canonical order."""

ALLEN_RELATIONS = ("before", "meets", "overlaps", "starts", "during", "finishes", "equals")
ALLEN_CONDITIONS: dict[str, tuple[tuple[str, str, str], ...]] = {
    "before": (("end_a", "<=", "start_b"),),
    "meets": (("end_a", "==", "start_b"),),
    "overlaps": (("start_a", "<=", "start_b"), ("start_b", "<=", "end_a"),
                 ("end_a", "<=", "end_b")),
    "starts": (("start_a", "==", "start_b"), ("end_a", "<=", "end_b")),
    "during": (("start_b", "<=", "start_a"), ("end_a", "<=", "end_b")),
    "finishes": (("start_b", "<=", "start_a"), ("end_a", "==", "end_b")),
    "equals": (("start_a", "==", "start_b"), ("end_a", "==", "end_b")),
}
"""Each Allen relation of MODEL.md (rule 5) as comparisons between interval points.

The evaluator checks them and the CP model posts them: one table, read by both."""
VEHICLE_RELATIONS = ("same_uav", "diff_uav")


class FrozenMap(Mapping[K, V], Generic[K, V]):
    """A read-only, hashable, picklable mapping that keeps insertion order."""

    __slots__ = ("_data",)

    def __init__(self, data: Mapping[K, V] | None = None) -> None:
        self._data: dict[K, V] = dict(data or {})

    def __getitem__(self, key: K) -> V:
        return self._data[key]

    def __iter__(self) -> Iterator[K]:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __hash__(self) -> int:
        return hash(tuple(self._data.items()))

    def __repr__(self) -> str:
        return f"FrozenMap({self._data!r})"

    def __getstate__(self) -> dict[K, V]:
        return self._data

    def __setstate__(self, state: dict[K, V]) -> None:
        self._data = state


@dataclass(frozen=True, slots=True)
class Profile:
    """A way of flying: airspeed and fuel burn."""

    speed_kt: float
    fuel_rate_kg_h: float


@dataclass(frozen=True, slots=True)
class TaskKind:
    """A kind of task and the sensors that can perform it."""

    name: str
    sensors: frozenset[str]
    multi_uav: bool


@dataclass(frozen=True, slots=True)
class Uav:
    """One vehicle, with its type's figures and any per-UAV overrides already applied."""

    id: str
    type: str
    base: Point
    fuel_kg: float
    range_nm: float
    autonomy_h: float
    cost_per_h: float
    max_speed_kt: float
    max_fuel_kg: float
    sensors: tuple[str, ...]
    profiles: FrozenMap[str, Profile]
    loiter: Profile


@dataclass(frozen=True, slots=True)
class Gcs:
    """A ground control station."""

    id: str
    position: Point
    max_uavs: int
    types: frozenset[str]
    coverage_nm: float


@dataclass(frozen=True, slots=True)
class Nfz:
    """A no-fly zone: a simple polygon, stored as an open ring."""

    id: str
    polygon: tuple[Point, ...]


@dataclass(frozen=True, slots=True)
class Task:
    """A task: where (geometry, entry, exit), when (window or duration) and by how many."""

    id: str
    kind: str
    geometry_type: str
    coordinates: tuple[Point, ...]
    entry: Point
    exit: Point
    duration_h: float
    window: tuple[float, float] | None = None
    uavs_required: int = 1

    @property
    def fixed(self) -> bool:
        """Whether the task has a fixed time window."""
        return self.window is not None

    @property
    def checked_points(self) -> tuple[Point, ...]:
        """The points a GCS must cover: the geometry's vertices, entry and exit."""
        return (*self.coordinates, self.entry, self.exit)


@dataclass(frozen=True, slots=True)
class Dependency:
    """A time (Allen) or vehicle relation between tasks ``a`` and ``b``."""

    type: str
    a: str
    b: str


@dataclass(frozen=True, eq=False)
class Instance:
    """A validated mission. Build it with `mpp.io.load_instance` or `instance_from_dict`."""

    name: str
    description: str
    sensor_speeds_kt: FrozenMap[str, float]
    task_kinds: FrozenMap[str, TaskKind]
    uavs: tuple[Uav, ...]
    gcss: tuple[Gcs, ...]
    nfzs: tuple[Nfz, ...]
    tasks: tuple[Task, ...]
    dependencies: tuple[Dependency, ...] = ()
    source: Mapping = field(default_factory=FrozenMap, repr=False)
    """The instance file as read (catalogue overrides included), for writing it back."""

    @cached_property
    def uav_index(self) -> dict[str, int]:
        return {u.id: i for i, u in enumerate(self.uavs)}

    @cached_property
    def task_index(self) -> dict[str, int]:
        return {t.id: i for i, t in enumerate(self.tasks)}

    @cached_property
    def gcs_index(self) -> dict[str, int]:
        return {g.id: i for i, g in enumerate(self.gcss)}

    def uav(self, uav_id: str) -> Uav:
        return self.uavs[self.uav_index[uav_id]]

    def task(self, task_id: str) -> Task:
        return self.tasks[self.task_index[task_id]]

    def gcs(self, gcs_id: str) -> Gcs:
        return self.gcss[self.gcs_index[gcs_id]]

    def capable_sensors(self, task: Task, uav: Uav) -> tuple[str, ...]:
        """The sensors of ``uav`` that ``task``'s kind accepts, in the UAV's order."""
        accepted = self.task_kinds[task.kind].sensors
        return tuple(s for s in uav.sensors if s in accepted)

    def task_speed_kt(self, uav: Uav, sensor: str) -> float:
        """The speed of ``uav`` while performing a task with ``sensor``."""
        return min(self.sensor_speeds_kt[sensor], uav.max_speed_kt)

    @cached_property
    def geometry(self) -> Geometry:
        """The precomputed paths and coverage of this instance (built once, on demand)."""
        from mpp.geo import Geometry

        return Geometry.build(self)


@dataclass(frozen=True, slots=True)
class Assignment:
    """How one UAV performs one task: its sensor and the profile of the leg flown to it."""

    sensor: str
    profile: str


@dataclass(frozen=True, slots=True)
class TaskPlan:
    """When a task starts and which UAVs perform it."""

    start_h: float
    uavs: FrozenMap[str, Assignment]


@dataclass(frozen=True, slots=True)
class UavPlan:
    """What one flying UAV does: its GCS, its task sequence and its return profile."""

    gcs: str
    sequence: tuple[str, ...]
    return_profile: str


@dataclass(frozen=True, slots=True)
class Plan:
    """A complete mission plan (MODEL.md, plan file)."""

    tasks: FrozenMap[str, TaskPlan]
    uavs: FrozenMap[str, UavPlan]
