#!/usr/bin/python3
"""sigma11 of the DEM cantilever, like the paper's Fig. 5b: the last frame of a solid.h5,
discs at their deformed positions coloured by the particle stress sigma11 [MPa].

    /usr/bin/python3 scripts/plot_cantilever.py runs/.../solid.h5 out.png
"""
import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("solid_h5", help="a solid_dem run's solid.h5 (its last frame is drawn)")
    ap.add_argument("png", help="the PNG to write")
    a = ap.parse_args()
    h5, png = a.solid_h5, a.png
    with h5py.File(h5, "r") as f:
        last = sorted(f["frames"].keys())[-1]
        g = f["frames"][last]
        pos = g["position"][()]
        s11 = g["sigma11"][()] / 1e6
        r = g["radius"][()]
        t = g.attrs["time"]
    fig, ax = plt.subplots(figsize=(16, 3.2))
    discs = PatchCollection([Circle((x, y), rr) for (x, y, _), rr in zip(pos, r)],
                            cmap="jet", linewidths=0)
    discs.set_array(s11)
    ax.add_collection(discs)
    ax.set_xlim(pos[:, 0].min() - 0.002, pos[:, 0].max() + 0.002)
    ax.set_ylim(pos[:, 1].min() - 0.002, pos[:, 1].max() + 0.002)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"DEM cantilever, sigma11 [MPa] at t = {t:.4g} s "
                 f"(min {s11.min():.1f}, max {s11.max():.1f})")
    fig.colorbar(discs, ax=ax, label="sigma11 [MPa]", fraction=0.03, pad=0.01)
    fig.tight_layout()
    fig.savefig(png, dpi=150)
    print(f"wrote {png}")


if __name__ == "__main__":
    main()
