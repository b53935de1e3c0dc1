"""mpp: mission planning for teams of UAVs controlled from several ground control stations.

The public API, one import away::

    import mpp
    instance = mpp.load("instances/5.json")
    verdict = mpp.evaluate(instance, mpp.load_plan("instances/plans/5.json", instance))
    front = mpp.solve(instance, ["distance_nm", "makespan_h"])
"""

from mpp.cp import optimize
from mpp.errors import (
    InfeasibleError,
    InstanceError,
    MppError,
    NoPlanError,
    OutputError,
    PlanError,
)
from mpp.evaluate import Evaluation, Violation, evaluate
from mpp.front import Front
from mpp.ga import nsga2
from mpp.generator import generate
from mpp.heuristic import construct, lns_front
from mpp.io import load_front, load_instance, load_plan, save_front, save_plan
from mpp.mobb import exact_front
from mpp.model import OBJECTIVES, Instance, Plan
from mpp.recommend import recommend
from mpp.report import write_report
from mpp.solve import solve, write_solution

load = load_instance

__all__ = [
    "OBJECTIVES", "Evaluation", "Front", "InfeasibleError", "Instance", "InstanceError",
    "MppError", "NoPlanError", "OutputError", "Plan", "PlanError", "Violation", "construct",
    "evaluate", "exact_front", "generate", "lns_front", "load", "load_front", "load_instance",
    "load_plan", "nsga2", "optimize", "recommend", "save_front", "save_plan", "solve",
    "write_report", "write_solution",
]
