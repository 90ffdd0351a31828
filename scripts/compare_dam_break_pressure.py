#!/usr/bin/python3
"""Wall pressure at sensor P1 of a dam break in the geometry of Zhou et al. (1999) / Buchner
(2002) (configs/dam_break_pressure.toml), ours beside the experiment: writes
RUN_DIR/dam_break_pressure.png (or --out DIR) and prints the peaks.

  build/fluid_sph/fluid_sph configs/dam_break_pressure.toml --out runs/dam_break_pressure
  /usr/bin/python3 scripts/compare_dam_break_pressure.py runs/dam_break_pressure [--out DIR]

Dimensionless as the reference file is: T = t sqrt(g/H), P = p / (rho0 g H), H = 0.6 m, g = 9.81,
rho0 = 1000. Reference: validation/reference/dam_break/trixi_buchner_2002_pressure_P1.csv (see
validation/reference/README.md). Two peaks are reported: the first impact (T < 4.5) and the
second, when the wave that ran up the wall falls back (4.5 <= T <= 6.5); each as max P and the T
at which it falls, of the raw probe and of its 5 ms running mean. A comparison, not a validation target: it exits 0 whatever the numbers.
Exit codes: 0 compared; 2 input error (no gauges.h5 or no pressure_P1 in it, no reference).
"""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REF = os.path.join(HERE, "..", "validation", "reference", "dam_break",
                   "trixi_buchner_2002_pressure_P1.csv")
H, G, RHO0 = 0.6, 9.81, 1000.0


def peak(T, P, lo, hi):
    import numpy as np
    m = (T >= lo) & (T <= hi) & np.isfinite(P)
    if not m.any():
        return float("nan"), float("nan")
    i = int(np.argmax(np.where(m, P, -np.inf)))
    return float(P[i]), float(T[i])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n\n".join(__doc__.split("\n\n")[1:]))
    ap.add_argument("run_dir")
    ap.add_argument("--out", help="output directory (default RUN_DIR)")
    a = ap.parse_args(argv)
    import numpy as np
    path = os.path.join(a.run_dir, "gauges.h5")
    try:
        import h5py
        with h5py.File(path, "r") as f:
            t = f["gauges/time"][:]
            p = f["gauges/pressure_P1"][:]
        ref = np.genfromtxt(REF, delimiter=",", names=True)
    except (OSError, KeyError, ValueError) as e:
        print(f"compare_dam_break_pressure: {e} ({path}, {REF})", file=sys.stderr)
        return 2
    T, P = t * np.sqrt(G / H), p / (RHO0 * G * H)
    Te, Pe = ref["time"], ref["P1"]
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(9, 4.5))
    ax.plot(Te, Pe, "o", ms=3, color="k", label="experiment P1 (Buchner 2002, digitised)")
    ax.plot(T, P, "-", lw=1, color="C0", label="fluid_sph P1 (Shepard probe on the wall)")
    ax.set_xlim(1.5, max(7.5, float(np.nanmax(T)) if T.size else 7.5))
    ax.set_ylim(-0.2, max(1.5, min(4.0, 1.1 * float(np.nanmax(P)) if np.isfinite(P).any() else 1)))
    ax.set_xlabel("t (g/H)^0.5")
    ax.set_ylabel("p / (rho g H)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    out = a.out or a.run_dir
    os.makedirs(out, exist_ok=True)
    png = os.path.join(out, "dam_break_pressure.png")
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    for label, lo, hi in (("first impact", 0.0, 4.5), ("second peak", 4.5, 6.5)):
        po, to = peak(T, P, lo, hi)
        pe, te = peak(Te, Pe, lo, hi)
        print(f"{label:12s}: ours P = {po:.3f} at T = {to:.3f} ({po * RHO0 * G * H:.0f} Pa at "
              f"t = {to / np.sqrt(G / H):.4f} s); experiment P = {pe:.3f} at T = {te:.3f} "
              f"({pe * RHO0 * G * H:.0f} Pa at t = {te / np.sqrt(G / H):.4f} s)")
    # The same peaks of a 5 ms running mean of ours (the raw probe carries the weakly
    # compressible fluid's acoustic spikes, period ~ a few dt; a sensor averages over its face).
    n = max(1, int(round(0.005 / np.median(np.diff(t))))) if t.size > 1 else 1
    Ps = np.convolve(np.nan_to_num(P), np.ones(n) / n, mode="same")
    for label, lo, hi in (("first impact", 0.0, 4.5), ("second peak", 4.5, 6.5)):
        po, to = peak(T, Ps, lo, hi)
        print(f"{label:12s}: ours, 5 ms running mean: P = {po:.3f} at T = {to:.3f}")
    # First arrival: the first T where P exceeds 0.1.
    def arrival(T, P):
        idx = np.nonzero(np.nan_to_num(P) > 0.1)[0]
        return float(T[idx[0]]) if idx.size else float("nan")
    print(f"arrival (P > 0.1): ours T = {arrival(T, P):.3f}, experiment T = {arrival(Te, Pe):.3f}")
    print(png)
    return 0


if __name__ == "__main__":
    sys.exit(main())
