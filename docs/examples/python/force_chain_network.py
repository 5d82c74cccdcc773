#!/usr/bin/env python3
"""Reads a force-chain snapshot of a shear test into a contact network with NumPy only: which
bodies touch, how strongly, and how the strong contacts (normal force above the mean) link into
chains — their clusters, the largest one's extent, and their mean direction in the shear plane.

    python3 force_chain_network.py shear_test.h5 [--snapshot peak]

The file is a shear result (`graindem fetch jobs/<shear test> -o shear_test.h5`); its snapshots
are listed with --list."""

import argparse

import numpy as np

import graindem


def components(n, i, j):
    """Connected components of an undirected graph on n nodes with edges (i, j): each node's
    label is the smallest node of its component (labels spread along the edges, with pointer
    jumping, until nothing changes)."""
    label = np.arange(n)
    while True:
        before = label.copy()
        lo = np.minimum(label[i], label[j])
        np.minimum.at(label, i, lo)
        np.minimum.at(label, j, lo)
        label = label[label]
        if np.array_equal(label, before):
            return label


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file", help="shear result file (graindem.direct_shear)")
    p.add_argument("--snapshot", default="peak", help="snapshot label [peak]")
    p.add_argument("--list", action="store_true", help="list the snapshots and exit")
    a = p.parse_args()

    r = graindem.read_shear_result(a.file)
    if a.list:
        for label, s in r.snapshots.items():
            print(f"{label}: shear ratio {100 * s.shear_ratio:.1f} %, "
                  f"{s.attrs['contacts']} contacts")
        return
    snap = r.snapshots[a.snapshot]
    fc = snap.force_chains
    bodies = len(fc["body_position_m"])
    bi, bj, fn = fc["body_i"], fc["body_j"], fc["normal_force_n"]
    particle = (bj >= 0) & (fn > 0)  # particle–particle contacts in compression
    i, j, f = bi[particle], bj[particle], fn[particle]

    # Weighted adjacency as an edge list; degree and force carried per body.
    degree = np.bincount(i, minlength=bodies) + np.bincount(j, minlength=bodies)
    load = np.bincount(i, f, bodies) + np.bincount(j, f, bodies)
    strong = f > f.mean()
    si, sj = i[strong], j[strong]
    in_chain = np.zeros(bodies, bool)
    in_chain[si] = in_chain[sj] = True
    label = components(bodies, si, sj)
    sizes = np.bincount(label[in_chain])
    sizes = sizes[sizes > 0]
    biggest = np.bincount(label[in_chain]).argmax()
    members = np.flatnonzero(in_chain & (label == biggest))
    x = fc["body_position_m"]
    extent = x[members].max(axis=0) - x[members].min(axis=0)

    # Direction of the strong contacts in the x–z (shear) plane, as a fabric-style mean of
    # 2θ so that opposite normals count the same.
    n = fc["normal"][particle][strong]
    theta = np.arctan2(n[:, 2], n[:, 0])
    mean2 = np.arctan2(np.sin(2 * theta).mean(), np.cos(2 * theta).mean())
    angle = np.degrees(mean2 / 2) % 180

    print(f"snapshot {a.snapshot}: shear ratio {100 * snap.shear_ratio:.1f} %, "
          f"tau {snap.attrs['shear_stress_pa'] / 1e3:.2f} kPa")
    print(f"{bodies} bodies, {len(f)} particle contacts, mean normal force {f.mean():.4e} N, "
          f"mean coordination {2 * len(f) / bodies:.2f}")
    print(f"{strong.sum()} strong contacts (f_n > mean) on {in_chain.sum()} bodies in "
          f"{len(sizes)} clusters; largest {sizes.max()} bodies, extent "
          f"{1e3 * extent[0]:.2f} x {1e3 * extent[1]:.2f} x {1e3 * extent[2]:.2f} mm")
    print(f"strong contact normals lean {angle:.1f} deg from +x in the x-z plane; most loaded "
          f"body {load.argmax()} carries {load.max():.4e} N over {degree[load.argmax()]} contacts")


if __name__ == "__main__":
    main()
