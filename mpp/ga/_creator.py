"""The DEAP fitness classes of the GA, created once, here, and nowhere else.

DEAP's ``creator.create`` writes classes into a global module; instead this private module
defines one minimising ``base.Fitness`` subclass per number of objectives (1 to 6) as
ordinary module attributes, so they pickle, and the rest of `mpp.ga` stays free of globals.
"""

from __future__ import annotations

from deap import base

from mpp.model import OBJECTIVES

_FITNESS: dict[int, type[base.Fitness]] = {}

for _n in range(1, len(OBJECTIVES) + 1):
    _name = f"FitnessMin{_n}"
    _cls = type(_name, (base.Fitness,), {"weights": (-1.0,) * _n, "__module__": __name__})
    globals()[_name] = _cls
    _FITNESS[_n] = _cls


def fitness_class(n_objectives: int) -> type[base.Fitness]:
    """The DEAP fitness class that minimises ``n_objectives`` values."""
    try:
        return _FITNESS[n_objectives]
    except KeyError:
        raise ValueError(f"between 1 and {len(OBJECTIVES)} objectives, not {n_objectives}") \
            from None
