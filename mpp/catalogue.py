"""The default catalogue of MODEL.md: sensors, task kinds and UAV types.

The tables are plain data; `mpp.io` turns them (merged with an instance's overrides)
into the immutable `Sensor`, `TaskKind` and `UavType` objects of `mpp.model`.
"""

SENSOR_SPEEDS_KT: dict[str, float] = {
    "EOIR": 100.0,
    "EOIR_VIDEO": 90.0,
    "EOIR_THERMAL": 90.0,
    "SAR": 150.0,
    "ISAR": 150.0,
    "MPR": 110.0,
}

TASK_KINDS: dict[str, dict] = {
    "MON": {"sensors": ["EOIR_VIDEO", "ISAR"], "multi_uav": False},
    "ES": {"sensors": ["EOIR_THERMAL", "SAR"], "multi_uav": False},
    "TP": {"sensors": ["EOIR", "EOIR_VIDEO", "EOIR_THERMAL"], "multi_uav": False},
    "MAP": {"sensors": ["SAR", "ISAR", "MPR"], "multi_uav": True},
}

#: Geometry types each kind accepts (MODEL.md, instance file).
KIND_GEOMETRIES: dict[str, tuple[str, ...]] = {
    "MON": ("Point", "Polygon"),
    "ES": ("LineString",),
    "TP": ("Point",),
    "MAP": ("Polygon",),
}


def _profiles(economy: tuple[float, float], fast: tuple[float, float]) -> dict:
    return {
        "economy": {"speed_kt": economy[0], "fuel_rate_kg_h": economy[1]},
        "fast": {"speed_kt": fast[0], "fuel_rate_kg_h": fast[1]},
    }


UAV_TYPES: dict[str, dict] = {
    "URAV": {
        "range_nm": 1000.0, "autonomy_h": 20.0, "cost_per_h": 5.0, "max_speed_kt": 120.0,
        "max_fuel_kg": 500.0, "sensors": ["EOIR_VIDEO", "EOIR_THERMAL"],
        "profiles": _profiles((80, 20), (120, 35)),
        "loiter": {"speed_kt": 60.0, "fuel_rate_kg_h": 15.0},
    },
    "MALE": {
        "range_nm": 5000.0, "autonomy_h": 30.0, "cost_per_h": 10.0, "max_speed_kt": 250.0,
        "max_fuel_kg": 2500.0, "sensors": ["EOIR", "MPR"],
        "profiles": _profiles((150, 60), (250, 120)),
        "loiter": {"speed_kt": 100.0, "fuel_rate_kg_h": 50.0},
    },
    "HALE": {
        "range_nm": 15000.0, "autonomy_h": 40.0, "cost_per_h": 15.0, "max_speed_kt": 400.0,
        "max_fuel_kg": 6000.0, "sensors": ["EOIR_VIDEO", "ISAR"],
        "profiles": _profiles((300, 120), (400, 200)),
        "loiter": {"speed_kt": 200.0, "fuel_rate_kg_h": 100.0},
    },
    "UCAV": {
        "range_nm": 1500.0, "autonomy_h": 15.0, "cost_per_h": 25.0, "max_speed_kt": 450.0,
        "max_fuel_kg": 9000.0, "sensors": ["EOIR", "SAR"],
        "profiles": _profiles((300, 400), (450, 700)),
        "loiter": {"speed_kt": 200.0, "fuel_rate_kg_h": 350.0},
    },
}
