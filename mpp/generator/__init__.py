"""Generated missions, feasible by construction, with a reference plan (``mpp generate``).

Modules by role: `theatre` (where on Earth, land and sea), `shapes` (task geometries,
NFZ polygons), `routes` (fleet and reference routes), `nfzs` (zones across the routes),
`paths` (shortest paths of the reference legs), `timing` (start times and per-UAV
totals), `constraints` (dependencies, GCS figures, margins), `output` (the JSON files),
`mission` (`generate`, the order of it all and the final check).
"""

from mpp.generator.mission import GeneratorBug, Mission, generate

__all__ = ["GeneratorBug", "Mission", "generate"]
