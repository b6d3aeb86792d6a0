#!/usr/bin/env python3
"""The pressure along a plate run's bottom row against the linear theory's.

    scripts/plate_profile.py OUT_DIR ANGLE_DEG CONTACT_S [T_FROM_S T_TO_S]

OUT_DIR is a `harness plate ... --output-interval 0.001` output folder (its
`particles.pvd` and `vtk/`); CONTACT_S the reference's contact time, which
`harness plate` prints on its `ref. Cp` line. For every snapshot between
T_FROM_S and T_TO_S (default: all after the contact) it prints the wetted
length (the farthest bottom particle from the lower edge with Cp > 0.05)
beside Wagner's b = 4 U t / (3 tan alpha) of the half-space, and Cp every
3 mm from the lower edge as MPS / half-space outer solution
(p = (rho U bdot / 2) sqrt(x / (b - x)); `harness::analysis::wagner_plate`).
The tank's walls raise the outer pressure near full wetting; this profile
leaves them out. Standard library only.
"""
import math
import os
import re
import sys

RHO, U = 1000.0, 0.786
RIGID = 3  # `kind` of a body particle in the VTK files


def arrays(path):
    text = open(path).read()
    out = {}
    pat = r'<DataArray type="\w+" Name="(\w+)"(?: NumberOfComponents="(\d)")? format="ascii">(.*?)</DataArray>'
    for name, comps, body in re.findall(pat, text, re.S):
        vals = [float(v) for v in body.split()]
        n = int(comps) if comps else 1
        out[name] = [vals[i * n:(i + 1) * n] for i in range(len(vals) // n)] if n > 1 else vals
    return out


def main(argv):
    if len(argv) not in (4, 6):
        sys.exit(__doc__)
    out_dir, alpha, contact = argv[1], math.radians(float(argv[2])), float(argv[3])
    t_from, t_to = (float(argv[4]), float(argv[5])) if len(argv) == 6 else (contact, math.inf)
    pvd = os.path.join(out_dir, "particles.pvd")
    try:
        sets = re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', open(pvd).read())
    except OSError as e:
        sys.exit(f"{pvd}: {e}")
    bdot = 4.0 * U / (3.0 * math.tan(alpha))
    q = 0.5 * RHO * U * U
    ca, sa = math.cos(alpha), math.sin(alpha)
    for t, name in sets:
        t = float(t)
        if not (t_from <= t <= t_to) or t <= contact:
            continue
        d = arrays(os.path.join(out_dir, name))
        plate = [i for i, k in enumerate(d["kind"]) if int(k) == RIGID]
        # The plate is turned clockwise by alpha: (sa, ca) is its bottom's
        # inward normal, (-ca, sa) runs from the lower edge up the plate.
        normal = {i: d["position"][i][0] * sa + d["position"][i][1] * ca for i in plate}
        low = min(normal.values())
        bottom = [i for i in plate if normal[i] < low + 0.5e-3]
        along = {i: -d["position"][i][0] * ca + d["position"][i][1] * sa for i in bottom}
        s0 = min(along.values())
        row = sorted((along[i] - s0, d["pressure"][i] / q) for i in bottom)
        b = bdot * (t - contact)
        wet = max([s for s, cp in row if cp > 0.05] or [0.0])
        print(f"t = {t * 1e3:.2f} ms: wetted {wet * 1e3:.1f} mm, Wagner's half-space b {b * 1e3:.1f} mm")
        cells = []
        for s, cp in row[::3]:
            ref = (RHO * U * bdot / 2.0) * math.sqrt(s / (b - s)) / q if 0.0 < s < b else 0.0
            cells.append(f"{s * 1e3:.0f}:{cp:.0f}/{ref:.0f}")
        print("  mm:MPS/outer  " + " ".join(cells))


if __name__ == "__main__":
    main(sys.argv)
