//! ParaView output: one XML UnstructuredGrid (`.vtu`, ASCII) per snapshot,
//! each active particle a `VTK_VERTEX` cell, with point data `pressure`
//! (Pa), `velocity` (m/s, z = 0), `kind` (0 fluid, 1 wall, 2 dummy,
//! 3 rigid body), `surface` (the last step's free-surface flag (19): 1, or
//! 2 where the particle's neighbours surround it, a surface test's false
//! positive; 0 off the surface) and `clamped` (1 where the last solve's
//! negative pressure was clamped to 0); and a `.pvd` collection listing the snapshots with their
//! times.

use mps_core::Solver;
use std::fmt::Write as _;

/// VTK cell type of a single point.
pub const VTK_VERTEX: u8 = 1;

/// The `.vtu` text of the solver's active particles. Returns the text and
/// the number of points.
pub fn vtu<const N: usize, const M: usize>(s: &Solver<N, M>) -> (String, usize) {
    let p = s.particles();
    let idx: Vec<usize> = (0..s.len()).filter(|&i| s.is_active(i)).collect();
    let n = idx.len();
    let mut o = String::with_capacity(64 + n * 110);
    o.push_str("<?xml version=\"1.0\"?>\n");
    o.push_str("<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
    o.push_str("  <UnstructuredGrid>\n");
    let _ = writeln!(
        o,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">"
    );
    o.push_str("      <PointData Scalars=\"pressure\" Vectors=\"velocity\">\n");
    o.push_str("        <DataArray type=\"Float32\" Name=\"pressure\" format=\"ascii\">\n");
    for &i in &idx {
        let _ = writeln!(o, "{}", p.p[i]);
    }
    o.push_str("        </DataArray>\n");
    o.push_str("        <DataArray type=\"Float32\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for &i in &idx {
        let _ = writeln!(o, "{} {} 0", p.u[i], p.v[i]);
    }
    o.push_str("        </DataArray>\n");
    o.push_str("        <DataArray type=\"Int32\" Name=\"kind\" format=\"ascii\">\n");
    for &i in &idx {
        let _ = writeln!(o, "{}", p.kind[i] as u8);
    }
    o.push_str("        </DataArray>\n");
    o.push_str("        <DataArray type=\"Int32\" Name=\"surface\" format=\"ascii\">\n");
    for &i in &idx {
        let f = if s.is_enclosed_surface(i) {
            2
        } else {
            u8::from(s.is_surface(i))
        };
        let _ = writeln!(o, "{f}");
    }
    o.push_str("        </DataArray>\n");
    o.push_str("        <DataArray type=\"Int32\" Name=\"clamped\" format=\"ascii\">\n");
    for &i in &idx {
        let _ = writeln!(o, "{}", u8::from(s.is_clamped(i)));
    }
    o.push_str("        </DataArray>\n");
    o.push_str("      </PointData>\n");
    o.push_str("      <Points>\n");
    o.push_str("        <DataArray type=\"Float32\" Name=\"position\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for &i in &idx {
        let _ = writeln!(o, "{} {} 0", p.x[i], p.y[i]);
    }
    o.push_str("        </DataArray>\n");
    o.push_str("      </Points>\n");
    o.push_str("      <Cells>\n");
    o.push_str("        <DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
    write_seq(&mut o, (0..n).map(|k| k.to_string()));
    o.push_str("        </DataArray>\n");
    o.push_str("        <DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
    write_seq(&mut o, (1..=n).map(|k| k.to_string()));
    o.push_str("        </DataArray>\n");
    o.push_str("        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    write_seq(&mut o, (0..n).map(|_| VTK_VERTEX.to_string()));
    o.push_str("        </DataArray>\n");
    o.push_str("      </Cells>\n");
    o.push_str("    </Piece>\n");
    o.push_str("  </UnstructuredGrid>\n");
    o.push_str("</VTKFile>\n");
    (o, n)
}

/// Writes values 20 to a line.
fn write_seq(o: &mut String, it: impl Iterator<Item = String>) {
    for (k, v) in it.enumerate() {
        if k > 0 {
            o.push(if k % 20 == 0 { '\n' } else { ' ' });
        }
        o.push_str(&v);
    }
    o.push('\n');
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
