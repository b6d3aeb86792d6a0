//! The like-for-like reference of the plate's printed load: the linear
//! (Wagner-type) theory of the **one-sided** entry of an inclined flat plate,
//! read by the same transducer as the solver's gauges.
//!
//! # The problem and its assumptions
//! A flat plate at a small constant angle `alpha` moves down at a constant
//! speed `U` (no horizontal speed); its lower edge touches the undisturbed
//! surface at `t = 0`. Inviscid, incompressible, irrotational water; no air,
//! no gravity, no surface tension; the plate's thickness and its blunt lower
//! edge are ignored. Linearised (Wagner 1932) on `y = 0`, with `x` measured
//! horizontally from the lower edge towards the upper one: the wetted
//! interval is `0 < x < b(t)`, on it `phi_y = -U`, elsewhere on the surface
//! `phi = 0`. The lower edge is a fixed separation point (zero pressure, the
//! velocity singular like `x^(-1/2)`: the standard linear model; a bounded
//! velocity there would need a wake behind the edge). The contact point
//! `b(t)` runs up the plate and is fixed by **Wagner's condition**: the
//! rising free surface meets the plate there.
//!
//! # Half-space solution (closed form, [`HalfSpace`])
//! On the plate `phi = -U sqrt(x (b - x))`. The free surface beyond the
//! contact point rises at `eta_t = phi_y = U ((x - b/2)/sqrt(x (x - b)) - 1)`;
//! for `b = bdot t`, `eta(b, t) = U t int_0^1 ((1 - s/2)/sqrt(1 - s) - 1) ds =
//! U t / 3`, and Wagner's condition `eta(b) = b tan(alpha) - U t` gives
//! **`bdot = 4 U / (3 tan alpha)`** (the symmetric wedge has
//! `pi U / (2 tan alpha)`: the one-sided contact runs slower). The outer
//! pressure `-rho phi_t` is `p = (rho U bdot / 2) sqrt(x / (b - x))`: zero at
//! the lower edge, singular at the contact point.
//!
//! Near the contact point the outer solution is replaced by Wagner's
//! jet-root **inner solution**: in the frame of the contact point the flow
//! is steady, a thin jet of thickness `delta` leaves along the plate at
//! `bdot`, and on the plate, with the hodograph variable `zeta` in (-1, 1),
//! `p = rho bdot^2 (1 - zeta^2) / 2` at
//! `x - b = (delta/pi) (-2 ln((1 - zeta)/(1 + zeta)) - 4/(1 + zeta) - 4/(1 + zeta)^2)`.
//! Matching its far field `2 rho bdot^2 sqrt(delta/(pi (b - x)))` with the
//! outer singularity `(rho U bdot/2) sqrt(b/(b - x))` gives
//! `delta = pi U^2 b / (16 bdot^2)`; the composite pressure is
//! `inner + outer - common`, with the peak `rho bdot^2 / 2`
//! (`Cp = 16/(9 tan^2 alpha)`) a distance `8 delta / pi` behind the contact
//! point. Integrated along the plate, the composite carries
//! `rho U^2 b / 2` less than the outer solution (within a few `delta` of the
//! root): the order of the terms the linear theory leaves out, `U/bdot =
//! 3 tan(alpha)/4` relative to the outer load.
//!
//! # In the tank ([`TankSolution`])
//! The solver's tank confines the flow: its walls and floor (`d phi/dn = 0`)
//! raise the potential and speed the contact point up near full wetting. The
//! same linear problem is solved in the rectangle: `phi = -U Phi_b` with the
//! unit potential `Phi_b` of the wetted interval, exact in depth (one
//! `cosh` mode per discrete cosine mode across the tank) and finite
//! differences across it (cells of about 0.1 mm). The mixed problem on the
//! wetted cells is a dense symmetric positive definite system whose leading
//! blocks are the problems of the shorter wetted lengths, so one Cholesky
//! factor gives every `b`. Wagner's condition is solved through the
//! displacement potential `Psi = int phi dt` (Korobkin): on the wetted part
//! `Psi_y = b_x tan(alpha) - U t` (the surface follows the plate once wet),
//! zero on the free surface; the time at which the contact point reaches the
//! next cell is the one at which the free surface computed there meets the
//! plate. Scaled by `U t / tan(alpha)` this is one computation for every
//! angle and speed. The pressure is `p = rho U bdot dPhi_b/db`, read over the
//! transducer's face; the inner solution's correction is applied with the
//! local strength of the singularity (`K^2 = (1/pi) dA/db`, `A = int Phi_b
//! dx`, which gives `b/4` on the half-space).
//!
//! # The two identities the tests check
//! - The time integral of the pressure at a point from contact to full
//!   wetting (`b = 3L`) is `rho U Phi_3L(x)`, the pressure impulse of the
//!   flat plate striking the water (the 0-degree problem of
//!   [`crate::analysis::impulse`]) whatever the angle: on the half-space
//!   `rho U sqrt(x (3L - x))`.
//! - The face average tends to the point value as the face shrinks.

use std::f64::consts::PI;

mod half_space;
mod tank;

pub use half_space::*;
pub use tank::*;

/// A transducer reading of the tank reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reading {
    /// Largest reading, outer solution with the jet root's inner correction (Pa).
    pub composite: f64,
    /// Its time from the contact (s).
    pub composite_t: f64,
    /// Largest reading of the outer solution alone (Pa).
    pub outer: f64,
    /// Largest face average before the low-pass (composite, Pa).
    pub face_max: f64,
    /// Face-averaged pressure impulse from contact to full wetting (Pa s).
    pub impulse: f64,
}

/// The cell size of the tank reference (m): 0.1 mm, converged to 0.3 % in
/// the transducer reading (0.2 mm and 0.05 mm differ by less).
pub const TANK_CELL: f64 = 1.0e-4;

/// The reference of one gauge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaugeReference {
    /// Gauge position along the plate from its centre (m).
    pub local_x: f64,
    /// Its distance from the lower edge along the plate (m).
    pub from_lower_edge: f64,
    /// Transducer Cp of the tank solution with the jet root's inner
    /// correction: **the printed reference** (None at 0 degrees, where the
    /// linear load is an impulse).
    pub cp: Option<f64>,
    /// Time of its peak from the run's start (s).
    pub t_peak: Option<f64>,
    /// Transducer Cp of the tank's outer solution alone.
    pub cp_outer: Option<f64>,
    /// Transducer Cp of the half-space composite (no tank).
    pub cp_half_space: Option<f64>,
    /// Face-averaged pressure impulse from contact to full wetting (Pa s):
    /// the flat plate's, in the tank.
    pub impulse: f64,
}

/// The like-for-like reference of a plate case.
#[derive(Debug, Clone, PartialEq)]
pub struct PlateReference {
    /// Incident angle (degrees).
    pub angle_deg: f64,
    /// `0.5 rho U^2` (Pa).
    pub q: f64,
    /// When the plate's lower edge reaches the still surface, from the
    /// run's start (s).
    pub contact_time: f64,
    /// From the contact to full wetting in the tank (s; 0 at 0 degrees).
    pub wetting_time: f64,
    /// The same on the half-space, `3 tan(alpha) 3L cos(alpha)/(4U)` (s).
    pub wetting_time_half_space: f64,
    /// Contact speed in the tank at the start and at the end of the
    /// wetting (m/s; infinite at 0 degrees).
    pub contact_speed: (f64, f64),
    /// Composite point peak `Cp = (bdot/U)^2 = 16/(9 tan^2 alpha)` (the same
    /// at every point of the plate on the half-space).
    pub point_peak_cp: f64,
    /// Relative order of the terms the linear theory leaves out,
    /// `U / bdot = 3 tan(alpha) / 4`.
    pub left_out: f64,
    /// Per gauge.
    pub gauges: Vec<GaugeReference>,
}

/// What the reference is, in one line (for reports).
pub const REFERENCE_NAME: &str =
    "one-sided Wagner plate (linear theory, jet-root inner solution) in this tank, read by the same transducer";

/// The like-for-like reference of `c`: the tank of the case (water filling
/// its width and depth), the plate's horizontal projection, the gauges'
/// faces and time constant of the case file.
pub fn for_case(c: &mps_core::cases::PlateCase) -> Result<PlateReference, TankError> {
    let l0 = c.config.kernel.l0 as f64;
    if c.fluid_nx != c.tank.inner_width {
        return Err(TankError(format!(
            "tank reference: the water must fill the tank's width (fluid.nx {} against tank.inner_width_l0 {})",
            c.fluid_nx, c.tank.inner_width
        )));
    }
    let (rho, u) = (c.config.physics.rho as f64, c.velocity as f64);
    let a = (c.angle_deg as f64).to_radians();
    let (sa, ca, ta) = (a.sin(), a.cos(), a.tan());
    let width = c.tank.inner_width as f64 * l0;
    let half = 0.5 * c.plate_nx as f64 * l0;
    let thick = c.plate_ny as f64 * l0;
    // Each particle stands for an l0 cell: the plate's bottom face runs
    // from -half to +half along it, thick/2 below its centre; the centre is
    // above the tank's centre line, width/2 from the left wall's face.
    let edge = 0.5 * width + half * ca - 0.5 * thick * sa;
    let g = TankGeometry {
        width,
        depth: c.fluid_ny as f64 * l0,
        edge,
        length: 2.0 * half * ca,
    };
    let s = TankSolution::solve(g, TANK_CELL.min(g.length / 300.0))?;
    let q = 0.5 * rho * u * u;
    // The lowest particle's cell corner meets the surface (half a spacing
    // above the top fluid row) after gap + l0/2 (1 - sin - cos) of travel.
    let contact_time = (c.gap as f64 + 0.5 * l0 * (1.0 - sa - ca)) / u;
    let face = c.sensor_face as f64;
    let tau = c.sensor_tau as f64;
    let hs = HalfSpace {
        rho,
        u,
        tan_alpha: ta,
    };
    let mut gauges = Vec::new();
    for &x in &c.gauges {
        let from_edge = half - x as f64;
        // The face along the plate, projected on the horizontal.
        let (d1, d2) = ((from_edge - 0.5 * face) * ca, (from_edge + 0.5 * face) * ca);
        let (d1, d2) = if face > 0.0 {
            (d1, d2)
        } else {
            // A point gauge reads the particle's cell.
            ((from_edge - 0.5 * l0) * ca, (from_edge + 0.5 * l0) * ca)
        };
        let mut r = GaugeReference {
            local_x: x as f64,
            from_lower_edge: from_edge,
            cp: None,
            t_peak: None,
            cp_outer: None,
            cp_half_space: None,
            impulse: rho * u * s.full_wetting_face_potential(d1, d2),
        };
        if ta > 0.0 {
            let rd = s.reading(rho, u, ta, d1, d2, tau);
            r.cp = Some(rd.composite / q);
            r.t_peak = Some(contact_time + rd.composite_t);
            r.cp_outer = Some(rd.outer / q);
            r.impulse = rd.impulse;
            let (hp, _) = half_space_reading(&hs, d1, d2, g.length, tau, 20_000);
            r.cp_half_space = Some(hp / q);
        }
        gauges.push(r);
    }
    let scale = ta / u;
    let m = s.cells;
    let speed = |k0: usize, k1: usize| (k1 - k0) as f64 * s.h / ((s.tau[k1] - s.tau[k0]) * scale);
    Ok(PlateReference {
        angle_deg: c.angle_deg as f64,
        q,
        contact_time,
        wetting_time: s.tau_full() * scale,
        wetting_time_half_space: 0.75 * g.length * scale,
        contact_speed: if ta > 0.0 {
            (speed(1, 1 + m / 20), speed(m - 1 - m / 20, m - 1))
        } else {
            (f64::INFINITY, f64::INFINITY)
        },
        point_peak_cp: if ta > 0.0 {
            16.0 / (9.0 * ta * ta)
        } else {
            f64::INFINITY
        },
        left_out: 0.75 * ta,
        gauges,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hs(alpha_deg: f64) -> HalfSpace {
        HalfSpace {
            rho: 1000.0,
            u: 0.786,
            tan_alpha: alpha_deg.to_radians().tan(),
        }
    }

    /// Wagner's condition solved numerically (the tank solution in a tank
    /// 20 plate lengths wide and 10 deep, i.e. nearly a half-space) gives the
    /// closed-form contact speed `4 U / (3 tan alpha)`: `b / tau -> 4/3`.
    #[test]
    fn wagner_condition_gives_the_closed_form_contact_speed() {
        let length = 0.06;
        let g = TankGeometry {
            width: 20.0 * length,
            depth: 10.0 * length,
            edge: 10.5 * length,
            length,
        };
        let s = TankSolution::solve(g, 1.0e-4).expect("solves");
        let m = s.cells;
        assert_eq!(m, 600);
        for k in [100, 300, 599] {
            let b = (k as f64 + 0.5) * s.h;
            let ratio = b / s.tau[k];
            println!("k = {k}: b / (U t / tan alpha) = {ratio:.5} (closed form 4/3)");
            assert!(
                (ratio - 4.0 / 3.0).abs() < 0.005 * 4.0 / 3.0,
                "contact speed off the closed form: {ratio}"
            );
        }
        // The same by quadrature of the rise of the free surface at the
        // contact point: eta / (U t) = int_0^1 ((1 - s/2)/sqrt(1 - s) - 1) ds,
        // with s = 1 - w^2 to remove the end singularity.
        let n = 20_000;
        let mut j = 0.0;
        for i in 0..n {
            let w = (i as f64 + 0.5) / n as f64;
            let s = 1.0 - w * w;
            j += ((1.0 - 0.5 * s) / w - 1.0) * 2.0 * w / n as f64;
        }
        let h = hs(5.0);
        let bdot = h.u * (1.0 + j) / h.tan_alpha;
        assert!((bdot / h.contact_speed() - 1.0).abs() < 1e-6, "{bdot}");
    }

    /// The face average tends to the point value as the face shrinks, in
    /// the outer region and inside the jet root (where the point value is
    /// the inner solution's).
    #[test]
    fn face_average_tends_to_the_point_value() {
        let h = hs(4.0);
        let b = 0.02;
        let d = h.jet_thickness(b);
        let root = b - 8.0 * d / PI;
        for x in [0.005, 0.015, root, root - 3.0 * d, root + 2.0 * d] {
            let point = h.composite(x, b);
            // Faces from 1 mm (or one delta at the root) down by 10^4.
            let scale = if (x - root).abs() < 1e-4 { d } else { 1e-3 };
            let err = |f: f64| {
                let avg = h.face_average(x - 0.5 * f * scale, x + 0.5 * f * scale, b);
                (avg - point).abs() / point
            };
            let (wide, mid, narrow) = (err(1.0), err(1e-2), err(1e-4));
            println!("x = {x}: relative error {wide:.2e} / {mid:.2e} / {narrow:.2e}");
            assert!(
                mid < wide && narrow < 1e-4,
                "face average not tending to the point value at x = {x}"
            );
        }
        // The peak of the composite is the inner solution's rho bdot^2 / 2
        // to the order of the outer's correction there.
        let bd = h.contact_speed();
        let peak = h.composite(root, b);
        assert!((peak / (0.5 * h.rho * bd * bd) - 1.0).abs() < 0.01);
    }

    /// The closed-form integral of the composite equals its quadrature;
    /// along the plate it carries less than the outer solution, by an amount
    /// that tends to `rho U^2 b / 2` as `delta / b` (i.e. `tan^2 alpha`)
    /// goes to zero (the inner correction; the approach is slow, like
    /// `sqrt(delta/b) ln(b/delta)`).
    #[test]
    fn composite_differs_from_outer_by_the_inner_correction() {
        let b = 0.03;
        let mut rel = Vec::new();
        for a in [10.0, 6.0, 2.0, 0.5] {
            let h = hs(a);
            let d = h.jet_thickness(b);
            let all = h.composite_integral(0.0, b + 0.01, b);
            // Quadrature: fine across the root (+-100 delta), coarse elsewhere.
            let quad = |x1: f64, x2: f64, n: usize| {
                let dx = (x2 - x1) / n as f64;
                (0..n)
                    .map(|i| h.composite(x1 + (i as f64 + 0.5) * dx, b) * dx)
                    .sum::<f64>()
            };
            let (r0, r1) = (b - 100.0 * d, (b + 100.0 * d).min(b + 0.01));
            let q = quad(0.0, r0, 200_000) + quad(r0, r1, 200_000) + quad(r1, b + 0.01, 1000);
            assert!(
                ((all - q) / q).abs() < 1e-4,
                "{a} deg: closed form {all} against quadrature {q}"
            );
            let outer = h.outer_integral(0.0, b, b);
            let want = -0.5 * h.rho * h.u * h.u * b;
            rel.push(((all - outer) / want - 1.0).abs());
        }
        println!("|(composite - outer) / (-rho U^2 b/2) - 1| at 10/6/2/0.5 deg: {rel:.4?}");
        assert!(
            rel.windows(2).all(|w| w[1] < w[0]) && rel[3] < 0.01,
            "{rel:?}"
        );
        // Away from the root both agree.
        let h = hs(6.0);
        let far = h.composite_integral(0.0, 0.02, b);
        let far_outer = h.outer_integral(0.0, 0.02, b);
        println!(
            "0-2 cm with the root at 3 cm: composite / outer - 1 = {:.2e}",
            far / far_outer - 1.0
        );
        assert!(((far - far_outer) / far_outer).abs() < 1e-2);
    }

    /// The time integral of the outer pressure at a point, from contact to
    /// full wetting, is the flat plate's pressure impulse there, whatever
    /// the angle: `rho U sqrt(x (3L - x))` on the half-space
    /// ([`crate::analysis::impulse::half_space`]).
    #[test]
    fn time_integral_is_the_flat_plate_impulse_on_the_half_space() {
        let length = 0.06f64;
        for a in [2.0, 6.0, 10.0] {
            let h = hs(a);
            let bd = h.contact_speed();
            for x in [0.01f64, 0.03, 0.05] {
                // t = b / bdot from x to length; b - x = w^2 removes the
                // singularity.
                let n = 100_000;
                let wmax = (length - x).sqrt();
                let mut acc = 0.0;
                for i in 0..n {
                    let w = (i as f64 + 0.5) / n as f64 * wmax;
                    let b = x + w * w;
                    acc += h.outer(x, b) * 2.0 * w * (wmax / n as f64) / bd;
                }
                let want = crate::analysis::impulse::half_space(
                    h.rho,
                    h.u,
                    0.5 * length,
                    x - 0.5 * length,
                );
                assert!(
                    (acc / want - 1.0).abs() < 1e-4,
                    "{a} deg, x = {x}: {acc} against {want}"
                );
            }
        }
    }

    /// In the solver's tank, the face-averaged reference pressure
    /// integrated from contact to full wetting equals the flat plate's
    /// pressure impulse of the same tank computed by the independent finite
    /// volume solver of `analysis::impulse` (0 degrees), to 2 %.
    #[test]
    fn tank_time_integral_is_the_flat_plate_impulse_in_the_tank() {
        use crate::analysis::impulse::{ImpulseProblem, Reference};
        let (w, dpt, length) = (0.1, 0.1, 0.06);
        let g = TankGeometry {
            width: w,
            depth: dpt,
            edge: 0.5 * w + 0.5 * length,
            length,
        };
        let s = TankSolution::solve(g, 1.0e-4).expect("solves");
        let problem = ImpulseProblem {
            width: w,
            depth: dpt,
            x_c: 0.5 * w,
            b: 0.5 * length,
            rho: 1000.0,
            u: 0.786,
            sunk: 0.0,
            slope: 0.0,
        };
        let fv = Reference::new(problem, 30);
        for d in [0.01, 0.03, 0.05] {
            let (d1, d2) = (d - 0.0025, d + 0.0025);
            let r = s.reading(1000.0, 0.786, 4f64.to_radians().tan(), d1, d2, 1e-4);
            // The finite-volume impulse averaged over the same face (x from
            // the left wall: edge - d).
            let nq = 50;
            let fva: f64 = (0..nq)
                .map(|i| fv.at(g.edge - (d1 + (i as f64 + 0.5) / nq as f64 * (d2 - d1))))
                .sum::<f64>()
                / nq as f64;
            println!(
                "d = {d}: tank reference {:.3} Pa s, finite volumes {fva:.3} Pa s",
                r.impulse
            );
            assert!(
                (r.impulse / fva - 1.0).abs() < 0.02,
                "{} against {fva}",
                r.impulse
            );
        }
    }

    /// The tank raises the reading near the upper edge (the contact point
    /// speeds up there) and leaves the lower edge's close to the half-space.
    #[test]
    fn tank_reading_approaches_the_half_space_near_the_lower_edge() {
        let (w, length) = (0.1, 0.06);
        let g = TankGeometry {
            width: w,
            depth: 0.1,
            edge: 0.5 * w + 0.5 * length,
            length,
        };
        let s = TankSolution::solve(g, 1.0e-4).expect("solves");
        let h = hs(6.0);
        let tank = s.reading(h.rho, h.u, h.tan_alpha, 0.0075, 0.0125, 1e-4);
        let (half, _) = half_space_reading(&h, 0.0075, 0.0125, length, 1e-4, 20_000);
        println!(
            "6 deg, 1 cm from the lower edge: tank {:.1} Pa, half-space {half:.1} Pa",
            tank.composite
        );
        assert!((tank.composite / half - 1.0).abs() < 0.05);
        let far = s.reading(h.rho, h.u, h.tan_alpha, 0.0475, 0.0525, 1e-4);
        let (half_far, _) = half_space_reading(&h, 0.0475, 0.0525, length, 1e-4, 20_000);
        assert!(
            far.composite > 1.1 * half_far,
            "{} vs {half_far}",
            far.composite
        );
    }

    /// The reference of the paper's case: the tank's figures at 2 and 10
    /// degrees, the order of the gauges (the face average grows with the
    /// distance from the lower edge), and 0 degrees without a transducer Cp.
    #[test]
    fn reference_of_the_paper_case() {
        use mps_core::cases::PlateCase;
        for a in [0.0f32, 2.0, 10.0] {
            let r = for_case(&PlateCase::paper(a)).expect("reference");
            let cps: Vec<Option<f64>> = r.gauges.iter().map(|g| g.cp).collect();
            println!(
                "{a} deg: Cp {cps:.1?}, outer {:.1?}, half-space {:.1?}, wetting {:.2} ms (half-space {:.2} ms), contact {:.1}..{:.1} m/s",
                r.gauges.iter().map(|g| g.cp_outer).collect::<Vec<_>>(),
                r.gauges.iter().map(|g| g.cp_half_space).collect::<Vec<_>>(),
                1e3 * r.wetting_time,
                1e3 * r.wetting_time_half_space,
                r.contact_speed.0,
                r.contact_speed.1
            );
            if a == 0.0 {
                assert!(cps.iter().all(|c| c.is_none()));
                continue;
            }
            let c: Vec<f64> = cps.iter().map(|c| c.unwrap()).collect();
            // Gauge 0 (-L) is farthest from the lower edge.
            assert!(c[0] > c[1] && c[1] > c[2], "{c:?}");
            // The tank speeds the contact up towards full wetting.
            assert!(r.contact_speed.1 > 1.1 * r.contact_speed.0);
            assert!(r.wetting_time < r.wetting_time_half_space);
            let hs = 4.0 * 0.786 / (3.0 * (a as f64).to_radians().tan());
            assert!(
                (r.contact_speed.0 / hs - 1.0).abs() < 0.03,
                "{} against {hs}",
                r.contact_speed.0
            );
        }
    }
}
