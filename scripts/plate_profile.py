#!/usr/bin/env python3
"""The pressure along a plate run's bottom row against the linear theory's.

    scripts/plate_profile.py OUT_DIR [T_FROM_S T_TO_S]

OUT_DIR is a `harness plate ... --output-interval 0.001` output folder: its
`summary.json` gives the angle, U, 0.5 rho U^2 and the reference's contact
time, its `particles.pvd` and `vtk/` the snapshots. For every snapshot
between T_FROM_S and T_TO_S (default: all after the contact) it prints the
wetted length (the farthest bottom particle from the lower edge with
Cp > 0.05) beside Wagner's b = 4 U t / (3 tan alpha) of the half-space, and
Cp every 3 mm from the lower edge as MPS / half-space outer solution
(p = (rho U bdot / 2) sqrt(x / (b - x)); `harness::analysis::wagner_plate`).
The tank's walls raise the outer pressure near full wetting; this profile
leaves them out. Standard library only.
"""
import json
import math
import os
import re
import sys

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
    if len(argv) not in (2, 4):
        sys.exit(__doc__)
    out_dir = argv[1]
    summary = os.path.join(out_dir, "summary.json")
    try:
        run = json.load(open(summary))
        alpha = math.radians(run["angle_deg"])
        u, q = run["velocity_m_s"], run["dynamic_pressure_pa"]
        contact = run["reference"]["contact_time_s"]
    except (OSError, ValueError, KeyError, TypeError) as e:
        sys.exit(f"{summary}: not a plate run's summary with its reference ({e})")
    rho = q / (0.5 * u * u)
    t_from, t_to = (float(argv[2]), float(argv[3])) if len(argv) == 4 else (contact, math.inf)
    pvd = os.path.join(out_dir, "particles.pvd")
    try:
        sets = re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', open(pvd).read())
    except OSError as e:
        sys.exit(f"{pvd}: {e}")
    bdot = 4.0 * u / (3.0 * math.tan(alpha))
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
            ref = (rho * u * bdot / 2.0) * math.sqrt(s / (b - s)) / q if 0.0 < s < b else 0.0
            cells.append(f"{s * 1e3:.0f}:{cp:.0f}/{ref:.0f}")
        print("  mm:MPS/outer  " + " ".join(cells))


if __name__ == "__main__":
    main(sys.argv)
