"""The exact multi-objective front (the role of the paper's MOBB), over CP-SAT."""

from mpp.mobb.epsilon import exact_front

__all__ = ["exact_front"]
