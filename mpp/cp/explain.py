"""Why a well-formed mission has no feasible plan.

First the precheck (a task that too few UAVs can ever perform, for sensor, coverage,
range, autonomy, fuel or reach reasons); then CP-SAT with every dependency, GCS capacity
and UAV limit guarded by an assumption literal, whose infeasible core names the groups
that together admit no plan.
"""

from __future__ import annotations

from ortools.sat.python import cp_model

from mpp.cp.model import MissionModel
from mpp.cp.precheck import precheck
from mpp.cp.solve import configure
from mpp.errors import InfeasibleError
from mpp.model import Instance


def infeasible_core(instance: Instance, time_limit: float | None = None) -> list[str] | None:
    """The constraint groups of an infeasible core; [] if the rules that cannot be relaxed
    (assignments, coverage, sequencing, windows) conflict alone; None if feasible."""
    mission = MissionModel(instance, explain=True)
    model = mission.model
    names = list(mission.groups)
    model.add_assumptions([mission.groups[n] for n in names])
    solver = cp_model.CpSolver()
    configure(solver, 1, time_limit)  # infeasible cores need a single worker
    status = solver.solve(model)
    if status != cp_model.INFEASIBLE:
        return None
    literals = {mission.groups[n].index: n for n in names}
    return [literals[i] for i in solver.sufficient_assumptions_for_infeasibility()
            if i in literals]


def explain_infeasibility(instance: Instance, time_limit: float | None = None) -> None:
    """Raise `InfeasibleError` explaining why ``instance`` has no feasible plan."""
    precheck(instance)
    core = infeasible_core(instance, time_limit)
    if core is None:
        return
    if not core:
        raise InfeasibleError(
            "no plan exists: the tasks' windows, coverage and sequencing conflict even "
            "without any dependency, GCS capacity or UAV limit")
    raise InfeasibleError("no plan satisfies these together: " + "; ".join(core))
