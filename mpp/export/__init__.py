"""Plans for other tools: GeoJSON for GIS viewers, QGroundControl ``.plan`` missions.

::

    from mpp.export import plan_to_geojson, plan_to_qgc
    collection = plan_to_geojson(instance, plan)   # RFC 7946 FeatureCollection
    mission = plan_to_qgc(instance, plan, "M1")    # one UAV's QGC plan file
"""

from mpp.export.geojson import plan_to_geojson
from mpp.export.qgc import plan_to_qgc
from mpp.export.route import RouteStep, route_line, route_steps

__all__ = ["RouteStep", "plan_to_geojson", "plan_to_qgc", "route_line", "route_steps"]
