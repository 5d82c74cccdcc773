"""Readers of graindem's result files (HDF5; docs/hdf5-layout.md, docs/direct-shear.md "Files",
docs/template-library.md), one per file kind, returning NumPy arrays and pandas frames:

- ``read_shear_result(path)``     format ``graindem.direct_shear``: series, peak, residual, snapshots
- ``read_campaign(path)``         ``graindem.direct_shear_campaign``: table, Mohr–Coulomb fits, tests
- ``read_specimen(path)``         ``graindem.specimen``: bodies, members, walls, state
- ``read_run_file(path)``         ``graindem.run``: time series, trajectory, contacts of a scene run
- ``read_template_library(path)`` ``graindem.template_library``: templates and their descriptors
- ``read_result(path)``           any of them, by the file's ``format`` attribute

SI units throughout; the column and key names carry them (``shear_stress_pa``, ``time_s``)."""

import dataclasses
from typing import Any, Dict, List, Optional

import h5py
import numpy as np
import pandas as pd

FORMATS = {
    "graindem.direct_shear": "read_shear_result",
    "graindem.direct_shear_campaign": "read_campaign",
    "graindem.specimen": "read_specimen",
    "graindem.run": "read_run_file",
    "graindem.template_library": "read_template_library",
}


def _value(v):
    if isinstance(v, bytes):
        return v.decode("utf-8")
    if isinstance(v, np.ndarray):
        if v.dtype.kind in "SO":
            return [x.decode("utf-8") if isinstance(x, bytes) else x for x in v.tolist()]
        return v
    if isinstance(v, np.generic):
        return v.item()
    return v


def _attrs(obj):
    return {k: _value(v) for k, v in obj.attrs.items()}


def _datasets(group):
    """The datasets directly in ``group`` as NumPy arrays (subgroups left out)."""
    return {k: v[()] for k, v in group.items() if isinstance(v, h5py.Dataset)}


def _units(group):
    return {k: _value(v.attrs["units"]) for k, v in group.items()
            if isinstance(v, h5py.Dataset) and "units" in v.attrs}


def _split(text):
    if isinstance(text, list):
        return text
    if not text:
        return []
    sep = "\n" if "\n" in text else ","
    return [t for t in text.split(sep) if t]


def _open(path, expected):
    f = h5py.File(path, "r")
    fmt = _value(f.attrs.get("format", b""))
    if fmt != expected:
        f.close()
        raise ValueError(f"{path}: format is '{fmt}', not '{expected}' (read_result reads any "
                         "graindem file)")
    return f


@dataclasses.dataclass
class Snapshot:
    """A micro snapshot of a shear test (docs/direct-shear.md): at a shear ratio or at the peak.
    ``attrs``: shear_ratio, shear_stress_pa, contacts, strong_contacts, fabric anisotropies …;
    ``arrays``: fabric tensors, rose and mobilisation histograms; ``force_chains``: the contact
    list (point_m, normal, normal_force_n, tangential_force_n, body_i, body_j (−1: wall), strong,
    body_position_m, segment_m, mobilisation) or None."""
    label: str
    attrs: Dict[str, Any]
    arrays: Dict[str, np.ndarray]
    force_chains: Optional[Dict[str, np.ndarray]]

    @property
    def shear_ratio(self):
        return self.attrs["shear_ratio"]


@dataclasses.dataclass
class ShearResult:
    """A direct shear test. ``series``: one row per sample (every 0.2 % of shear ratio), columns
    time_s, shear_ratio, displacement_m, shear_stress_pa, normal_stress_pa, void_ratio, dilation,
    coordination_number, …; ``units``: each column's unit; ``peak`` and ``residual``: the summary
    figures; ``snapshots``: label → Snapshot, in shear-ratio order; ``attrs``: every root
    attribute (options, shear rate, run figures)."""
    attrs: Dict[str, Any]
    series: pd.DataFrame
    units: Dict[str, str]
    peak: Dict[str, float]
    residual: Dict[str, float]
    snapshots: Dict[str, Snapshot]

    @property
    def normal_stress_pa(self):
        return self.attrs["normal_stress_target_pa"]


def _read_shear_group(g):
    a = _attrs(g)
    s = g["series"]
    series = pd.DataFrame({k: v for k, v in _datasets(s).items() if v.ndim == 1})
    peak = {"shear_stress_pa": a["peak_shear_stress_pa"], "shear_ratio": a["peak_shear_ratio"],
            "shear_stress_raw_pa": a["peak_shear_stress_raw_pa"],
            "friction_angle_deg": a["peak_friction_angle_deg"]}
    residual = {"shear_stress_pa": a["residual_shear_stress_pa"],
                "friction_angle_deg": a["residual_friction_angle_deg"],
                "from_ratio": a["residual_from_ratio"]}
    snaps = []
    for label, sg in g["snapshots"].items():
        fc = _datasets(sg["force_chains"]) if "force_chains" in sg else None
        snaps.append(Snapshot(label, _attrs(sg), _datasets(sg), fc))
    snaps.sort(key=lambda x: (x.label == "peak", x.attrs.get("shear_ratio", 0.0)))
    return ShearResult(a, series, _units(s), peak, residual, {x.label: x for x in snaps})


def read_shear_result(path):
    """A shear result file (``shear_test.h5``) as a ShearResult."""
    with _open(path, "graindem.direct_shear") as f:
        return _read_shear_group(f)


@dataclasses.dataclass
class Campaign:
    """Shear tests of one sample at several normal stresses. ``table``: normal_stress_pa,
    peak_shear_stress_pa, residual_shear_stress_pa, initial_void_ratio per test; ``peak_fit``
    and ``residual_fit``: the Mohr–Coulomb lines τ = c + σ tan φ (friction_angle_deg,
    cohesion_pa, r_squared); ``tests``: each test's ShearResult (its attrs add
    specimen_void_ratio, specimen_coordination_number)."""
    attrs: Dict[str, Any]
    table: pd.DataFrame
    peak_fit: Dict[str, float]
    residual_fit: Dict[str, float]
    tests: List[ShearResult]


def read_campaign(path):
    """A campaign file (``campaign.h5``) as a Campaign."""
    with _open(path, "graindem.direct_shear_campaign") as f:
        a = _attrs(f)
        fits = {p: {k: a[p + k] for k in ("friction_angle_deg", "cohesion_pa", "r_squared")}
                for p in ("peak_", "residual_")}
        table = pd.DataFrame(_datasets(f["table"]))
        names = sorted(f["tests"], key=lambda n: int(n.rsplit("_", 1)[1]))
        tests = [_read_shear_group(f["tests"][n]) for n in names]
        return Campaign(a, table, fits["peak_"], fits["residual_"], tests)


@dataclasses.dataclass
class Specimen:
    """A consolidated specimen (``specimen.h5``). ``bodies``: position_m [N, 3], velocity_m_s,
    orientation_wxyz [N, 4], mass_kg, volume_m3, shape, …; ``shape_names``; ``members``: body,
    radius_m, offset_m, position_m …; ``walls`` (``wall_names``); ``state``: height_m, stresses
    [Pa], void_ratio, coordination_number, unbalanced_force_ratio, kinetic_energy_ratio,
    equilibrium, contact_stress_pa [3, 3]; ``material``; ``attrs``: the root attributes."""
    attrs: Dict[str, Any]
    material: Dict[str, Any]
    bodies: Dict[str, np.ndarray]
    shape_names: List[str]
    members: Dict[str, np.ndarray]
    walls: Dict[str, np.ndarray]
    wall_names: List[str]
    state: Dict[str, Any]


def read_specimen(path):
    """A specimen file as a Specimen."""
    with _open(path, "graindem.specimen") as f:
        state = _attrs(f["state"])
        state.update(_datasets(f["state"]))
        return Specimen(_attrs(f), _attrs(f["material"]), _datasets(f["bodies"]),
                        _split(_attrs(f["bodies"]).get("shape_names", "")),
                        _datasets(f["members"]), _datasets(f["walls"]),
                        _split(_attrs(f["walls"]).get("names", "")), state)


@dataclasses.dataclass
class RunFile:
    """A scene run (``graindem run --local``, a scene job). ``timeseries``: the scalar series
    (time_s, step, kinetic energies [J], contact_count) as a frame, ``timeseries_arrays`` the
    per-wall ones (wall_force_N [T, W, 3], wall_position_m); ``trajectory``: time_s, step,
    position_m [F, N, 3], velocity_m_s, orientation_wxyz …; ``contacts``: all frames' contacts,
    ``frame_contacts(f)`` those of frame f; ``bodies``, ``members``, ``walls`` (``wall_names``)."""
    attrs: Dict[str, Any]
    bodies: Dict[str, np.ndarray]
    members: Dict[str, np.ndarray]
    walls: Dict[str, np.ndarray]
    wall_names: List[str]
    timeseries: pd.DataFrame
    timeseries_arrays: Dict[str, np.ndarray]
    trajectory: Dict[str, np.ndarray]
    contacts: Dict[str, np.ndarray]

    def frame_contacts(self, frame):
        """The contacts of trajectory frame ``frame`` (rows frame_offset[f] … frame_offset[f+1]−1)."""
        off = self.contacts["frame_offset"]
        lo, hi = int(off[frame]), int(off[frame + 1])
        return {k: v[lo:hi] for k, v in self.contacts.items() if k != "frame_offset"}


def read_run_file(path):
    """A scene run's result file as a RunFile."""
    with _open(path, "graindem.run") as f:
        ts = _datasets(f["timeseries"])
        frame = pd.DataFrame({k: v for k, v in ts.items() if v.ndim == 1})
        return RunFile(_attrs(f), _datasets(f["bodies"]), _datasets(f["members"]),
                       _datasets(f["walls"]), _split(_attrs(f["walls"]).get("names", "")), frame,
                       {k: v for k, v in ts.items() if v.ndim > 1}, _datasets(f["trajectory"]),
                       _datasets(f["contacts"]) if "contacts" in f else {})


@dataclasses.dataclass
class Template:
    """One shape template: ``spheres`` [S, 4] (x, y, z, r in the body frame [m]),
    ``sh_coefficients`` (real SH, index n² + n + m [m]), ``descriptors`` (volume,
    surface_area, equivalent_diameter, sphericity, elongation, flatness, convexity …),
    ``particle`` (exact mass properties per unit density: centroid, inertia [m⁵],
    principal_moments, principal_axes), ``deviation`` (the clump's against the particle's)."""
    name: str
    attrs: Dict[str, Any]
    spheres: np.ndarray
    sh_degree: int
    sh_coefficients: np.ndarray
    descriptors: Dict[str, float]
    particle: Dict[str, Any]
    deviation: Dict[str, Any]
    generation: Dict[str, Any]


@dataclasses.dataclass
class TemplateLibrary:
    attrs: Dict[str, Any]
    templates: List[Template]

    def frame(self):
        """One row per template: its descriptors, sphere count and volume deviation."""
        rows = []
        for t in self.templates:
            row = {"name": t.name, "spheres": len(t.spheres)}
            row.update(t.descriptors)
            row["clump_volume_deviation"] = t.deviation.get("volume", float("nan"))
            rows.append(row)
        return pd.DataFrame(rows).set_index("name")


def read_template_library(path):
    """A template library (``templates.h5``, ``graindem templates build``) in build order."""
    with _open(path, "graindem.template_library") as f:
        group = f["templates"]
        order = _split(_attrs(group).get("order", "")) or list(group)
        out = []
        for name in order:
            g = group[name]
            particle = _attrs(g["particle"])
            particle.update(_datasets(g["particle"]))
            deviation = {}
            if "deviation" in g and "clump" in g["deviation"]:
                deviation = _attrs(g["deviation"]["clump"])
                deviation.update(_datasets(g["deviation"]["clump"]))
            out.append(Template(name, _attrs(g), g["spheres"][()], int(g["sh"].attrs["degree"]),
                                g["sh"]["coefficients"][()], _attrs(g["descriptors"]), particle,
                                deviation, _attrs(g["generation"])))
        return TemplateLibrary(_attrs(f), out)


def read_result(path):
    """Any graindem result file, read by the reader its ``format`` attribute names."""
    with h5py.File(path, "r") as f:
        fmt = _value(f.attrs.get("format", b""))
    if fmt not in FORMATS:
        raise ValueError(f"{path}: format '{fmt}' is not a graindem result file "
                         f"({', '.join(FORMATS)})")
    return globals()[FORMATS[fmt]](path)
