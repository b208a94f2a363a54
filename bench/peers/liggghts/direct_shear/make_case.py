#!/usr/bin/env python3
"""A LIGGGHTS 3.8 direct shear test of a sample prepared by polyshear.

Reads the prepared sample that `polyshear ... --set output.sample_csv=true`
writes (prepared.csv: the spheres after placement, growth and settling) and
writes a LIGGGHTS case that loads and shears that same sample the way
polyshear does (docs/scene-format.md, "Stages"):

- the box as triangle meshes: the lower half (floor and four sides, the x = L
  side reaching d_max above the plane), the upper half (four sides, the x = 0
  side reaching d_max below it) and the plate over L x W; polyshear's walls
  are solids, so the lower x = 0 side has a top and the upper x = L side an
  underside at the plane, here strips past the whole shear;
- Hooke contacts of constant kn, ks = kn / kn_ks and friction (LIGGGHTS
  `hooke/stiffness` with tangential history), no tangential dashpot, and a
  normal dashpot c = 2 zeta sqrt(m_eff kn) with zeta from the restitution of
  each stage, as polydem's. LIGGGHTS multiplies its damping coefficient by
  m_eff, so c / m_eff = 2 zeta sqrt(kn / m_eff) is set per pair of atom types,
  the spheres binned into `--size-classes` classes of mass (the class's
  geometric mean mass: within a class c is off by at most the square root
  of its mass ratio over two);
- frictionless box and plate (atom type of the meshes, friction 0 against it);
- stage 3, load: the plate driven by v = G (sigma - sigma_target),
  G = alpha L W / (k dt n) as polyshear's servo (k = the plate stiffness that
  polyshear measured at the end of loading, n = 10; at most 2e-4 d50 per step), and the lower half by
  v = -G/2 F_x / (L W) (at most half the shear rate), which zeroes the
  horizontal force on the upper half, both for `--load-steps` steps (polyshear's
  count, at least 60,000: LIGGGHTS has no local damping, and loading then takes
  about 40,000 steps at 100 kPa), restitution of the loading stage;
- stage 4, shear: the lower half at the shear rate along +x, the upper half
  held, the same plate servo, restitution of the shear stage.

Every `--every` steps the means since the last row of the horizontal force
on the upper half and of the plate force go to shear_<s>kpa.txt.

    make_case.py RUN_DIR OUT_DIR --stress 50 [--stress 100 ...]

RUN_DIR is the polyshear run directory (prepared.csv, summary.json: the box,
material, dt, shear rate, plate stiffness and load steps of its run are
taken from there unless given). Then `cd OUT_DIR && liggghts -in in.shear_50kpa`.
"""
import argparse
import csv
import json
import math
import os
import sys


def fail(msg):
    print(f"make_case.py: {msg}", file=sys.stderr)
    sys.exit(2)


def zeta(e):
    """Viscous damping ratio of restitution e (linear spring-dashpot)."""
    if e <= 0 or e > 1:
        fail(f"restitution {e}: expected 0 < e <= 1")
    if e == 1:
        return 0.0
    l = math.log(e)
    return -l / math.sqrt(math.pi ** 2 + l * l)


def rect(p0, p1, p2, p3):
    """Two triangles of the rectangle p0 p1 p2 p3 (in order round it)."""
    return [(p0, p1, p2), (p0, p2, p3)]


def write_stl(path, name, tris):
    with open(path + ".tmp", "w") as f:
        f.write(f"solid {name}\n")
        for a, b, c in tris:
            u = [b[i] - a[i] for i in range(3)]
            v = [c[i] - a[i] for i in range(3)]
            n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
            ln = math.sqrt(sum(x * x for x in n)) or 1.0
            f.write("  facet normal %.9g %.9g %.9g\n    outer loop\n" % tuple(x / ln for x in n))
            for p in (a, b, c):
                f.write("      vertex %.12g %.12g %.12g\n" % tuple(p))
            f.write("    endloop\n  endfacet\n")
        f.write(f"endsolid {name}\n")
    os.replace(path + ".tmp", path)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("out_dir")
    ap.add_argument("--stress", type=float, action="append", required=True, help="normal stress [kPa]")
    ap.add_argument("--summary", help="summary.json of the polyshear run (default: RUN_DIR/summary.json)")
    ap.add_argument("--size-classes", type=int, default=12)
    ap.add_argument("--load-steps", type=int, default=0,
                    help="0: polyshear's loading steps for that stress, at least 60,000 (LIGGGHTS has no local damping)")
    ap.add_argument("--shear", type=float, default=0.03, help="shear displacement [m]")
    ap.add_argument("--every", type=int, default=500)
    ap.add_argument("--alpha", type=float, default=0.3)
    ap.add_argument("--load-restitution", type=float, default=0.5)
    ap.add_argument("--shear-restitution", type=float, default=0.3)
    args = ap.parse_args()

    csv_path = os.path.join(args.run_dir, "prepared.csv")
    sum_path = args.summary or os.path.join(args.run_dir, "summary.json")
    if not os.path.isfile(csv_path):
        fail(f"{csv_path}: no such file (run polyshear with --set output.sample_csv=true)")
    if not os.path.isfile(sum_path):
        fail(f"{sum_path}: no such file (the polyshear run has not finished)")
    with open(sum_path) as f:
        summary = json.load(f)
    box, mat, sample = summary["box"], summary["material"], summary["sample"]
    L, W, hl = box["length"], box["width"], box["lower_height"]
    if box["gap"] != 0 or box["wall_friction"] != 0 or box["plate_friction"] != 0:
        fail(f"{sum_path}: box: this case is for a frictionless box without a gap")
    kn, ks, mu, rho = mat["kn"], mat["kn"] / mat["kn_ks"], mat["friction"], mat["density"]
    dt, dmax = sample["dt_s"], sample["d_max_m"]
    tests = {round(t["normal_stress_kpa"], 9): t for t in summary["tests"]}

    bodies = []
    with open(csv_path) as f:
        for row in csv.DictReader(f):
            if row["shape"] != "sphere":
                fail(f"{csv_path}: body {row['body']} is a {row['shape']}: this case takes spheres")
            r, m = float(row["radius_m"]), float(row["mass_kg"])
            bodies.append((float(row["x_m"]), float(row["y_m"]), float(row["z_m"]), r, m))
    if not bodies:
        fail(f"{csv_path}: no bodies")
    for x, y, z, r, m in bodies:
        if abs(m / (4 / 3 * math.pi * r ** 3) - rho) > 1e-6 * rho:
            fail(f"{csv_path}: a sphere's mass does not match the density {rho}")
    top = max(z + r for x, y, z, r, m in bodies)
    d50 = sample["d50_m"]

    # Size classes by mass (log spaced), each class's representative mass the geometric mean of its ends.
    ms = [b[4] for b in bodies]
    lo, hi = math.log(min(ms)), math.log(max(ms)) + 1e-12
    nc = max(1, args.size_classes)
    width = (hi - lo) / nc or 1.0
    cls = [min(nc - 1, int((math.log(m) - lo) / width)) for m in ms]
    rep = [math.exp(lo + (k + 0.5) * width) for k in range(nc)]
    wall_type = nc + 1

    os.makedirs(args.out_dir, exist_ok=True)
    xlo, xhi = -(args.shear + 2 * dmax) - 0.01, L + 2 * (args.shear + 2 * dmax) + 0.01
    ylo, yhi = -0.1 * W, 1.1 * W
    zlo, zhi = -0.05, max(top + 2 * dmax, 2.2 * hl)
    data = os.path.join(args.out_dir, "sample.data")
    with open(data + ".tmp", "w") as f:
        f.write(f"LIGGGHTS data: {len(bodies)} spheres prepared by polyshear ({csv_path})\n\n")
        f.write(f"{len(bodies)} atoms\n{wall_type} atom types\n\n")
        f.write(f"{xlo} {xhi} xlo xhi\n{ylo} {yhi} ylo yhi\n{zlo} {zhi} zlo zhi\n\nAtoms\n\n")
        for i, (x, y, z, r, m) in enumerate(bodies):
            f.write(f"{i + 1} {cls[i] + 1} {2 * r:.17g} {rho:.17g} {x:.17g} {y:.17g} {z:.17g}\n")
    os.replace(data + ".tmp", data)

    ext = dmax  # the x-side extensions past the plane (polyshear: the largest particle size)
    # polyshear's walls are solids (boxes behind each face), so the x sides have
    # a top or bottom face at the plane: the lower x = 0 side's top, on which
    # grains of the upper half rest where the halves no longer overlap, and the
    # upper x = L side's underside, under which the lower half's grains stay.
    # Meshes are thin: these two faces are strips of depth `lid` (past the
    # whole shear), so that no grain can leave through the offset halves.
    lid = args.shear + 2 * dmax
    ztop = zhi - 1e-3
    # Lower half: floor, sides to the plane (x = L: d_max above it), the x = 0 side's top.
    lower = rect((0, 0, 0), (L, 0, 0), (L, W, 0), (0, W, 0))
    lower += rect((0, 0, 0), (0, W, 0), (0, W, hl), (0, 0, hl))                    # x = 0
    lower += rect((-lid, 0, hl), (0, 0, hl), (0, W, hl), (-lid, W, hl))            # its top
    lower += rect((L, 0, 0), (L, W, 0), (L, W, hl + ext), (L, 0, hl + ext))        # x = L, up past the plane
    lower += rect((0, 0, 0), (L, 0, 0), (L, 0, hl), (0, 0, hl))                    # y = 0
    lower += rect((0, W, 0), (L, W, 0), (L, W, hl), (0, W, hl))                    # y = W
    upper = rect((0, 0, hl - ext), (0, W, hl - ext), (0, W, ztop), (0, 0, ztop))   # x = 0, down past the plane
    upper += rect((L, 0, hl), (L, W, hl), (L, W, ztop), (L, 0, ztop))              # x = L
    upper += rect((L, 0, hl), (L + lid, 0, hl), (L + lid, W, hl), (L, W, hl))      # its underside
    upper += rect((0, 0, hl), (L, 0, hl), (L, 0, ztop), (0, 0, ztop))              # y = 0
    upper += rect((0, W, hl), (L, W, hl), (L, W, ztop), (0, W, ztop))              # y = W
    z_plate = top + 1e-3 * d50
    plate = rect((0, 0, z_plate), (L, 0, z_plate), (L, W, z_plate), (0, W, z_plate))
    write_stl(os.path.join(args.out_dir, "lower.stl"), "lower", lower)
    write_stl(os.path.join(args.out_dir, "upper.stl"), "upper", upper)
    write_stl(os.path.join(args.out_dir, "plate.stl"), "plate", plate)

    def gamma_matrix(e):
        z = zeta(e)
        vals = []
        for i in range(wall_type):
            for j in range(wall_type):
                if i == nc and j == nc:
                    vals.append(0.0)
                    continue
                mi = rep[i] if i < nc else math.inf
                mj = rep[j] if j < nc else math.inf
                meff = 1 / (1 / mi + 1 / mj)
                vals.append(2 * z * math.sqrt(kn / meff))
        return " ".join("%.9g" % v for v in vals)

    def const_matrix(v, wall_v):
        return " ".join("%.9g" % (wall_v if (i == nc or j == nc) else v) for i in range(wall_type) for j in range(wall_type))

    A = L * W
    for s in args.stress:
        t = tests.get(round(s, 9))
        if t is None:
            fail(f"{sum_path}: no test at {s} kPa (the polyshear run has {sorted(tests)})")
        v_shear = t["shear_rate_m_per_s"]
        k_plate = t["loading"]["plate_stiffness_n_per_m"]
        load_steps = args.load_steps or max(60000, int(t["loading_steps"]))
        shear_steps = int(math.ceil(args.shear / (v_shear * dt)))
        G = args.alpha * A / (k_plate * dt * 10)
        tag = f"{s:g}kpa"
        script = f"""# LIGGGHTS 3.8: direct shear of the polyshear sample {csv_path} at {s:g} kPa (make_case.py)
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
read_data sample.data
neighbor {0.1 * d50:.6g} bin
neigh_modify delay 0
timestep {dt:.17g}

fix m1 all property/global kn peratomtypepair {wall_type} {const_matrix(kn, kn)}
fix m2 all property/global kt peratomtypepair {wall_type} {const_matrix(ks, ks)}
fix m5 all property/global coefficientFriction peratomtypepair {wall_type} {const_matrix(mu, 0.0)}
fix m3 all property/global gamman peratomtypepair {wall_type} {gamma_matrix(args.load_restitution)}
fix m4 all property/global gammat peratomtypepair {wall_type} {const_matrix(0.0, 0.0)}
pair_style gran model hooke/stiffness tangential history tangential_damping off
pair_coeff * *
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0

fix lower all mesh/surface/stress file lower.stl type {wall_type}
fix upper all mesh/surface/stress file upper.stl type {wall_type}
fix plate all mesh/surface/stress file plate.stl type {wall_type}
fix walls all wall/gran model hooke/stiffness tangential history mesh n_meshes 3 meshes lower upper plate tangential_damping off

# Servos (polyshear's, docs/scene-format.md "Stages"): plate v = G (sigma - target), at most the shear rate;
# lower half v = -G/2 F_x / (L W), at most half the shear rate, while loading; the shear rate after.
variable A equal {A:.17g}
variable target equal {s * 1e3:.17g}
variable G equal {G:.17g}
variable vmax equal {v_shear:.17g}
variable vplate equal {2e-4 * d50 / dt:.17g}
variable shearing equal 0
variable zero equal 0
variable vz0 equal v_G*(f_plate[3]/v_A-v_target)
variable vz equal 0.5*(abs(v_vz0+v_vplate)-abs(v_vz0-v_vplate))
variable vx0 equal -0.5*v_G*(f_upper[1]+f_plate[1])/v_A
variable step equal step
variable vxc equal 0.5*(abs(v_vx0+0.5*v_vmax)-abs(v_vx0-0.5*v_vmax))
variable vx equal (1-v_shearing)*v_vxc+v_shearing*v_vmax
fix mplate all move/mesh mesh plate linear/variable v_zero v_zero v_vz
fix mlower all move/mesh mesh lower linear/variable v_vx v_zero v_zero

fix integr all nve/sphere
compute rad all property/atom radius
variable ttop atom z+c_rad
compute top all reduce max v_ttop
compute ke all ke
variable fx equal f_upper[1]+f_plate[1]
variable fz equal f_plate[3]
variable fwall equal f_upper[3]
fix avg all ave/time 1 {args.every} {args.every} v_fx v_fz v_fwall
thermo_style custom step c_top f_avg[1] f_avg[2] v_vz v_vx cpu
thermo {args.every * 20}
thermo_modify lost error norm no

# Stage 3: load.
run {load_steps}
variable sig_load equal f_avg[2]/v_A
print "loaded: plate stress ${{sig_load}} Pa (target {s * 1e3:g}), top of the highest grain $(c_top) m"

# Stage 4: shear, with the shear stage's restitution.
unfix m3
fix m3 all property/global gamman peratomtypepair {wall_type} {gamma_matrix(args.shear_restitution)}
variable shearing equal 1
variable d equal (step-{load_steps})*{dt:.17g}*v_vmax
variable pfx equal f_avg[1]
variable pfz equal f_avg[2]
variable pfw equal f_avg[3]
variable ptop equal c_top
variable pke equal c_ke
fix out all print {args.every} "${{step}} ${{d}} ${{pfx}} ${{pfz}} ${{pfw}} ${{ptop}} ${{pke}}" file shear_{tag}.txt screen no title "step shear_displacement_m upper_half_fx_n plate_fz_n upper_walls_fz_n highest_grain_top_m kinetic_j"
run {shear_steps}
"""
        path = os.path.join(args.out_dir, f"in.shear_{tag}")
        with open(path + ".tmp", "w") as f:
            f.write(script)
        os.replace(path + ".tmp", path)
        print(f"{path}: {len(bodies)} spheres, {load_steps} load steps, {shear_steps} shear steps at dt {dt:.4g} s, "
              f"shear rate {v_shear:.4g} m/s, servo G {G:.4g} m/s/Pa")


if __name__ == "__main__":
    main()
