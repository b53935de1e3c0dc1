"""The completion oracle: fix some decisions of a plan and let CP-SAT choose the rest.

`Completer` keeps one CP-SAT model per objective and answers each call by solving it
under assumptions (the fixed decisions), so that thousands of calls reuse one model.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from ortools.sat.python import cp_model

from mpp.cp.model import DEPOT
from mpp.cp.solve import Solver, configure
from mpp.model import Instance, Plan

DECISIONS = ("assignments", "orders", "gcss", "profiles", "sensors")


class Completer:
    """Best completions of partial plans for one objective (CP-SAT under assumptions)."""

    def __init__(self, instance: Instance, objective: str = "distance_nm", *,
                 time_limit: float = 5.0, workers: int | None = 1) -> None:
        self.instance = instance
        self.solver = Solver(instance)
        self.objective = objective
        self.model = self.solver.mission.model.clone()
        self.model.minimize(self.solver.mission.objective[objective])
        self.cp = cp_model.CpSolver()
        configure(self.cp, workers, time_limit)
        self.calls = 0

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
            return None
        self.model.clear_assumptions()
        self.model.clear_hints()
        self.model.add_assumptions(literals)
        self.solver._add_hint(self.model, plan)
        status = self.cp.solve(self.model)
        if status not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
            return None
        return self.solver._decode(self.cp)

    def _literals(self, plan: Plan, fix: set[str]) -> list[cp_model.IntVar] | None:
        """Assumption literals fixing the chosen decisions; None if the model lacks one."""
        mm, inst = self.solver.mission, self.instance
        out: list[cp_model.IntVar] = []
        performs = {(inst.task_index[tid], inst.uav_index[uid])
                    for tid, tp in plan.tasks.items() for uid in tp.uavs}
        if "assignments" in fix:
            if not performs <= set(mm.x):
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
                    arcs = {(a.i, a.j, a.profile): a.literal for a in mm.arcs if a.u == u}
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
    """A ``repair(instance, plan)`` callable for the GA, backed by one `Completer`."""
    completer = Completer(instance, objective, **kwargs)

    def repair(inst: Instance, plan: Plan) -> Plan | None:
        return completer.complete(plan, fix)

    return repair
