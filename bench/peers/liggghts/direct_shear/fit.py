#!/usr/bin/env python3
"""Peak, residual and Mohr-Coulomb fit of LIGGGHTS direct shear runs
(make_case.py), by polyshear's definitions (docs/scene-format.md, Outputs):

- shear stress = horizontal force on the upper half / L W, normal stress =
  plate force / L W (nominal area), both means over each output row;
- peak = the largest mean shear stress over a moving window of `--window` of
  shear displacement, with the plate stress over the same window;
- residual = the means over the last `--residual` of the displacement;
- the fit: least squares of peak shear stress against the plate stress at peak.

    fit.py CASE_DIR [--solid-volume V] [--json out.json]

Prints one row per stress and the fit; with --json writes them too.
"""
import argparse
import glob
import json
import math
import os
import re
import sys


def read_rows(path):
    rows = []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts or not re.match(r"^-?[0-9]", parts[0]):
                continue
            rows.append([float(x) for x in parts])
    return rows


def window_peak(d, tau, sigma, window, residual_fraction):
    n = len(d)
    eps, end = 1e-9 * window, d[-1]
    best, first, last = -math.inf, 0, n
    j = 0
    for i in range(n):
        if d[i] + window > end + eps:
            break
        j = max(j, i + 1)
        while j < n and d[j] <= d[i] + window + eps:
            j += 1
        m = sum(tau[i:j]) / (j - i)
        if m > best:
            best, first, last = m, i, j
    mean = lambda x, a, b: sum(x[a:b]) / (b - a)
    frm = d[0] + (1 - residual_fraction) * (end - d[0])
    r0 = n - 1
    while r0 > 0 and d[r0 - 1] >= frm - eps:
        r0 -= 1
    return {
        "peak_shear_stress_kpa": mean(tau, first, last),
        "peak_shear_displacement_m": mean(d, first, last),
        "normal_stress_at_peak_kpa": mean(sigma, first, last),
        "residual_shear_stress_kpa": mean(tau, r0, n),
        "residual_normal_stress_kpa": mean(sigma, r0, n),
    }


def line_fit(x, y):
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    sxx = sum((a - mx) ** 2 for a in x)
    sxy = sum((a - mx) * (b - my) for a, b in zip(x, y))
    syy = sum((b - my) ** 2 for b in y)
    slope = sxy / sxx
    c = my - slope * mx
    r2 = sxy * sxy / (sxx * syy) if syy > 0 else 1.0
    return math.degrees(math.atan(slope)), c, r2


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case_dir")
    ap.add_argument("--length", type=float, default=0.3)
    ap.add_argument("--width", type=float, default=0.3)
    ap.add_argument("--window", type=float, default=5e-4)
    ap.add_argument("--residual", type=float, default=0.1)
    ap.add_argument("--solid-volume", type=float, default=0, help="[m^3]: also the void ratio after loading")
    ap.add_argument("--json")
    args = ap.parse_args()
    area = args.length * args.width
    tests = []
    for path in sorted(glob.glob(os.path.join(args.case_dir, "shear_*kpa.txt")),
                       key=lambda p: float(re.search(r"shear_([0-9.]+)kpa", p).group(1))):
        s = float(re.search(r"shear_([0-9.]+)kpa", path).group(1))
        rows = read_rows(path)
        if len(rows) < 2:
            print(f"fit.py: {path}: fewer than two rows", file=sys.stderr)
            sys.exit(2)
        d = [r[1] for r in rows]
        tau = [r[2] / area / 1e3 for r in rows]
        sigma = [r[3] / area / 1e3 for r in rows]
        t = {"normal_stress_kpa": s, "rows": len(rows), "shear_displacement_m": d[-1]}
        t.update(window_peak(d, tau, sigma, args.window, args.residual))
        h0 = rows[0][5]
        t["height_at_start_m"] = h0
        t["max_contraction_m"] = max(0.0, h0 - min(r[5] for r in rows))
        t["max_dilation_m"] = max(0.0, max(r[5] for r in rows) - h0)
        if args.solid_volume > 0:
            t["void_ratio_at_start"] = area * h0 / args.solid_volume - 1
        tests.append(t)
    if not tests:
        print(f"fit.py: {args.case_dir}: no shear_<s>kpa.txt", file=sys.stderr)
        sys.exit(2)
    out = {"tests": tests}
    print("sigma  tau_peak at d    sigma_peak  tau_res  e_start  contraction/dilation [mm]")
    for t in tests:
        print("%5g  %7.1f at %4.1f  %9.1f  %7.1f  %s  %.2f / %.2f" % (
            t["normal_stress_kpa"], t["peak_shear_stress_kpa"], 1e3 * t["peak_shear_displacement_m"],
            t["normal_stress_at_peak_kpa"], t["residual_shear_stress_kpa"],
            "%.3f" % t["void_ratio_at_start"] if "void_ratio_at_start" in t else "-",
            1e3 * t["max_contraction_m"], 1e3 * t["max_dilation_m"]))
    if len(tests) >= 2:
        phi, c, r2 = line_fit([t["normal_stress_at_peak_kpa"] for t in tests], [t["peak_shear_stress_kpa"] for t in tests])
        phr, cr, r2r = line_fit([t["residual_normal_stress_kpa"] for t in tests], [t["residual_shear_stress_kpa"] for t in tests])
        out["mohr_coulomb"] = {"friction_angle_deg": phi, "cohesion_kpa": c, "r2": r2}
        out["residual"] = {"friction_angle_deg": phr, "cohesion_kpa": cr, "r2": r2r}
        print(f"peak: phi {phi:.1f} deg, c {c:.1f} kPa, r2 {r2:.3f}; residual: phi {phr:.1f} deg, c {cr:.1f} kPa")
    if args.json:
        with open(args.json + ".tmp", "w") as f:
            json.dump(out, f, indent=1)
        os.replace(args.json + ".tmp", args.json)


if __name__ == "__main__":
    main()
