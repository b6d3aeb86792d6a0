//! The one-sided plate in the case's finite tank: the linear problem solved on a grid, and its pressure along the plate.

use super::*;

/// The linear problem in a rectangular tank: `width` x `depth` (m) of
/// water, a plate whose horizontal span is `[edge - length, edge]` (m from
/// the left wall), the lower edge at `edge` (the contact point runs left).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankGeometry {
    /// Inner width of the tank (m).
    pub width: f64,
    /// Water depth (m).
    pub depth: f64,
    /// Horizontal position of the plate's lower edge from the left wall (m).
    pub edge: f64,
    /// Horizontal length of the plate (m): `3L cos(alpha)`.
    pub length: f64,
}

/// The tank solution for every wetted length on a grid of cells of `h`.
#[derive(Debug, Clone, PartialEq)]
pub struct TankSolution {
    /// The problem.
    pub geometry: TankGeometry,
    /// Cell size (m).
    pub h: f64,
    /// Plate cells (the lower edge and the plate's length rounded to whole
    /// cells).
    pub cells: usize,
    /// `tau_k = U t_k / tan(alpha)` (m): the scaled time at which the
    /// contact point passes the centre of plate cell `k` (counted from the
    /// lower edge), for `k = 0 .. cells`; `tau_0 = 0`.
    pub tau: Vec<f64>,
    /// Lower Cholesky factor of the plate cells' operator, row-major.
    l: Vec<f64>,
    /// `L^-1 1`: the unit potential of `k` wetted cells is
    /// `L_k^-T y[..k]`, and its integral `h sum_{j<k} y_j^2`.
    y: Vec<f64>,
}

/// Errors of the tank solution (a grid or geometry that does not make a
/// well-posed problem).
#[derive(Debug, Clone, PartialEq)]
pub struct TankError(pub String);

impl std::fmt::Display for TankError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl TankSolution {
    /// Solves the problem on cells of about `h_target` (m): the tank width is
    /// cut into a whole number of cells.
    pub fn solve(g: TankGeometry, h_target: f64) -> Result<TankSolution, TankError> {
        if !(g.width > 0.0 && g.depth > 0.0 && g.length > 0.0 && h_target > 0.0) {
            return Err(TankError(format!("tank reference: bad geometry {g:?}")));
        }
        let n = (g.width / h_target).round().max(2.0) as usize;
        let h = g.width / n as f64;
        let i_edge = (g.edge / h).round() as i64;
        let m = (g.length / h).round() as i64;
        let i_upper = i_edge - m;
        if m < 2 || i_upper < 0 || i_edge > n as i64 || i_edge as usize == n && i_upper == 0 {
            return Err(TankError(format!(
                "tank reference: the plate [{:.4}, {:.4}] m does not lie in the tank of width {:.4} m (or covers all of it)",
                g.edge - g.length,
                g.edge,
                g.width
            )));
        }
        let m = m as usize;
        // Plate cell k (from the lower edge) is tank cell i_edge - 1 - k.
        let rows = m;
        let cell = |k: usize| (i_edge - 1 - k as i64) as usize;
        // The operator T = Q diag(lambda) Q^T of the top cells (Q the
        // orthonormal DCT-II, lambda_n = k_n tanh(k_n D), k_n^2 the
        // eigenvalues of the cells' Neumann second difference): T_ij =
        // G(i - j) + G(i + j + 1), G(s) = sum_n c_n lambda_n cos(n pi s/N)/(2N).
        let cos_tab: Vec<f64> = (0..2 * n)
            .map(|j| (PI * j as f64 / n as f64).cos())
            .collect();
        let coef: Vec<f64> = (0..n)
            .map(|k| {
                let kn = 2.0 / h * (k as f64 * PI / (2.0 * n as f64)).sin();
                let lam = kn * (kn * g.depth).tanh();
                let c = if k == 0 { 1.0 } else { 2.0 };
                c * lam / (2.0 * n as f64)
            })
            .collect();
        let mut gcache = std::collections::BTreeMap::new();
        let mut gval = |s: usize| -> f64 {
            *gcache.entry(s).or_insert_with(|| {
                let mut acc = 0.0;
                for (k, c) in coef.iter().enumerate() {
                    acc += c * cos_tab[(k * s) % (2 * n)];
                }
                acc
            })
        };
        let mut t = vec![0.0f64; rows * rows];
        for a in 0..rows {
            for b in 0..=a {
                let (i, j) = (cell(a), cell(b));
                let v = gval(i.abs_diff(j)) + gval(i + j + 1);
                t[a * rows + b] = v;
                t[b * rows + a] = v;
            }
        }
        // Cholesky, T = L L^T.
        let mut l = vec![0.0f64; rows * rows];
        for a in 0..rows {
            for b in 0..=a {
                let mut s = t[a * rows + b];
                for k in 0..b {
                    s -= l[a * rows + k] * l[b * rows + k];
                }
                if a == b {
                    if !(s > 0.0) {
                        return Err(TankError(format!(
                            "tank reference: the operator is not positive definite at cell {a}"
                        )));
                    }
                    l[a * rows + a] = s.sqrt();
                } else {
                    l[a * rows + b] = s / l[b * rows + b];
                }
            }
        }
        let forward = |rhs: &[f64]| -> Vec<f64> {
            let mut y = vec![0.0f64; rows];
            for a in 0..rows {
                let mut s = rhs[a];
                for k in 0..a {
                    s -= l[a * rows + k] * y[k];
                }
                y[a] = s / l[a * rows + a];
            }
            y
        };
        // Centre of plate cell k, from the lower edge.
        let dist = |k: usize| (k as f64 + 0.5) * h;
        let y1 = forward(&vec![1.0; rows]);
        let ys = forward(&(0..rows).map(dist).collect::<Vec<_>>());
        // Wagner's condition at cell k with k cells wet: the free surface
        // there, eta = (T Psi)_k = L[k, ..k] . (y_s - tau y_1) (per unit
        // tan alpha), meets the plate, dist(k) - tau.
        let mut tau = vec![0.0f64; m];
        for k in 1..m {
            let (mut e1, mut es) = (0.0, 0.0);
            for j in 0..k {
                e1 += l[k * rows + j] * y1[j];
                es += l[k * rows + j] * ys[j];
            }
            if !(e1 < 1.0) {
                return Err(TankError(format!(
                    "tank reference: no contact time at cell {k} (free surface rises faster than the plate)"
                )));
            }
            tau[k] = (dist(k) - es) / (1.0 - e1);
            if !(tau[k] > tau[k - 1]) {
                return Err(TankError(format!(
                    "tank reference: contact times not increasing at cell {k}"
                )));
            }
        }
        Ok(TankSolution {
            geometry: g,
            h,
            cells: m,
            tau,
            l,
            y: y1,
        })
    }

    fn rows(&self) -> usize {
        self.y.len()
    }

    /// The scaled time of full wetting, `U t / tan(alpha)` (m): the contact
    /// point passes the last cell's centre, plus half a cell at the local
    /// speed.
    pub fn tau_full(&self) -> f64 {
        let m = self.cells;
        let last = self.tau[m - 1];
        last + 0.5 * (last - self.tau[m - 2])
    }

    /// Scaled time at which the wetted length is `k` whole cells (between
    /// the contact's passing the centres of cells `k - 1` and `k`).
    fn tau_at_cells(&self, k: usize) -> f64 {
        if k == 0 {
            0.0
        } else if k >= self.cells {
            self.tau_full()
        } else {
            0.5 * (self.tau[k - 1] + self.tau[k])
        }
    }

    /// `int Phi_b w dx` for `k = 0 ..= cells` wetted cells, with `w` the
    /// weight of each plate cell (m): `w^T L_k^-T y_k = (L^-1 w)_..k . y_..k`,
    /// a running sum.
    fn weighted(&self, w: &[f64]) -> Vec<f64> {
        let rows = self.rows();
        let mut z = vec![0.0f64; rows];
        let mut out = vec![0.0f64; self.cells + 1];
        for a in 0..self.cells {
            let row = &self.l[a * rows..a * rows + a];
            let s = row
                .iter()
                .zip(&z[..a])
                .fold(w.get(a).copied().unwrap_or(0.0), |s, (l, z)| s - l * z);
            z[a] = s / self.l[a * rows + a];
            out[a + 1] = out[a] + z[a] * self.y[a];
        }
        out
    }

    /// Weights of the face `[d1, d2]` (m from the lower edge) on the plate
    /// cells: the overlap of each cell with the face (m).
    pub fn face_weights(&self, d1: f64, d2: f64) -> Vec<f64> {
        (0..self.cells)
            .map(|k| {
                let (a, b) = (k as f64 * self.h, (k + 1) as f64 * self.h);
                (b.min(d2) - a.max(d1)).max(0.0)
            })
            .collect()
    }

    /// The unit potential's face integral at full wetting divided by the
    /// face's length (m): times `rho U`, the face-averaged pressure impulse
    /// of the flat plate (Pa s).
    pub fn full_wetting_face_potential(&self, d1: f64, d2: f64) -> f64 {
        let w = self.face_weights(d1, d2);
        let len: f64 = w.iter().sum();
        self.weighted(&w)[self.cells] / len
    }

    /// `int Phi dx` at full wetting (m^2): the added mass over `rho`.
    pub fn added_area(&self) -> f64 {
        self.h * self.y.iter().map(|v| v * v).sum::<f64>()
    }

    /// `A'(b)` at `k` wetted cells (m), `A = int Phi_b dx`: the strength of
    /// the contact point's singularity, `K^2 = A'/pi`.
    fn area_rate(&self, k: usize) -> f64 {
        let k = k.min(self.cells - 1);
        self.y[k] * self.y[k]
    }

    /// The transducer reading of the face `[d1, d2]` (m from the lower
    /// edge, horizontal) for density `rho`, speed `u`, `tan(alpha)` and time
    /// constant `tau` (s): the largest filtered face average (Pa) and its
    /// time from the contact (s), with and without the jet root's inner
    /// correction ([`Reading`]).
    pub fn reading(&self, rho: f64, u: f64, tan_alpha: f64, d1: f64, d2: f64, tau: f64) -> Reading {
        let w = self.face_weights(d1, d2);
        let len: f64 = w.iter().sum();
        let a = self.weighted(&w);
        let scale = tan_alpha / u;
        let (mut with, mut outer) = (LowPass::new(tau), LowPass::new(tau));
        let mut face_max = 0.0f64;
        let mut t_end = 0.0;
        for k in 0..self.cells {
            let (t0, t1) = (
                self.tau_at_cells(k) * scale,
                self.tau_at_cells(k + 1) * scale,
            );
            let dt = t1 - t0;
            if !(dt > 0.0) {
                continue;
            }
            // dPhi/dt of the face over the step, times rho U.
            let p = rho * u * (a[k + 1] - a[k]) / len / dt;
            // The root sits at the centre of cell k over the step: the inner
            // solution takes -2 rho U^2 K^2 from the face's load.
            let root = (k as f64 + 0.5) * self.h;
            let corr = if root >= d1 && root <= d2 {
                2.0 / PI * rho * u * u * self.area_rate(k) / len
            } else {
                0.0
            };
            outer.feed(p, dt, t1);
            with.feed(p - corr, dt, t1);
            face_max = face_max.max(p - corr);
            t_end = t1;
        }
        // After full wetting the linear pressure is zero: the filter decays.
        for j in 1..=200 {
            let dt = 5.0 * tau.max(1e-9) / 200.0;
            outer.feed(0.0, dt, t_end + j as f64 * dt);
            with.feed(0.0, dt, t_end + j as f64 * dt);
        }
        Reading {
            composite: with.max,
            composite_t: with.t_max,
            outer: outer.max,
            face_max,
            impulse: rho * u * a[self.cells] / len,
        }
    }
}
