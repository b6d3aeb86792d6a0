//! The pressure impulse of a flat plate striking still water, from potential
//! flow: the reference of the 0 degree impact (issue 9).
//!
//! An impact that is short compared with the time the fluid needs to move
//! is governed by the pressure impulse `Phi = integral p dt` (Cooker &
//! Peregrine 1995): `lap Phi = 0` in the water, `Phi = 0` on the free
//! surface, `d Phi/dn = rho U_n` on the wetted body and zero on fixed walls,
//! since the velocity jump is `-grad Phi / rho`. For a plate of half-width
//! `b` on a half-space the closed form is `Phi(x) = rho U sqrt(b^2 - x^2)`
//! on the plate, and the impulse of the force is `rho U pi b^2 / 2` (the
//! added mass of the plate times `U`).
//!
//! [`solve`] computes `Phi` for a rectangular tank by finite volumes on a
//! uniform grid of square cells (cell-centred, five-point, exact fluxes on
//! the faces, the plate's and the surface's conditions on the top faces),
//! with conjugate gradients in f64. [`half_space`] is the closed form that
//! the tests check the solver against.
//!
//! After the impact the plate keeps moving at `U`. In the same linear
//! model with the plate sunk a depth `d` below the surface (its bottom at
//! `-d`, its sides `dPhi/dn = 0`, the surface held at its level),
//! `integral Phi dx` on the plate is `m_a(d) U`, the momentum the water has
//! been given once the plate is at `d` (von Karman's added-mass argument:
//! the post-impact force is `U^2 dm_a/dd`). [`ImpulseProblem::sunk`] sets
//! `d`; a window of `t` after the contact compares with `d = U t`.

/// The problem: a tank of `width` x `depth` (m) of water of density `rho`,
/// a flat plate of half-width `b` centred at `x_c` (from the left wall)
/// moving down at `u` on its surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpulseProblem {
    /// Inner width of the tank (m).
    pub width: f64,
    /// Water depth (m).
    pub depth: f64,
    /// Plate centre, from the left wall (m).
    pub x_c: f64,
    /// Plate half-width (m).
    pub b: f64,
    /// Water density (kg/m^3).
    pub rho: f64,
    /// Plate speed (m/s).
    pub u: f64,
    /// Depth of the plate's bottom below the surface (m): 0 at the contact,
    /// `U t` a time `t` later (rounded to whole cells). With a `slope`, the
    /// depth at the plate's centre.
    pub sunk: f64,
    /// Depth gained per metre towards `+x` (m/m, `tan alpha` of an inclined
    /// plate whose lower edge is on the right; 0 for the flat plate): the
    /// plate's bottom is a staircase of whole cells, its depth clamped at
    /// the surface (a part above the still level counts as just wetted).
    pub slope: f64,
}

impl ImpulseProblem {
    /// The problem of a plate case: each particle stands for an `l0 x l0`
    /// cell, so the water spans `inner_width l0` by `fluid_ny l0`, the plate
    /// `plate_nx l0`, centred over the tank's centre line; at the contact.
    pub fn for_plate(c: &mps_core::cases::PlateCase) -> ImpulseProblem {
        let l0 = c.config.kernel.l0 as f64;
        let width = c.tank.inner_width as f64 * l0;
        ImpulseProblem {
            width,
            depth: c.fluid_ny as f64 * l0,
            x_c: 0.5 * width,
            b: 0.5 * c.plate_nx as f64 * l0,
            rho: c.config.physics.rho as f64,
            u: c.velocity as f64,
            sunk: 0.0,
            slope: 0.0,
        }
    }
}

/// The solution on the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct ImpulseSolution {
    /// The problem solved.
    pub problem: ImpulseProblem,
    /// Cell size (m).
    pub h: f64,
    /// Cells across.
    pub nx: usize,
    /// Cells down.
    pub ny: usize,
    /// `Phi` on the top faces (the plate's bottom in its columns), one per
    /// column (Pa s).
    pub top: Vec<f64>,
    /// CG iterations taken.
    pub iterations: usize,
}

impl ImpulseSolution {
    /// `Phi` on the free surface / plate at `x` (from the left wall), linear
    /// between the face centres (Pa s).
    pub fn at(&self, x: f64) -> f64 {
        let s = x / self.h - 0.5;
        if s <= 0.0 {
            return self.top[0];
        }
        let i = s.floor() as usize;
        if i + 1 >= self.nx {
            return self.top[self.nx - 1];
        }
        let f = s - i as f64;
        self.top[i] * (1.0 - f) + self.top[i + 1] * f
    }

    /// The impulse of the force on the plate, `integral Phi dx` over it
    /// (N s per metre of depth).
    pub fn plate_total(&self) -> f64 {
        let p = &self.problem;
        (0..self.nx)
            .filter(|&i| on_plate(p, (i as f64 + 0.5) * self.h))
            .map(|i| self.top[i] * self.h)
            .sum()
    }
}

fn on_plate(p: &ImpulseProblem, x: f64) -> bool {
    (x - p.x_c).abs() < p.b
}

/// The half-space closed form `rho U sqrt(b^2 - x^2)` at `x` from the
/// plate's centre (0 off the plate).
pub fn half_space(rho: f64, u: f64, b: f64, x: f64) -> f64 {
    if x.abs() >= b {
        0.0
    } else {
        rho * u * (b * b - x * x).sqrt()
    }
}

/// Solves the problem with `per_b` cells across the half-width (the cell
/// size `b / per_b`; width, depth and centre are rounded to whole cells).
/// Tolerance: relative residual 1e-10.
pub fn solve(problem: ImpulseProblem, per_b: usize) -> ImpulseSolution {
    let h = problem.b / per_b.max(1) as f64;
    let nx = ((problem.width / h).round() as usize).max(1);
    let ny = ((problem.depth / h).round() as usize).max(1);
    let n = nx * ny;
    // Top-face type of each column: plate (Neumann) or free (Dirichlet).
    let plate: Vec<bool> = (0..nx)
        .map(|i| on_plate(&problem, (i as f64 + 0.5) * h))
        .collect();
    // Rows above the sunk plate's bottom are not water in its columns.
    let ks: Vec<usize> = (0..nx)
        .map(|i| {
            let x = (i as f64 + 0.5) * h;
            let d = (problem.sunk + problem.slope * (x - problem.x_c)).max(0.0);
            ((d / h).round() as usize).min(ny - 1)
        })
        .collect();
    let top_of = |i: usize| if plate[i] { ny - ks[i] } else { ny };
    let water = |i: usize, j: usize| j < top_of(i);
    let idx = |i: usize, j: usize| j * nx + i;
    // A Phi = b with A the five-point operator times h^2.
    let apply = |x: &[f64], y: &mut [f64]| {
        for j in 0..ny {
            for i in 0..nx {
                if !water(i, j) {
                    // Not water: an identity row, zero right side.
                    y[idx(i, j)] = x[idx(i, j)];
                    continue;
                }
                let c = x[idx(i, j)];
                let mut s = 0.0;
                // The sunk plate's sides (and a staircase's risers) are
                // walls moving along themselves: no flux.
                if i > 0 && water(i - 1, j) {
                    s += c - x[idx(i - 1, j)];
                }
                if i + 1 < nx && water(i + 1, j) {
                    s += c - x[idx(i + 1, j)];
                }
                if j > 0 {
                    s += c - x[idx(i, j - 1)];
                }
                if j + 1 < top_of(i) {
                    s += c - x[idx(i, j + 1)];
                } else if !plate[i] {
                    // Phi = 0 on the surface face, half a cell away.
                    s += 2.0 * c;
                }
                y[idx(i, j)] = s;
            }
        }
    };
    let mut rhs = vec![0.0; n];
    for i in 0..nx {
        if plate[i] {
            rhs[idx(i, ny - ks[i] - 1)] = problem.rho * problem.u * h;
        }
    }
    let mut x = vec![0.0; n];
    let mut r = rhs.clone();
    let mut d = r.clone();
    let mut q = vec![0.0; n];
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(p, q)| p * q).sum::<f64>();
    let bnorm = dot(&rhs, &rhs).sqrt();
    let mut rr = dot(&r, &r);
    let mut it = 0;
    while rr.sqrt() > 1e-10 * bnorm && it < 20 * n {
        apply(&d, &mut q);
        let alpha = rr / dot(&d, &q);
        for k in 0..n {
            x[k] += alpha * d[k];
            r[k] -= alpha * q[k];
        }
        let rr_new = dot(&r, &r);
        let beta = rr_new / rr;
        rr = rr_new;
        for k in 0..n {
            d[k] = r[k] + beta * d[k];
        }
        it += 1;
    }
    let top = (0..nx)
        .map(|i| {
            let c = x[idx(i, top_of(i) - 1)];
            if plate[i] {
                // The face value from the prescribed gradient.
                c + 0.5 * h * problem.rho * problem.u
            } else {
                0.0
            }
        })
        .collect();
    ImpulseSolution {
        problem,
        h,
        nx,
        ny,
        top,
        iterations: it,
    }
}

/// `Phi` from two grids (`per_b` and `2 per_b` cells across the
/// half-width) extrapolated to zero cell size: the face values converge at
/// first order in the cell size (the plate's edge is a square-root
/// singularity), so `2 Phi_fine - Phi_coarse` (Richardson).
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// The coarse solution.
    pub coarse: ImpulseSolution,
    /// The fine solution.
    pub fine: ImpulseSolution,
}

impl Reference {
    /// Solves on both grids.
    pub fn new(problem: ImpulseProblem, per_b: usize) -> Reference {
        Reference {
            coarse: solve(problem, per_b),
            fine: solve(problem, 2 * per_b),
        }
    }
    /// Extrapolated `Phi` at `x` from the left wall (Pa s).
    pub fn at(&self, x: f64) -> f64 {
        2.0 * self.fine.at(x) - self.coarse.at(x)
    }
    /// Extrapolated impulse of the force on the plate (N s/m).
    pub fn plate_total(&self) -> f64 {
        2.0 * self.fine.plate_total() - self.coarse.plate_total()
    }
    /// `|fine - coarse|` at `x`: the size of the extrapolation (Pa s).
    pub fn spread(&self, x: f64) -> f64 {
        (self.fine.at(x) - self.coarse.at(x)).abs()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's tank in round numbers: 10 cm x 10 cm of water, b = 3 cm.
    fn paper_tank() -> ImpulseProblem {
        ImpulseProblem {
            width: 0.1,
            depth: 0.1,
            x_c: 0.05,
            b: 0.03,
            rho: 1000.0,
            u: 0.786,
            sunk: 0.0,
            slope: 0.0,
        }
    }

    /// A plate on a tank much larger than itself approaches the half-space
    /// closed form; the paper's tank (10 cm x 10 cm, b = 3 cm) does not.
    #[test]
    fn approaches_the_half_space_closed_form() {
        let (rho, u, b) = (1000.0, 0.786, 0.03);
        let mut errs = vec![];
        for k in [5.0, 10.0, 20.0] {
            let p = ImpulseProblem {
                width: 2.0 * k * b,
                depth: k * b,
                x_c: k * b,
                b,
                rho,
                u,
                sunk: 0.0,
                slope: 0.0,
            };
            let r = Reference::new(p, 8);
            let centre = r.at(p.x_c) / half_space(rho, u, b, 0.0);
            let off = r.at(p.x_c + 2.0 * b / 3.0) / half_space(rho, u, b, 2.0 * b / 3.0);
            let total = r.plate_total() / (rho * u * std::f64::consts::PI * b * b / 2.0);
            println!(
                "tank {k} b deep, {} b wide: Phi(0)/closed {centre:.4}, Phi(2b/3)/closed {off:.4}, total/closed {total:.4}",
                2.0 * k
            );
            errs.push(
                (centre - 1.0)
                    .abs()
                    .max((off - 1.0).abs())
                    .max((total - 1.0).abs()),
            );
        }
        assert!(
            errs[2] < errs[0],
            "no convergence with the tank size: {errs:?}"
        );
        assert!(errs[2] < 0.01, "off the closed form by {errs:?}");
    }

    #[test]
    fn converges_with_the_grid() {
        let p = paper_tank();
        let a = solve(p, 15).at(0.05);
        let b = solve(p, 30).at(0.05);
        let c = solve(p, 60).at(0.05);
        println!("paper tank, Phi(centre): {a:.4} / {b:.4} / {c:.4} Pa s");
        // First order: each halving of the cell halves the change.
        let ratio = (b - a) / (c - b);
        assert!(ratio > 1.7 && ratio < 2.3, "convergence ratio {ratio}");
        let r = Reference::new(p, 30);
        let e = r.at(0.05);
        println!(
            "extrapolated: {e:.4} Pa s, total {:.4} N s/m",
            r.plate_total()
        );
        assert!((e - (2.0 * c - b)).abs() < 1e-9);
    }

    /// The plate sunk below the surface has more water to push aside: its
    /// `m_a U` grows with the depth, more slowly as it goes (the post-impact
    /// force falls), and converges with the grid like the contact problem.
    #[test]
    fn sunk_plate_gains_added_mass() {
        let base = paper_tank();
        // Cells of 1/15, 1/30 and 1/60 of b: the plate's edges and the
        // depths fall on cell faces.
        let at = |d: f64| Reference::new(ImpulseProblem { sunk: d, ..base }, 30).plate_total();
        let m: Vec<f64> = [0.0, 0.002, 0.004, 0.006].iter().map(|&d| at(d)).collect();
        println!("paper tank, m_a U at 0 / 2 / 4 / 6 mm: {m:?} N s/m");
        let steps: Vec<f64> = m.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(steps.iter().all(|&s| s > 0.0), "m_a U not rising: {m:?}");
        assert!(steps[2] < steps[0], "post-impact force not falling: {m:?}");
        let sunk = ImpulseProblem {
            sunk: 0.004,
            ..base
        };
        let (a, b, c) = (
            solve(sunk, 15).plate_total(),
            solve(sunk, 30).plate_total(),
            solve(sunk, 60).plate_total(),
        );
        println!("sunk 4 mm, 15/30/60 cells per b: {a:.5} {b:.5} {c:.5} N s/m");
        // The sunk plate's corners are re-entrant (water over 3/4 of a
        // turn): about order 4/3 (ratio 2.5), where the contact problem's
        // edge gives order 1 (ratio 2); Richardson at order 1 then
        // overshoots by a third of the last change (0.2 % here).
        let ratio = (b - a) / (c - b);
        assert!(ratio > 1.7 && ratio < 3.0, "convergence ratio {ratio}");
    }
}
