#!/usr/bin/env python3
"""The wedge's load along its faces from a run's VTK snapshots, two ways.

    python3 scripts/wedge_traction.py OUT DEADRISE_DEG L0_M [CONTACT_S]

OUT is a `harness wedge` output folder (snapshots every 0.2 ms or so:
`--output-interval 0.0002`). For each snapshot with Wagner's wetted
half-width between 0.4 and 0.8 of the half-width, every wedge particle's
traction: the vertical pair force of the water on it, `-l0^2 (2/n0)
sum_j (P_i + P_j) (y_j - y_i) w / r^2` over its non-wedge neighbours
(eq. (4), pairwise form, re = 2.1 l0; n0 of the square lattice), the
part of the wedge's pressure force that acts there. Binned in x/(V t)
(0.25 wide) and summed over the wedge's layers, it gives the vertical
load per horizontal length (Cp); beside it, the mean pressure of the face's
outer-layer particles in the same bins (what the harness's distribution
averages). Pure Python: a minute a run.
"""
import collections, glob, math, re, sys


def read_vtu(path):
    text = open(path).read()
    out = {}
    pat = r'<DataArray type="(\w+)" Name="(\w+)"(?: NumberOfComponents="(\d)")?[^>]*>(.*?)</DataArray>'
    for m in re.finditer(pat, text, re.S):
        _, name, nc, body = m.groups()
        vals = [float(v) for v in body.split()]
        nc = int(nc) if nc else 1
        out[name] = [vals[i:i + nc] for i in range(0, len(vals), nc)] if nc > 1 else vals
    return out


def main():
    out, beta, l0 = sys.argv[1], math.radians(float(sys.argv[2])), float(sys.argv[3])
    contact = float(sys.argv[4]) if len(sys.argv) > 4 else 0.0005
    v, half_width, rho = 1.0, 0.04, 1000.0
    re_ = 2.1 * l0
    w = lambda r: re_ / r - 1.0 if r < re_ else 0.0
    n0 = sum(w(l0 * math.hypot(a, b)) for a in range(-3, 4) for b in range(-3, 4) if (a, b) != (0, 0))
    trac, press = collections.defaultdict(float), collections.defaultdict(list)
    used, y0 = 0, None
    for f in sorted(glob.glob(f"{out}/vtk/*.vtu")):
        d = read_vtu(f)
        pos, p, kind = d["position"], d["pressure"], d["kind"]
        body = [i for i in range(len(kind)) if kind[i] == 3]
        keel = min(pos[i][1] for i in body)
        xc = sum(pos[i][0] for i in body) / len(body)
        y0 = keel if y0 is None else y0
        t = (y0 - keel) / v - contact
        cw = math.pi * v * t / (2 * math.tan(beta)) if t > 0 else 0.0
        if not (0.4 * half_width <= cw <= 0.8 * half_width):
            continue
        cells = collections.defaultdict(list)
        for i in range(len(kind)):
            if kind[i] != 3:
                cells[(int(pos[i][0] // re_), int(pos[i][1] // re_))].append(i)
        for k in body:
            xk, yk = pos[k][0], pos[k][1]
            cx, cy = int(xk // re_), int(yk // re_)
            s = 0.0
            for a in (-1, 0, 1):
                for b in (-1, 0, 1):
                    for j in cells.get((cx + a, cy + b), ()):
                        dx, dy = pos[j][0] - xk, pos[j][1] - yk
                        r = math.hypot(dx, dy)
                        if r < re_:
                            s += (p[k] + p[j]) * dy * w(r) / (r * r)
            fy = -l0 * l0 * 2.0 / n0 * s
            xr = abs(xk - xc)
            b = int(xr / (v * t) / 0.25)
            trac[b] += fy / (0.25 * v * t)
            if (yk - (keel + xr * math.tan(beta))) * math.cos(beta) < 0.5 * l0:
                press[b].append(p[k])
        used += 1
    q = 0.5 * rho * v * v
    print(f"{out}: {used} snapshots")
    print("x/(V t)  traction Cp  outer-layer pressure Cp")
    for b in sorted(trac):
        pc = sum(press[b]) / len(press[b]) / q if press[b] else 0.0
        print(f"{(b + 0.5) * 0.25:7.2f}  {trac[b] / used / 2 / q:11.2f}  {pc:11.2f}")


if __name__ == "__main__":
    main()
