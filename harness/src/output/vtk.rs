//! ParaView output: one XML UnstructuredGrid (`.vtu`, ASCII) per snapshot,
//! each active particle a `VTK_VERTEX` cell, with point data `pressure`
//! (Pa), `velocity` (m/s, z = 0), `kind` (0 fluid, 1 wall, 2 dummy,
//! 3 rigid body), `surface` (the last step's free-surface flag (19): 1, or
//! 2 where the particle's neighbours surround it, a surface test's false
//! positive; 0 off the surface), `clamped` (1 where the last solve's
//! negative pressure was clamped to 0) and `number_density` (the last
//! step's `n* / n0` at the small radius, which the surface test (19)
//! compares with `beta`); and a `.pvd` collection listing the snapshots
//! with their times.

use mps_core::{Kind, Solver};
use std::fmt::{Display, Write as _};

/// VTK cell type of a single point.
pub const VTK_VERTEX: u8 = 1;

/// The active particles of one instant as a `.vtu` holds them (in index
/// order): what a run writes ([`vtu`]; the figures' frames hold them too,
/// [`crate::output::snapshot::Frame`]) and what the viewer reads back.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Points {
    /// Positions (m).
    pub x: Vec<f32>,
    /// Positions (m).
    pub y: Vec<f32>,
    /// Velocities (m/s).
    pub u: Vec<f32>,
    /// Velocities (m/s).
    pub v: Vec<f32>,
    /// Pressures (Pa).
    pub p: Vec<f32>,
    /// [`Kind`] as its number (0 fluid, 1 wall, 2 dummy, 3 rigid).
    pub kind: Vec<u8>,
}

impl Points {
    /// The solver's active particles now.
    pub fn of<const N: usize, const M: usize>(s: &Solver<N, M>) -> Points {
        Points::at(s, &active(s))
    }

    /// The solver's particles `idx` now.
    fn at<const N: usize, const M: usize>(s: &Solver<N, M>, idx: &[usize]) -> Points {
        let pa = s.particles();
        let pick = |a: &[f32]| idx.iter().map(|&i| a[i]).collect::<Vec<f32>>();
        Points {
            x: pick(&pa.x[..]),
            y: pick(&pa.y[..]),
            u: pick(&pa.u[..]),
            v: pick(&pa.v[..]),
            p: pick(&pa.p[..]),
            kind: idx.iter().map(|&i| pa.kind[i] as u8).collect(),
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether it holds no particle.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Largest fluid pressure (Pa; 0 when none is positive).
    pub fn p_max(&self) -> f32 {
        self.fluid().map(|i| self.p[i]).fold(0.0, f32::max)
    }

    /// Largest fluid speed (m/s).
    pub fn speed_max(&self) -> f32 {
        self.fluid()
            .map(|i| self.u[i].hypot(self.v[i]))
            .fold(0.0, f32::max)
    }

    fn fluid(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.len()).filter(|&i| self.kind[i] == Kind::Fluid as u8)
    }

    /// `(xmin, ymin, xmax, ymax)` of the particles (m).
    pub fn bounds(&self) -> (f32, f32, f32, f32) {
        let mut b = (
            f32::INFINITY,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NEG_INFINITY,
        );
        for i in 0..self.len() {
            b = (
                b.0.min(self.x[i]),
                b.1.min(self.y[i]),
                b.2.max(self.x[i]),
                b.3.max(self.y[i]),
            );
        }
        b
    }
}

/// The indices of the solver's active particles.
fn active<const N: usize, const M: usize>(s: &Solver<N, M>) -> Vec<usize> {
    (0..s.len()).filter(|&i| s.is_active(i)).collect()
}

/// The `.vtu` text of the solver's active particles. Returns the text and
/// the number of points.
pub fn vtu<const N: usize, const M: usize>(s: &Solver<N, M>) -> (String, usize) {
    let idx = active(s);
    let surface: Vec<u8> = idx
        .iter()
        .map(|&i| {
            if s.is_enclosed_surface(i) {
                2
            } else {
                u8::from(s.is_surface(i))
            }
        })
        .collect();
    let clamped: Vec<u8> = idx.iter().map(|&i| u8::from(s.is_clamped(i))).collect();
    let (nd, n0) = (&s.particles().n, s.lattice_small().n0);
    let density: Vec<f32> = idx.iter().map(|&i| nd[i] / n0).collect();
    let text = vtu_text(&Points::at(s, &idx), &surface, &clamped, &density);
    (text, idx.len())
}

/// The `.vtu` text of `q`, with each particle's free-surface and clamped
/// flags and its `n* / n0` (the module's docs).
fn vtu_text(q: &Points, surface: &[u8], clamped: &[u8], density: &[f32]) -> String {
    let n = q.len();
    let mut o = String::with_capacity(64 + n * 110);
    o.push_str("<?xml version=\"1.0\"?>\n");
    o.push_str("<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
    o.push_str("  <UnstructuredGrid>\n");
    let _ = writeln!(
        o,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">"
    );
    o.push_str("      <PointData Scalars=\"pressure\" Vectors=\"velocity\">\n");
    point_array(&mut o, "Float32", "pressure", &q.p);
    vector_array(&mut o, "velocity", &q.u, &q.v);
    point_array(&mut o, "Int32", "kind", &q.kind);
    point_array(&mut o, "Int32", "surface", surface);
    point_array(&mut o, "Int32", "clamped", clamped);
    point_array(&mut o, "Float32", "number_density", density);
    o.push_str("      </PointData>\n");
    o.push_str("      <Points>\n");
    vector_array(&mut o, "position", &q.x, &q.y);
    o.push_str("      </Points>\n");
    o.push_str("      <Cells>\n");
    cell_array(&mut o, "Int32", "connectivity", 0..n);
    cell_array(&mut o, "Int32", "offsets", 1..=n);
    cell_array(&mut o, "UInt8", "types", (0..n).map(|_| VTK_VERTEX.into()));
    o.push_str("      </Cells>\n");
    o.push_str("    </Piece>\n");
    o.push_str("  </UnstructuredGrid>\n");
    o.push_str("</VTKFile>\n");
    o
}

/// A point-data `<DataArray>` of VTK type `ty`: a value a line.
fn point_array<T: Display>(o: &mut String, ty: &str, name: &str, values: &[T]) {
    data_array(o, ty, name, 1, |o| {
        for v in values {
            let _ = writeln!(o, "{v}");
        }
    });
}

/// A `<DataArray>` of 3-vectors in the plane (`x y 0`), a vector a line.
fn vector_array(o: &mut String, name: &str, x: &[f32], y: &[f32]) {
    data_array(o, "Float32", name, 3, |o| {
        for (x, y) in x.iter().zip(y) {
            let _ = writeln!(o, "{x} {y} 0");
        }
    });
}

/// A cell `<DataArray>` of VTK type `ty`: 20 values a line.
fn cell_array(o: &mut String, ty: &str, name: &str, values: impl Iterator<Item = usize>) {
    data_array(o, ty, name, 1, |o| {
        for (k, v) in values.enumerate() {
            if k > 0 {
                o.push(if k % 20 == 0 { '\n' } else { ' ' });
            }
            let _ = write!(o, "{v}");
        }
        o.push('\n');
    });
}

/// A `<DataArray>` of VTK type `ty` named `name`, of `components` numbers
/// a value, whose values `body` writes.
fn data_array(
    o: &mut String,
    ty: &str,
    name: &str,
    components: u8,
    body: impl FnOnce(&mut String),
) {
    let _ = write!(o, "        <DataArray type=\"{ty}\" Name=\"{name}\"");
    if components > 1 {
        let _ = write!(o, " NumberOfComponents=\"{components}\"");
    }
    o.push_str(" format=\"ascii\">\n");
    body(o);
    o.push_str("        </DataArray>\n");
}

/// The `.pvd` text of snapshots `(time s, file relative to the .pvd)`.
pub fn pvd(entries: &[(f64, String)]) -> String {
    let mut o = String::new();
    o.push_str("<?xml version=\"1.0\"?>\n");
    o.push_str("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
    o.push_str("  <Collection>\n");
    for (t, file) in entries {
        let _ = writeln!(
            o,
            "    <DataSet timestep=\"{t}\" group=\"\" part=\"0\" file=\"{}\"/>",
            xml_escape(file)
        );
    }
    o.push_str("  </Collection>\n");
    o.push_str("</VTKFile>\n");
    o
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use mps_core::cases::{build_hydrostatic, HydrostaticCase};
    use mps_core::BlockSolver;

    /// The values of the point array `name` of a `.vtu` text.
    fn array(text: &str, name: &str) -> Vec<f32> {
        let head = format!("Name=\"{name}\"");
        let at = text.find(&head).expect("the array is written");
        let body = &text[at..];
        let body = &body[body.find('>').unwrap() + 1..body.find("</DataArray>").unwrap()];
        body.split_whitespace()
            .map(|v| v.parse().unwrap())
            .collect()
    }

    /// `number_density` holds each point's `n* / n0`: 1 in the still bulk,
    /// below the surface test's `beta` on the flagged surface.
    #[test]
    fn snapshot_carries_each_particles_number_density() {
        let mut s: Box<BlockSolver> = Box::new(BlockSolver::new());
        let case = HydrostaticCase::standard();
        build_hydrostatic(&mut *s, &case).unwrap();
        s.step().unwrap();
        let (text, n) = vtu(&*s);
        let (nd, surface, kind) = (
            array(&text, "number_density"),
            array(&text, "surface"),
            array(&text, "kind"),
        );
        assert_eq!(nd.len(), n);
        let beta = s.config().surface.beta;
        let fluid = |i: usize| kind[i] == Kind::Fluid as u8 as f32;
        let (mut water, mut bulk, mut flagged) = (0, 0, 0);
        for i in (0..n).filter(|&i| fluid(i)) {
            water += 1;
            if surface[i] > 0.0 {
                assert!(nd[i] < beta, "flagged particle {i} at n*/n0 = {}", nd[i]);
                flagged += 1;
            } else if (nd[i] - 1.0).abs() < 0.01 {
                bulk += 1;
            }
        }
        assert!(
            flagged > 0 && bulk > water / 2,
            "{flagged} flagged, {bulk} at n0 of {water} fluid particles"
        );
    }
}
