"""The exact core: the mission as a CP-SAT model, its solver, completion and diagnosis."""

from mpp.cp.complete import Completer, repair_oracle
from mpp.cp.explain import explain_infeasibility, infeasible_core
from mpp.cp.model import MissionModel
from mpp.cp.solve import Result, Solver, Status, optimize

__all__ = ["Completer", "MissionModel", "Result", "Solver", "Status", "explain_infeasibility",
           "infeasible_core", "optimize", "repair_oracle"]
