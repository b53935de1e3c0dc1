"""mpp: mission planning for teams of UAVs controlled from several ground control stations.

The public API, one import away::

    import mpp
    instance = mpp.load("instances/5.json")
    verdict = mpp.evaluate(instance, mpp.load_plan("instances/plans/5.json", instance))
"""

from mpp.errors import InfeasibleError, InstanceError, MppError, PlanError
from mpp.evaluate import Evaluation, Violation, evaluate
from mpp.io import load_instance, load_plan, save_plan
from mpp.model import OBJECTIVES, Instance, Plan

load = load_instance

__all__ = [
    "OBJECTIVES", "Evaluation", "InfeasibleError", "Instance", "InstanceError", "MppError",
    "Plan", "PlanError", "Violation", "evaluate", "load", "load_instance", "load_plan",
    "save_plan",
]
