"""Generated missions, feasible by construction, with a reference plan (``mpp generate``).

Modules by role: `theatre` (where on Earth, land and sea), `shapes` (task geometries,
NFZ polygons), `routes` (fleet and reference routes), `nfzs` (zones across the routes),
`paths` (shortest paths of the reference legs), `timing` (start times and per-UAV
totals), `constraints` (windows, dependencies, GCSs, fuel), `mission` (`generate`).
"""

from mpp.generate.mission import GeneratorBug, Mission, generate

__all__ = ["GeneratorBug", "Mission", "generate"]
