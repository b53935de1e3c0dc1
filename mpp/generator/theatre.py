"""Where a generated mission happens: a disc of theatre on Earth, its land, local coordinates.

Shapes are drawn in a local plane (an azimuthal equidistant projection centred on the
theatre, x east and y north in NM) and turned into ``[lon, lat]`` for the file. A wavy
coastline splits the disc into land (bases and GCSs stand there) and sea.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from pyproj import Transformer

from mpp.geo import METRES_PER_NM

COORDINATE_DECIMALS = 6
"""Positions are written with 6 decimals (about 0.1 m), and used as written."""


@dataclass(frozen=True)
class Theatre:
    """A disc of ``radius_nm`` around ``(lon0, lat0)`` with a coastline through it."""

    lon0: float
    lat0: float
    radius_nm: float
    sea_bearing: float
    """Direction (radians, counter-clockwise from east) in which the sea lies."""
    coast_offset_nm: float
    wave_nm: float
    wavelength_nm: float
    wave_phase: float

    @cached_property
    def _projection(self) -> str:
        return (f"+proj=aeqd +lat_0={self.lat0} +lon_0={self.lon0} +ellps=WGS84 "
                "+units=m +no_defs")

    @cached_property
    def _inverse(self) -> Transformer:
        return Transformer.from_crs(self._projection, "EPSG:4326", always_xy=True)

    @cached_property
    def _forward(self) -> Transformer:
        return Transformer.from_crs("EPSG:4326", self._projection, always_xy=True)

    def local(self, lonlat: np.ndarray) -> np.ndarray:
        """``(n, 2)`` ``[lon, lat]`` as local NM coordinates."""
        lonlat = np.asarray(lonlat, dtype=float).reshape(-1, 2)
        x, y = self._forward.transform(lonlat[:, 0], lonlat[:, 1])
        return np.column_stack([x, y]) / METRES_PER_NM

    def lonlat(self, xy: np.ndarray) -> np.ndarray:
        """Local ``(n, 2)`` NM coordinates as ``(n, 2)`` rounded ``[lon, lat]``."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2) * METRES_PER_NM
        lon, lat = self._inverse.transform(xy[:, 0], xy[:, 1])
        return np.round(np.column_stack([lon, lat]), COORDINATE_DECIMALS)

    def on_land(self, xy: np.ndarray) -> bool:
        """Whether the local point ``xy`` is on the land side of the coast."""
        c, s = math.cos(self.sea_bearing), math.sin(self.sea_bearing)
        u = xy[0] * c + xy[1] * s
        v = -xy[0] * s + xy[1] * c
        coast = self.coast_offset_nm + self.wave_nm * math.sin(
            2 * math.pi * v / self.wavelength_nm + self.wave_phase)
        return u < coast

    def inside(self, xy: np.ndarray, margin: float = 0.0) -> bool:
        """Whether the local point ``xy`` is in the disc, ``margin`` NM from its edge."""
        return math.hypot(xy[0], xy[1]) <= self.radius_nm - margin

    def clip(self, xy: np.ndarray, share: float = 0.95) -> np.ndarray:
        """``xy`` pulled towards the centre until it is within ``share`` of the radius."""
        r = math.hypot(xy[0], xy[1])
        limit = share * self.radius_nm
        return xy if r <= limit else xy * (limit / r)


def draw_theatre(rng: random.Random) -> Theatre:
    """A theatre 400-900 NM wide at mid latitudes, away from the antimeridian."""
    radius = rng.uniform(200.0, 450.0)
    return Theatre(
        lon0=round(rng.uniform(-160.0, 160.0), 3), lat0=round(rng.uniform(-55.0, 55.0), 3),
        radius_nm=radius, sea_bearing=rng.uniform(0.0, 2 * math.pi),
        coast_offset_nm=rng.uniform(-0.15, 0.35) * radius,
        wave_nm=rng.uniform(0.05, 0.15) * radius,
        wavelength_nm=rng.uniform(0.5, 1.5) * radius, wave_phase=rng.uniform(0, 2 * math.pi),
    )


def draw_sites(theatre: Theatre, rng: random.Random, n: int,
               separation_nm: float) -> list[np.ndarray]:
    """``n`` local points on land, inside the disc, about ``separation_nm`` apart."""
    sites: list[np.ndarray] = []
    tries = 0
    while len(sites) < n:
        r = theatre.radius_nm * 0.85 * math.sqrt(rng.random())
        a = rng.uniform(0, 2 * math.pi)
        p = np.array([r * math.cos(a), r * math.sin(a)])
        tries += 1
        if tries % 200 == 0:
            separation_nm *= 0.8  # crowded: accept closer sites
        if theatre.on_land(p) and all(np.hypot(*(p - q)) >= separation_nm for q in sites):
            sites.append(p)
    return sites


def near_site(theatre: Theatre, rng: random.Random, site: np.ndarray,
              low_nm: float, high_nm: float) -> np.ndarray:
    """A land point ``low_nm`` to ``high_nm`` from ``site`` (``site`` itself if none found)."""
    for _ in range(100):
        d = rng.uniform(low_nm, high_nm)
        a = rng.uniform(0, 2 * math.pi)
        p = site + d * np.array([math.cos(a), math.sin(a)])
        if theatre.on_land(p) and theatre.inside(p, 0.05 * theatre.radius_nm):
            return p
    return site.copy()
