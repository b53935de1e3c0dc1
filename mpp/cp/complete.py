"""The completion oracle: fix some decisions of a plan and let CP-SAT choose the rest.

`Completer` keeps one CP-SAT model per objective and answers each call by solving it
under assumptions (the fixed decisions), so that thousands of calls reuse one model.

Answers are cached by the fixed decisions (the sorted indices of the assumption
literals): a GA asks for the same partial plan again and again (instance 5: about 85% of
the calls repeat an earlier one), and a repeated call costs a dictionary look-up. A call
whose fixed decisions the model cannot express at all (a pair of task and UAV, or a leg,
that the model pruned as impossible) is answered None before any solve.

Each solve has a time limit (default `DEFAULT_TIME_LIMIT`, one worker). When it runs out
the answer is the best plan found so far, or None if none was found; that answer is
cached like any other, so the first answer for a set of fixed decisions is the answer.
With a time limit a completion can therefore depend on the machine's speed; without one
(``time_limit=None``) every answer is optimal or a proof that none exists.
"""

from __future__ import annotations

import time
from collections import OrderedDict
from collections.abc import Callable, Sequence

from ortools.sat.python import cp_model

from mpp.cp.model import DEPOT, MissionModel
from mpp.cp.solve import Solver, configure
from mpp.model import Instance, Plan

DECISIONS = ("assignments", "orders", "gcss", "profiles", "sensors")

DEFAULT_TIME_LIMIT = 0.1
"""Seconds per CP-SAT completion. On the paper's instances most completions are proven
optimal or infeasible in a few milliseconds; the harder ones (4d and 4e: GCS choices;
instance 3) are cut here with the best plan found, which the GA then improves on
(docs/ga_vs_exact.md)."""


class Completer:
    """Best completions of partial plans for one objective (CP-SAT under assumptions).

    Statistics: ``calls`` (every `complete`), ``hits`` (answered from the cache),
    ``prefiltered`` (answered None without a solve), ``solves`` (CP-SAT runs),
    ``timeouts`` (solves stopped by the time limit), ``found`` (solves that gave a plan)
    and ``solve_seconds`` (wall-clock time in CP-SAT and decoding); `statistics` returns
    them as a dict.
    """

    def __init__(self, instance: Instance, objective: str = "distance_nm", *,
                 time_limit: float | None = DEFAULT_TIME_LIMIT, workers: int | None = 1,
                 cache_size: int | None = 100_000) -> None:
        self.instance = instance
        # the fixed decisions are the plan's own UAVs: no order among interchangeable ones
        self.solver = Solver(instance, MissionModel(instance, symmetry_breaking=False))
        self.objective = objective
        self.model = self.solver.mission.model.clone()
        self.model.minimize(self.solver.mission.objective[objective])
        self.cp = cp_model.CpSolver()
        configure(self.cp, workers, time_limit)
        self.cache_size = cache_size
        """Answers remembered (least recently used are dropped); None: all, 0: none."""
        self._cache: OrderedDict[tuple[int, ...], Plan | None] = OrderedDict()
        self._pairs = frozenset(self.solver.mission.x)
        self._arcs: dict[int, dict[tuple[int, int, str], cp_model.IntVar]] = {}
        self.calls = 0
        self.hits = 0
        self.prefiltered = 0
        self.solves = 0
        self.timeouts = 0
        self.found = 0
        self.solve_seconds = 0.0

    def complete(self, plan: Plan, fix: Sequence[str] = ("assignments", "orders")
                 ) -> Plan | None:
        """The best plan sharing ``plan``'s decisions named in ``fix``; None if none
        exists (proven) or none was found within the time limit."""
        self.calls += 1
        unknown = set(fix) - set(DECISIONS)
        if unknown:
            raise ValueError(f"unknown decisions {sorted(unknown)} (known: {DECISIONS})")
        literals = self._literals(plan, set(fix))
        if literals is None:
            self.prefiltered += 1
            return None
        key = tuple(sorted({lit.index for lit in literals}))
        if key in self._cache:
            self.hits += 1
            self._cache.move_to_end(key)
            return self._cache[key]
        answer = self._solve(plan, literals)
        if self.cache_size is None or self.cache_size > 0:
            self._cache[key] = answer
            if self.cache_size is not None and len(self._cache) > self.cache_size:
                self._cache.popitem(last=False)
        return answer

    def statistics(self) -> dict[str, float]:
        """The counters above, and ``hit_rate`` (hits per call) and ``calls_per_s``
        (calls per second spent solving)."""
        return {"calls": self.calls, "hits": self.hits, "prefiltered": self.prefiltered,
                "solves": self.solves, "timeouts": self.timeouts, "found": self.found,
                "solve_seconds": round(self.solve_seconds, 3),
                "hit_rate": self.hits / self.calls if self.calls else 0.0,
                "calls_per_s": self.calls / self.solve_seconds if self.solve_seconds
                else float("inf")}

    def clear_cache(self) -> None:
        """Forget every cached answer."""
        self._cache.clear()

    def _solve(self, plan: Plan, literals: list[cp_model.IntVar]) -> Plan | None:
        """One CP-SAT solve under ``literals``, hinted by ``plan``."""
        began = time.perf_counter()
        self.solves += 1
        self.model.clear_assumptions()
        self.model.clear_hints()
        self.model.add_assumptions(literals)
        self.solver._add_hint(self.model, plan)
        status = self.cp.solve(self.model)
        answer = None
        if status in (cp_model.FEASIBLE, cp_model.UNKNOWN):
            self.timeouts += 1
        if status in (cp_model.OPTIMAL, cp_model.FEASIBLE):
            self.found += 1
            answer = self.solver._decode(self.cp, (self.objective,))
        self.solve_seconds += time.perf_counter() - began
        return answer

    def _uav_arcs(self, u: int) -> dict[tuple[int, int, str], cp_model.IntVar]:
        arcs = self._arcs.get(u)
        if arcs is None:
            arcs = self._arcs[u] = {(a.i, a.j, a.profile): a.literal
                                    for a in self.solver.mission.arcs_of[u]}
        return arcs

    def _literals(self, plan: Plan, fix: set[str]) -> list[cp_model.IntVar] | None:
        """Assumption literals fixing the chosen decisions; None if the model lacks one."""
        mm, inst = self.solver.mission, self.instance
        out: list[cp_model.IntVar] = []
        performs = {(inst.task_index[tid], inst.uav_index[uid])
                    for tid, tp in plan.tasks.items() for uid in tp.uavs}
        if "assignments" in fix:
            if not performs <= self._pairs:
                return None
            out += [v if key in performs else ~v for key, v in mm.x.items()]
        for uid, up in plan.uavs.items():
            u = inst.uav_index[uid]
            node = {t: k + 1 for k, t in enumerate(mm.nodes[u])}
            seq = [node.get(inst.task_index[tid]) for tid in up.sequence]
            if None in seq:
                return None
            legs = list(zip([DEPOT, *seq], [*seq, DEPOT], strict=True)) if seq else []
            if "orders" in fix:
                for leg in legs:
                    if (u, *leg) not in mm.legs:
                        return None
                    out.append(mm.legs[u, leg[0], leg[1]])
                if "profiles" in fix:
                    profiles = [plan.tasks[tid].uavs[uid].profile for tid in up.sequence]
                    profiles.append(up.return_profile)
                    arcs = self._uav_arcs(u)
                    for (i, j), p in zip(legs, profiles, strict=True):
                        if (i, j, p) not in arcs:
                            return None
                        out.append(arcs[i, j, p])
            if "gcss" in fix and up.sequence:
                g = inst.gcs_index.get(up.gcs)
                if g is None or (u, g) not in mm.gcs:
                    return None
                out.append(mm.gcs[u, g])
        if "sensors" in fix:
            for tid, tp in plan.tasks.items():
                for uid, a in tp.uavs.items():
                    key = (inst.task_index[tid], inst.uav_index[uid], a.sensor)
                    if key not in mm.sensor:
                        return None
                    out.append(mm.sensor[key])
        return out


def repair_oracle(instance: Instance, objective: str = "distance_nm",
                  fix: Sequence[str] = ("assignments", "orders"), **kwargs
                  ) -> Callable[[Instance, Plan], Plan | None]:
    """A ``repair(instance, plan)`` callable for the GA, backed by one `Completer`
    (``kwargs`` go to it); the completer is the callable's ``completer`` attribute."""
    completer = Completer(instance, objective, **kwargs)

    def repair(inst: Instance, plan: Plan) -> Plan | None:
        return completer.complete(plan, fix)

    repair.completer = completer  # type: ignore[attr-defined]
    return repair
