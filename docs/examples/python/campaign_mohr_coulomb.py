#!/usr/bin/env python3
"""Submits a direct shear campaign to graindemd — one sample consolidated to each normal stress
and sheared at it — watches it, fetches campaign.h5 and plots the peak and residual shear
stresses against the normal stress with their Mohr–Coulomb lines τ = c + σ tan φ.

    python3 campaign_mohr_coulomb.py --server 127.0.0.1:50051 -o mohr_coulomb.png

The defaults (400 spheres in a 12 × 12 mm box, four stresses, fast preset, 20 % shear) take a
few minutes on two cores; --particles 150 --box-mm 9 --stresses 25e3,75e3 --max-shear-ratio
0.04 takes seconds."""

import argparse
import math

import matplotlib

matplotlib.use("Agg")  # files only; no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import graindem  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--server", default=None, help="[$GRAINDEM_SERVER or 127.0.0.1:50051]")
    p.add_argument("--particles", type=int, default=400)
    p.add_argument("--box-mm", type=float, default=12.0, help="box side [mm]; height 3 × side")
    p.add_argument("--stresses", default="25e3,50e3,75e3,100e3", help="normal stresses [Pa]")
    p.add_argument("--max-shear-ratio", type=float, default=0.2)
    p.add_argument("--seed", type=int, default=3)
    p.add_argument("-o", "--output", default="mohr_coulomb.png", help="figure (PNG, SVG, PDF)")
    p.add_argument("--result", default="campaign.h5", help="where the campaign file is saved")
    a = p.parse_args()

    side = a.box_mm * 1e-3
    stresses = [float(s) for s in a.stresses.split(",")]
    spec = {"display_name": f"campaign of {a.particles} spheres at {a.stresses} Pa",
            "campaign": {
                "specimen": {"particle_count": a.particles, "seed": a.seed,
                             "box_size_m": {"x": side, "y": side, "z": 3 * side},
                             "accuracy": "ACCURACY_FAST"},
                "normal_stresses_pa": stresses,
                "shear": {"accuracy": "ACCURACY_FAST", "max_shear_ratio": a.max_shear_ratio}}}
    with graindem.Client(a.server) as client:
        job = client.submit(spec)
        print(f"submitted {job.name}")
        last = [None]

        def show(update):  # one line per stage, phase and test, and the last one
            key = (update.progress.test_index, update.progress.stage, update.progress.phase)
            if key != last[0] or update.job.state in graindem.TERMINAL_STATES:
                print(update.text, flush=True)
                last[0] = key

        job = client.wait(job.name, on_update=show)
        client.fetch(job.name, a.result)
    c = graindem.read_campaign(a.result)

    t = c.table
    sigma = t["normal_stress_pa"].to_numpy() / 1e3
    fig, ax = plt.subplots(figsize=(6, 4.5))
    s = np.linspace(0, sigma.max() * 1.1, 50)
    for name, fit, marker in (("peak", c.peak_fit, "o"), ("residual", c.residual_fit, "s")):
        tau = t[name + "_shear_stress_pa"].to_numpy() / 1e3
        line = fit["cohesion_pa"] / 1e3 + s * math.tan(math.radians(fit["friction_angle_deg"]))
        ax.plot(sigma, tau, marker, label=f"{name} (tests)")
        ax.plot(s, line, "-", label=f"{name}: phi = {fit['friction_angle_deg']:.1f} deg, "
                                    f"c = {fit['cohesion_pa'] / 1e3:.2f} kPa, "
                                    f"R^2 = {fit['r_squared']:.3f}")
        # The same line by NumPy's least squares, as a check of the file's fit.
        slope, intercept = np.polyfit(sigma, tau, 1)
        print(f"{name}: phi {fit['friction_angle_deg']:.2f} deg, c {fit['cohesion_pa']:.1f} Pa "
              f"(file); phi {math.degrees(math.atan(slope)):.2f} deg, c {1e3 * intercept:.1f} Pa "
              "(numpy.polyfit)")
    ax.set_xlabel("normal stress sigma_n [kPa]")
    ax.set_ylabel("shear stress tau [kPa]")
    ax.set_xlim(0, s.max())
    ax.set_ylim(0, None)
    ax.set_title(f"Mohr-Coulomb fit, {c.attrs['bodies']} spheres, e0 = "
                 f"{t['initial_void_ratio'].iloc[0]:.3f}")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.output, dpi=120)
    print(f"figure: {a.output}; campaign file: {a.result}")


if __name__ == "__main__":
    main()
