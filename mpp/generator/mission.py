"""`generate`: a random mission that is feasible by construction, with its reference plan.

The order is the point: draw the theatre, the fleet and the routes (which UAV does which
tasks in which order, with which GCS, sensors and profiles); put NFZs across the routes;
time the routes around the NFZs; only then fix windows, dependencies, GCS capacity and
coverage, fuel and autonomy from the timed reference. The reference plan must pass
`mpp.evaluate`; a generated plan that does not is a bug and raises `GeneratorBug`.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass

import numpy as np
import shapely

from mpp.errors import MppError
from mpp.evaluate import Evaluation, evaluate
from mpp.generator import nfzs, output, routes, timing
from mpp.generator.output import Reference
from mpp.generator.paths import leg_paths
from mpp.generator.routes import TYPES, DraftTask, DraftUav
from mpp.generator.theatre import Theatre, draw_sites, draw_theatre, near_site
from mpp.io import instance_from_dict, plan_from_dict, plan_to_dict
from mpp.model import Instance, Plan, Point

ATTEMPTS = 30
"""Drafts tried (from the same random stream) before giving up on the arguments."""
LIMIT_SHARE = 0.97
"""Share of range, autonomy and max fuel the timed reference route may use."""


class GeneratorBug(RuntimeError):
    """The generated reference plan fails `evaluate`: a bug in the generator, not bad input."""


@dataclass(frozen=True, eq=False)
class Mission:
    """A generated instance (its geometry already built) and its feasible reference plan."""

    instance: Instance
    plan: Plan
    evaluation: Evaluation
    instance_data: dict
    """The ``mpp-instance/1`` JSON object."""

    @property
    def plan_data(self) -> dict:
        """The ``mpp-plan/1`` JSON object, with its objectives."""
        return plan_to_dict(self.plan, self.instance)


def generate(tasks: int, uavs: int, gcss: int = 3, nfzs: int = 4, *, fixed_share: float = 0.3,
             dependencies: int | None = None, seed: int = 0) -> Mission:
    """A mission of ``tasks`` tasks, ``uavs`` UAVs, ``gcss`` GCSs and ``nfzs`` NFZs.

    ``fixed_share`` of the tasks get fixed windows; ``dependencies`` (default ``tasks //
    5``) relations are drawn. The same arguments give the same mission. Raises
    `MppError` for bad arguments and `GeneratorBug` if the reference plan is infeasible.
    """
    if dependencies is None:
        dependencies = tasks // 5
    _check_arguments(tasks, uavs, gcss, nfzs, fixed_share, dependencies)
    rng = random.Random(seed)
    for _ in range(ATTEMPTS):
        reference = _draft(tasks, uavs, gcss, nfzs, dependencies, rng)
        if reference is not None:
            return _verified(*output.mission_data(reference, fixed_share, dependencies, seed,
                                                  rng))
    raise MppError(f"no mission with {tasks} tasks for {uavs} UAVs found in {ATTEMPTS} "
                   "drafts (give more UAVs)")


def _check_arguments(tasks: int, uavs: int, gcss: int, nfzs: int, fixed_share: float,
                     dependencies: int) -> None:
    for name, value, low in (("tasks", tasks, 1), ("uavs", uavs, 1), ("gcss", gcss, 1),
                             ("nfzs", nfzs, 0), ("dependencies", dependencies, 0)):
        if not isinstance(value, int) or value < low:
            raise MppError(f"--{name}: must be an integer >= {low}, not {value!r}")
    if not 0.0 <= fixed_share <= 1.0:
        raise MppError(f"--fixed-share: must be in [0, 1], not {fixed_share!r}")
    if dependencies > tasks * (tasks - 1) // 2:
        raise MppError(f"--dependencies: {tasks} tasks have only "
                       f"{tasks * (tasks - 1) // 2} pairs, not {dependencies}")


def _draft(n_tasks: int, n_uavs: int, n_gcss: int, n_nfzs: int, n_deps: int,
           rng: random.Random) -> Reference | None:
    """One draft of the timed reference; None if it misses a target (the caller redraws)."""
    theatre = draw_theatre(rng)
    sites = draw_sites(theatre, rng, n_gcss, 0.35 * theatre.radius_nm)
    fleet = _fleet(theatre, sites, n_uavs, n_tasks, rng)
    flying = [u for u, x in enumerate(fleet) if x.flying]
    counts = routes.allocate(n_tasks, [fleet[u].type for u in flying], rng)
    kinds = routes.draw_kinds([fleet[u].type for u in flying], counts, rng)
    drafts: list[DraftTask] = []
    for u, ks in zip(flying, kinds, strict=True):
        routes.draw_route(theatre, fleet[u], u, ks, drafts, rng)
    wanted = max(1, round(0.08 * n_tasks)) if n_tasks >= 4 else 0
    if wanted and routes.share_maps(fleet, drafts, wanted, rng) == 0 and _could_share(fleet):
        return None

    legs = _legs(theatre, fleet, drafts)
    keep_clear = [shapely.Point(x.base_lonlat) for x in fleet]
    keep_clear += [shapely.Point(p) for p in theatre.lonlat(np.array(sites))]
    keep_clear += [_shape(t) for t in drafts]
    zones = nfzs.place_nfzs(theatre, rng, n_nfzs, legs, keep_clear)

    paths = _paths(fleet, drafts, zones)
    if any(math.isinf(length) for ps in paths.values() for length, _ in ps):
        return None
    lengths = {u: [length for length, _ in ps] for u, ps in paths.items()}
    draws = timing.draw(fleet, len(drafts), min(0.5, 0.6 * n_deps / n_tasks), rng)
    timed = timing.within_limits(fleet, drafts, lengths, draws, LIMIT_SHARE)
    if timed is None:
        return None
    starts, figures = timed
    sites_lonlat = [(float(x), float(y)) for x, y in theatre.lonlat(np.array(sites))]
    return Reference(theatre, sites_lonlat, fleet, drafts, zones,
                     {u: [v for _, v in ps] for u, ps in paths.items()}, starts, figures,
                     draws.profiles)


def _could_share(fleet: list[DraftUav]) -> bool:
    return sum(bool(x.route) and bool(routes.capable(x.type, "MAP")) for x in fleet) >= 2


def _fleet(theatre: Theatre, sites: list[np.ndarray], n_uavs: int, n_tasks: int,
           rng: random.Random) -> list[DraftUav]:
    """UAVs with types, bases (GCS sites or airfields near them) and reference GCSs.

    Most of the fleet is marked flying, one of each type first, so that every kind of
    task and a two-UAV MAP are possible.
    """
    types = routes.fleet_types(n_uavs, rng)
    bases: list[list[np.ndarray]] = [[s] for s in sites]
    for _ in range(max(0, math.ceil(n_uavs / 3) - len(sites))):
        g = rng.randrange(len(sites))
        bases[g].append(near_site(theatre, rng, sites[g], 20.0, 70.0))
    fleet = []
    for t in types:
        g = rng.randrange(len(sites))
        base = rng.choice(bases[g])
        base_ll = tuple(float(v) for v in theatre.lonlat(base)[0])
        fleet.append(DraftUav(t, base, base_ll, g))
    n_flying = min(n_uavs, n_tasks, max(math.ceil(n_tasks / 4), round(0.85 * n_uavs)))
    order = list(range(n_uavs))
    rng.shuffle(order)
    firsts = [next(u for u in order if types[u] == t) for t in TYPES if t in types]
    rest = [u for u in order if u not in firsts]
    for u in (firsts + rest)[:n_flying]:
        fleet[u].flying = True
    return fleet


def _shape(task: DraftTask) -> shapely.Geometry:
    if task.geometry_type == "Point":
        return shapely.Point(task.coordinates[0])
    if task.geometry_type == "LineString":
        return shapely.LineString(task.coordinates)
    return shapely.Polygon(task.coordinates)


def _route_points(uav: DraftUav, drafts: list[DraftTask]) -> list[tuple[Point, Point]]:
    """The legs of a route as (from, to) points: to each task's entry, then home."""
    here, out = uav.base_lonlat, []
    for t in uav.route:
        out.append((here, drafts[t].entry))
        here = drafts[t].exit
    out.append((here, uav.base_lonlat))
    return out


def _legs(theatre: Theatre, fleet: list[DraftUav],
          drafts: list[DraftTask]) -> list[tuple[np.ndarray, np.ndarray, bool]]:
    """Straight route legs in local coordinates, flagged when they leave a base."""
    out = []
    for uav in fleet:
        for i, (a, b) in enumerate(_route_points(uav, drafts) if uav.route else []):
            if a != b:
                pa, pb = theatre.local(np.array([a, b]))
                out.append((pa, pb, i == 0))
    return out


def _paths(fleet: list[DraftUav], drafts: list[DraftTask],
           zones: list[tuple[Point, ...]]) -> dict[int, list[tuple[float, tuple[Point, ...]]]]:
    """Each flying UAV's legs as (length, vertices) around the NFZs, computed together."""
    legs = {u: _route_points(x, drafts) for u, x in enumerate(fleet) if x.route}
    flat = [leg for ls in legs.values() for leg in ls]
    found = iter(leg_paths(flat, zones))
    return {u: [next(found) for _ in ls] for u, ls in legs.items()}


def _verified(instance_data: dict, plan_data: dict) -> Mission:
    """Load both as files would be loaded, and insist that the reference is feasible."""
    instance = instance_from_dict(instance_data)
    plan = plan_from_dict(plan_data, instance)
    verdict = evaluate(instance, plan)
    if not verdict.feasible:
        raise GeneratorBug(f"the reference plan of {instance.name} fails evaluate: "
                           + "; ".join(str(v) for v in verdict.violations[:3]))
    return Mission(instance, plan, verdict, instance_data)
