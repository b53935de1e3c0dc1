"""MOGA-CSP: the paper's multi-objective genetic algorithm on DEAP.

``nsga2(instance, objectives, seed=...)`` returns a `GAResult` whose `mpp.front.Front`
holds feasible non-dominated plans; `mpp.ga.encoding` (chromosome), `mpp.ga.operators`
(crossover and mutation), `mpp.ga.decode` (chromosome to plan, the schedule) and
`mpp.ga.fitness` (the two-phase fitness, the repair hook, process maps) are its parts.
"""

from mpp.ga.algorithm import GAParams, nsga2
from mpp.ga.decode import Decoded, Decoder
from mpp.ga.encoding import Chromosome, GeneSpace
from mpp.ga.fitness import ChromosomeFitness, Outcome, ProcessMap, Repair
from mpp.ga.result import GAResult, GenerationStats, Statistics

__all__ = [
    "ChromosomeFitness", "Chromosome", "Decoded", "Decoder", "GAParams", "GAResult",
    "GenerationStats", "GeneSpace", "Outcome", "ProcessMap", "Repair", "Statistics", "nsga2",
]
