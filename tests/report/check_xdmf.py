#!/usr/bin/env python3
"""Independent check of a graindem XDMF sidecar with h5py and xml.etree (not our reader).

Every DataItem that points into HDF5 must name an existing dataset whose shape and number type
match the DataItem; every hyperslab must lie inside its dataset and have as many values as its
Dimensions; every grid's connectivity must index existing points, and every attribute must have
one value (or one vector) per point or per cell. Prints one JSON object:
  {"grids": n, "particles": points of the last "particles" grid,
   "force": first normal force of the last "force_chains" grid, "force_grid_time": its time}
and exits 1 with the reasons if anything does not match.

usage: check_xdmf.py FILE.xdmf
"""
import json
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

errors = []


def dims_of(item):
    return [int(x) for x in item.get("Dimensions").split()]


def resolve(item, base):
    """Values of a DataItem as a numpy array shaped by its Dimensions; records mismatches."""
    kind = item.get("ItemType", "Uniform")
    dims = dims_of(item)
    if kind == "HyperSlab":
        spec, data = list(item)
        start, stride, count = np.array(resolve(spec, base), dtype=np.int64).reshape(3, -1)
        values = resolve(data, base)
        if values is None:
            return None
        if len(start) != values.ndim:
            errors.append(f"hyperslab rank {len(start)} != dataset rank {values.ndim}")
            return None
        for d in range(values.ndim):
            last = start[d] + (count[d] - 1) * stride[d]
            if start[d] < 0 or last >= values.shape[d]:
                errors.append(f"hyperslab dim {d}: {start[d]}..{last} outside 0..{values.shape[d]-1}")
                return None
        sl = tuple(slice(start[d], start[d] + count[d] * stride[d], stride[d]) for d in range(values.ndim))
        out = values[sl]
        if out.size != int(np.prod(dims)):
            errors.append(f"hyperslab of {out.size} values declared as {dims}")
            return None
        return out.reshape(dims)
    fmt = item.get("Format", "XML")
    number = item.get("NumberType", item.get("DataType", "Float"))
    precision = int(item.get("Precision", "4"))
    if fmt == "XML":
        values = np.array(item.text.split(), dtype=np.int64 if number == "Int" else np.float64)
        if values.size != int(np.prod(dims)):
            errors.append(f"inline item of {values.size} values declared as {dims}")
            return None
        return values.reshape(dims)
    if fmt != "HDF":
        errors.append(f"unknown Format {fmt}")
        return None
    file_name, path = item.text.strip().split(":", 1)
    h5_path = os.path.join(base, file_name)
    with h5py.File(h5_path, "r") as f:
        if path not in f or not isinstance(f[path], h5py.Dataset):
            errors.append(f"{path}: no such dataset in {file_name}")
            return None
        ds = f[path]
        if list(ds.shape) != dims:
            errors.append(f"{path}: shape {list(ds.shape)} but Dimensions {dims}")
        kind_ok = (number == "Int" and ds.dtype.kind in "iu") or (number == "Float" and ds.dtype.kind == "f")
        if not kind_ok:
            errors.append(f"{path}: dtype {ds.dtype} but NumberType {number}")
        if ds.dtype.itemsize != precision:
            errors.append(f"{path}: {ds.dtype.itemsize} bytes but Precision {precision}")
        return ds[()]


def components(attr_type):
    return {"Scalar": 1, "Vector": 3}.get(attr_type)


def check_grid(grid, base):
    topo = grid.find("Topology")
    geo = grid.find("Geometry")
    name = grid.get("Name")
    elements = int(topo.get("NumberOfElements"))
    per = int(topo.get("NodesPerElement"))
    conn = resolve(topo.find("DataItem"), base)
    points = resolve(geo.find("DataItem"), base)
    if conn is None or points is None:
        return None
    if geo.get("GeometryType") != "XYZ" or points.size % 3:
        errors.append(f"{name}: geometry is not XYZ triples")
        return None
    npoints = points.size // 3
    if conn.size != elements * per:
        errors.append(f"{name}: {conn.size} connectivity entries for {elements} x {per}")
    if conn.size and (conn.min() < 0 or conn.max() >= npoints):
        errors.append(f"{name}: connectivity outside 0..{npoints-1}")
    values = {}
    for attr in grid.findall("Attribute"):
        v = resolve(attr.find("DataItem"), base)
        if v is None:
            continue
        n = npoints if attr.get("Center") == "Node" else elements
        c = components(attr.get("AttributeType"))
        if c is None:
            c = v.size // n if n else 0
        if v.size != n * c:
            errors.append(f"{name}/{attr.get('Name')}: {v.size} values for {n} x {c}")
        values[attr.get("Name")] = v.reshape(-1)
    return {"name": name, "points": npoints, "elements": elements, "values": values,
            "time": float(grid.find("Time").get("Value")) if grid.find("Time") is not None else None}


def main():
    path = sys.argv[1]
    base = os.path.dirname(os.path.abspath(path))
    root = ET.parse(path).getroot()
    if root.tag != "Xdmf":
        errors.append("root element is not Xdmf")
    grids = [g for g in root.iter("Grid") if g.get("GridType", "Uniform") == "Uniform"]
    summary = {"grids": len(grids), "particles": None, "force": None, "force_grid_time": None}
    for g in grids:
        r = check_grid(g, base)
        if r is None:
            continue
        if r["name"] == "particles":
            summary["particles"] = r["points"]
        if r["name"].startswith("force_chains") and "normal_force_N" in r["values"]:
            summary["force"] = float(r["values"]["normal_force_N"][0])
            summary["force_grid_time"] = r["time"]
    print(json.dumps(summary))
    if errors:
        print("\n".join(errors), file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
