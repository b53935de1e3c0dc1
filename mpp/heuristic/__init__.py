"""The construction heuristic and the large-neighbourhood search for big missions.

`construct` gives one feasible plan by regret insertion (about a second at 100 tasks);
`lns_front` turns it into a front by ruin and recreate over weighted runs.
"""

from mpp.heuristic.search import SearchStats, construct, lns_front

__all__ = ["SearchStats", "construct", "lns_front"]
