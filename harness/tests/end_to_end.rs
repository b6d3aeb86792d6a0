//! Short end-to-end runs of the built binary: the particle counts it prints,
//! the files it writes, and the VTK output checked with the tests' own XML
//! reader (`vtk_xml`).

mod common;
mod vtk_xml;

use common::{
    assert_files, csv_cells, csv_column, harness, harness_ok_with_stderr, run_in_scratch, stderr,
    stdout, tree, words, Scratch,
};
use std::collections::BTreeMap;
use std::path::Path;

/// The files every plate or block run writes.
const CASE_OUTPUTS: [&str; 4] = [
    "gauges.csv",
    "summary.json",
    "pressure.svg",
    "particles.pvd",
];

/// One snapshot of a `.pvd` collection, as [`check_vtk`] read it.
#[derive(Debug, Clone, PartialEq)]
struct Snapshot {
    /// The DataSet's `timestep` (s).
    time: f64,
    /// The Piece's NumberOfPoints.
    points: usize,
    /// The Piece's NumberOfCells.
    cells: usize,
    /// Per DataArray `Name`: its value count over NumberOfComponents.
    arrays: BTreeMap<String, usize>,
    /// The distinct values of the `kind` array, sorted.
    kinds: Vec<i64>,
}

/// Parses the .pvd and every .vtu it lists and returns one [`Snapshot`]
/// each. Checks (panicking with the file and the reason): the .pvd's root is
/// a VTKFile of type Collection; each .vtu is a VTKFile of type
/// UnstructuredGrid; every DataArray's value count is a multiple of its
/// NumberOfComponents (default 1) and every value is a number; `types` is
/// all 1 (VTK_VERTEX); `offsets` is 1..=NumberOfCells; there is a `kind`
/// array.
fn check_vtk(pvd: &Path) -> Vec<Snapshot> {
    let root = vtk_xml::parse_file(pvd);
    let shown = pvd.display();
    assert!(
        root.name == "VTKFile" && root.attr("type") == Some("Collection"),
        "{shown}: root <{}> {:?}, expected <VTKFile type=\"Collection\">",
        root.name,
        root.attrs
    );
    let collection = root
        .child("Collection")
        .unwrap_or_else(|| panic!("{shown}: no <Collection>"));
    let base = pvd.parent().unwrap_or(Path::new("."));
    let mut out = Vec::new();
    for ds in collection.children_named("DataSet") {
        let file = ds
            .attr("file")
            .unwrap_or_else(|| panic!("{shown}: a DataSet without `file`: {:?}", ds.attrs));
        let path = base.join(file);
        let at = path.display();
        let vtu = vtk_xml::parse_file(&path);
        assert_eq!(
            vtu.attr("type"),
            Some("UnstructuredGrid"),
            "{at}: {:?}",
            vtu.attrs
        );
        let piece = vtu
            .child("UnstructuredGrid")
            .and_then(|g| g.child("Piece"))
            .unwrap_or_else(|| panic!("{at}: no <UnstructuredGrid><Piece>"));
        let count = |key: &str| -> usize {
            let v = piece
                .attr(key)
                .unwrap_or_else(|| panic!("{at}: Piece has no {key}"));
            v.parse()
                .unwrap_or_else(|_| panic!("{at}: Piece {key}=\"{v}\" is not a count"))
        };
        let (n, nc) = (count("NumberOfPoints"), count("NumberOfCells"));
        let mut arrays = BTreeMap::new();
        let mut kinds = None;
        for a in piece.descendants("DataArray") {
            let name = a
                .attr("Name")
                .unwrap_or_else(|| panic!("{at}: a DataArray without Name: {:?}", a.attrs));
            let vals: Vec<&str> = a
                .text
                .as_deref()
                .unwrap_or_else(|| panic!("{at}: DataArray {name} has no text"))
                .split_whitespace()
                .collect();
            let comps_text = a.attr("NumberOfComponents").unwrap_or("1");
            let comps: usize = comps_text
                .parse()
                .ok()
                .filter(|&c| c > 0)
                .unwrap_or_else(|| {
                    panic!("{at}: DataArray {name}: NumberOfComponents=\"{comps_text}\"")
                });
            arrays.insert(name.to_string(), vals.len() / comps);
            assert!(
                vals.len() % comps == 0,
                "{at}: DataArray {name}: {} values, not a multiple of {comps} components",
                vals.len()
            );
            match name {
                "types" => assert!(
                    !vals.is_empty() && vals.iter().all(|v| *v == "1"),
                    "{at}: types: not VTK_VERTEX"
                ),
                "kind" => {
                    let mut k: Vec<i64> = vals
                        .iter()
                        .map(|v| {
                            v.parse()
                                .unwrap_or_else(|_| panic!("{at}: kind `{v}` is not an integer"))
                        })
                        .collect();
                    k.sort_unstable();
                    k.dedup();
                    kinds = Some(k);
                }
                "offsets" => {
                    let got: Vec<usize> = vals
                        .iter()
                        .map(|v| {
                            v.parse()
                                .unwrap_or_else(|_| panic!("{at}: offset `{v}` is not an integer"))
                        })
                        .collect();
                    assert!(
                        got.iter().copied().eq(1..=nc),
                        "{at}: offsets are not 1..={nc}"
                    );
                }
                _ => {}
            }
            for v in &vals {
                assert!(
                    v.parse::<f64>().is_ok(),
                    "{at}: DataArray {name}: `{v}` is not a number"
                );
            }
        }
        let timestep = ds
            .attr("timestep")
            .unwrap_or_else(|| panic!("{shown}: DataSet {file} has no timestep"));
        out.push(Snapshot {
            time: timestep
                .parse()
                .unwrap_or_else(|_| panic!("{shown}: timestep `{timestep}` is not a number")),
            points: n,
            cells: nc,
            arrays,
            kinds: kinds.unwrap_or_else(|| panic!("{at}: no `kind` DataArray")),
        });
    }
    out
}

#[test]
fn short_plate_run_writes_parseable_outputs() {
    let dir = Scratch::new("plate");
    let (so, se) = harness_ok_with_stderr(
        dir.path(),
        &words("plate 2deg --end-time 0.002 --output-interval 0.0005 --out run"),
    );
    // The counts, printed at the start.
    assert!(
        so.contains("11528 particles = 9898 fluid + 300 plate + 1330 wall/dummy"),
        "{so}"
    );
    // The report: one row per gauge and the overall one beside the
    // like-for-like reference (the one-sided Wagner plate read by the
    // transducer: 193.0 / 130.3 / 71.2 at 2 deg), which this 2 ms run does
    // not reach; Wagner's wedge point peak is printed as the classic only.
    for (row, reference) in [
        ("  0 ", "193.0"),
        ("  1 ", "130.3"),
        ("  2 ", "71.2"),
        ("  all ", "193.0"),
    ] {
        assert!(
            so.lines()
                .any(|l| l.starts_with(row) && l.contains(reference) && l.contains("not reached")),
            "row `{row}` missing: {so}"
        );
    }
    assert!(
        so.lines()
            .any(|l| l.contains("classic, not comparable with a transducer")
                && l.contains("2024.36")
                && l.contains("point peak of a symmetric wedge")),
        "{so}"
    );
    assert!(
        so.contains("not compared: Lee et al. (2008) fig. 11"),
        "{so}"
    );
    // Progress goes to stderr as plain lines (not a terminal here).
    assert!(se.contains("plate_2deg: finished"), "{se}");

    let run = dir.path().join("run");
    assert_files(&run, &CASE_OUTPUTS);
    assert!(
        !tree(dir.path()).iter().any(|f| f.ends_with(".tmp")),
        "temporary files left: {:?}",
        tree(dir.path())
    );

    // The time series: the run's line, a header and one row per step plus
    // the initial state.
    let csv = std::fs::read_to_string(run.join("gauges.csv")).unwrap();
    let mut lines = csv.lines();
    let first = lines.next().unwrap();
    assert!(first.starts_with("# harness run "), "{first}");
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in [
        "time_s",
        "dt_s",
        "ppe_iterations",
        "ppe_residual",
        "gauge0_pa",
        "gauge1_pa",
        "gauge2_pa",
        "body_x_m",
        "body_y_m",
        "body_vx_m_s",
        "body_vy_m_s",
    ] {
        assert!(header.contains(&col), "column {col} missing: {header:?}");
    }
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
    let steps = summary["run"]["steps"].as_u64().unwrap() as usize;
    assert_eq!(rows.len(), steps + 1);
    let t = header.iter().position(|c| *c == "time_s").unwrap();
    let vy = header.iter().position(|c| *c == "body_vy_m_s").unwrap();
    assert!(
        rows.windows(2).all(|w| w[1][t] > w[0][t]),
        "time must increase"
    );
    assert!(rows.last().unwrap()[t] >= 0.002);
    assert!(
        (rows.last().unwrap()[vy] + 0.786).abs() < 1e-6,
        "the plate moves down at U"
    );
    assert_eq!(summary["counts"]["total"], 11528);
    assert_eq!(summary["angle_deg"], 2.0);
    // The like-for-like reference per gauge (not reached by this 2 ms run:
    // no deviation), and the wedge's point peak as the classic.
    let g0 = &summary["gauges"][0];
    assert!(
        (g0["reference_cp"].as_f64().unwrap() - 193.0).abs() < 0.1,
        "{g0}"
    );
    assert!(g0["deviation_percent"].is_null(), "{g0}");
    assert!(g0["reference"]["cp_half_space"].as_f64().unwrap() < 193.0);
    assert!((g0["wedge_point_peak_cp"].as_f64().unwrap() - 2024.355).abs() < 0.01);
    let rf = &summary["reference"];
    assert!(
        (rf["contact_time_s"].as_f64().unwrap() - 0.03815).abs() < 1e-4,
        "{rf}"
    );
    assert!(
        (rf["wetting_time_s"].as_f64().unwrap() - 0.00189).abs() < 2e-5,
        "{rf}"
    );

    let svg = std::fs::read_to_string(run.join("pressure.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("</svg>") && svg.contains("gauge 0"));

    // VTK: t = 0 and every 0.5 ms up to 2 ms, all particles, every array full.
    let snaps = check_vtk(&run.join("particles.pvd"));
    assert!(snaps.len() >= 4 && snaps.len() <= 6, "{snaps:?}");
    assert_eq!(snaps[0].time, 0.0);
    let vtus = tree(&run.join("vtk"))
        .iter()
        .filter(|f| f.ends_with(".vtu"))
        .count();
    assert_eq!(vtus, snaps.len(), "every .vtu is in the .pvd");
    for s in &snaps {
        assert_eq!(s.points, 11528, "{s:?}");
        assert_eq!(s.cells, 11528, "{s:?}");
        for a in [
            "pressure",
            "velocity",
            "kind",
            "position",
            "connectivity",
            "offsets",
            "types",
        ] {
            assert_eq!(s.arrays.get(a), Some(&11528), "{a} in {s:?}");
        }
        // Fluid, wall and rigid; the tank has no dummy layers (kind 2).
        assert_eq!(s.kinds, vec![0, 1, 3]);
    }
    let times: Vec<f64> = snaps.iter().map(|s| s.time).collect();
    assert!(times.windows(2).all(|w| w[1] > w[0]), "{times:?}");
}

#[test]
fn block_run_prints_the_counts_and_quiet_prints_no_progress() {
    let dir = Scratch::new("block");
    let (so, se) = harness_ok_with_stderr(
        dir.path(),
        &["block", "500", "--end-time", "0.003", "--quiet"],
    );
    assert!(
        so.contains("3308 particles = 2511 fluid + 100 rigid + 697 wall/dummy"),
        "{so}"
    );
    assert!(
        so.contains("impact peak at the block's bottom centre (gauge 0)"),
        "{so}"
    );
    assert_eq!(se, "", "--quiet shows no progress");
    // Default output folder out/<case>.
    let run = dir.path().join("out").join("block_500");
    assert_files(&run, &CASE_OUTPUTS);
    let snaps = check_vtk(&run.join("particles.pvd"));
    // The initial state and the final one (the interval is longer than the run).
    assert_eq!(snaps.len(), 2, "{snaps:?}");
    assert_eq!(snaps[0].points, 3308);
}

#[test]
fn block_all_fits_the_peak_against_density() {
    // Long enough for each block to enter the water (at about 0.14 s).
    let (dir, so) = run_in_scratch(
        "block-all",
        "block all --end-time 0.17 --output-interval 1 --out all",
    );
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("all/summary.json")).unwrap(),
    )
    .unwrap();
    let runs = summary["result"]["runs"].as_array().unwrap();
    let dens: Vec<f64> = runs
        .iter()
        .map(|r| r["density_kg_m3"].as_f64().unwrap())
        .collect();
    assert_eq!(dens, vec![500.0, 1000.0, 2000.0]);
    let peaks: Vec<f64> = runs
        .iter()
        .map(|r| r["impact_peak_pa"].as_f64().unwrap())
        .collect();
    // The paper's fig. 8: the impact pressure grows with the density.
    assert!(
        peaks[0] > 0.0 && peaks[0] < peaks[1] && peaks[1] < peaks[2],
        "{peaks:?}"
    );
    let r2 = summary["result"]["fit"]["r_squared"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&r2));
    assert!(so.contains("least-squares fit: P_peak ="), "{so}");
    assert!(so.contains(&format!("R^2 = {r2:.4}")), "{so}");
    for d in ["block_500", "block_1000", "block_2000"] {
        assert!(
            dir.path()
                .join("all")
                .join(d)
                .join("summary.json")
                .is_file(),
            "{d}"
        );
    }
    assert!(dir.path().join("all/peak_vs_density.svg").is_file());
}

#[test]
fn sweep_runs_cases_in_parallel_and_prints_the_table() {
    let (dir, so) = run_in_scratch(
        "sweep",
        "sweep plate --angles 0,2 --end-time 0.001 --jobs 2 --out sw",
    );
    assert!(
        so.contains("plate sweep: Cp = P_max / (0.5 rho U^2) against incident angle"),
        "{so}"
    );
    assert!(so.contains("trend check"), "{so}");
    assert!(so.contains("Cp(0) < Cp(1): not run"), "{so}");
    let csv = std::fs::read_to_string(dir.path().join("sw/cp_vs_angle.csv")).unwrap();
    assert_eq!(csv_cells(&csv, 0), vec!["0", "2"]);
    let wagner = csv_column(&csv, "wedge_point_peak_cp");
    assert_eq!(
        csv_cells(&csv, wagner).first(),
        Some(&"inf"),
        "Wagner's Cp(0) is infinite: {csv}"
    );
    assert!(
        std::fs::read_to_string(dir.path().join("sw/cp_vs_angle.svg"))
            .unwrap()
            .contains("Wagner")
    );
    for a in ["plate_0deg", "plate_2deg"] {
        assert!(
            dir.path()
                .join("sw")
                .join(a)
                .join("particles.pvd")
                .is_file(),
            "{a}"
        );
    }
    // Each case is deterministic: run alone, 2 deg gives the same bytes as
    // in the parallel sweep (time series and every particle of the last
    // snapshot).
    let out = harness(
        dir.path(),
        &words("plate 2 --end-time 0.001 --quiet --out single"),
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    // The same bits but for the run line (each run has its own id).
    let read = |p: &str| {
        let t = std::fs::read_to_string(dir.path().join(p)).unwrap();
        t.lines()
            .skip(1)
            .map(|l| format!("{l}\n"))
            .collect::<String>()
    };
    assert_eq!(read("single/gauges.csv"), read("sw/plate_2deg/gauges.csv"));
    let last = tree(&dir.path().join("single/vtk"))
        .into_iter()
        .rfind(|f| f.ends_with(".vtu"))
        .unwrap();
    assert_eq!(
        read(&format!("single/vtk/{last}")),
        read(&format!("sw/plate_2deg/vtk/{last}"))
    );
}

#[test]
fn list_shows_both_cases() {
    let dir = Scratch::new("list");
    let out = harness(dir.path(), &["list"]);
    let so = stdout(&out);
    assert_eq!(out.status.code(), Some(0));
    assert!(
        so.lines()
            .any(|l| l.trim_start().starts_with("block") && l.contains("section 4.1")),
        "{so}"
    );
    assert!(
        so.lines()
            .any(|l| l.trim_start().starts_with("plate") && l.contains("section 4.2")),
        "{so}"
    );
    assert!(tree(dir.path()).is_empty(), "list writes nothing");
}

/// A hand-written two-point collection in the harness's layout.
fn tiny_collection(dir: &Path, types: &str, offsets: &str) -> std::path::PathBuf {
    let vtu = format!(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"2\" NumberOfCells=\"2\">\n      <PointData>\n        <DataArray type=\"Float32\" Name=\"pressure\" format=\"ascii\">\n1.5\n-2e3\n        </DataArray>\n        <DataArray type=\"Int32\" Name=\"kind\" format=\"ascii\">\n3\n0\n        </DataArray>\n      </PointData>\n      <Points>\n        <DataArray type=\"Float32\" Name=\"position\" NumberOfComponents=\"3\" format=\"ascii\">\n0 1 0\n0.5 1 0\n        </DataArray>\n      </Points>\n      <Cells>\n        <DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n0 1\n        </DataArray>\n        <DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n{offsets}\n        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n{types}\n        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n"
    );
    std::fs::create_dir_all(dir.join("vtk")).unwrap();
    std::fs::write(dir.join("vtk/s0.vtu"), vtu).unwrap();
    let pvd = dir.join("p.pvd");
    std::fs::write(
        &pvd,
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\">\n  <Collection>\n    <DataSet timestep=\"0.25\" group=\"\" part=\"0\" file=\"vtk/s0.vtu\"/>\n  </Collection>\n</VTKFile>\n",
    )
    .unwrap();
    pvd
}

#[test]
fn check_vtk_reads_a_hand_written_collection() {
    let dir = Scratch::new("vtk-ok");
    let snaps = check_vtk(&tiny_collection(dir.path(), "1 1", "1 2"));
    let arrays = [
        ("connectivity", 2),
        ("kind", 2),
        ("offsets", 2),
        ("position", 2),
        ("pressure", 2),
        ("types", 2),
    ];
    assert_eq!(
        snaps,
        vec![Snapshot {
            time: 0.25,
            points: 2,
            cells: 2,
            arrays: arrays.iter().map(|(k, v)| (k.to_string(), *v)).collect(),
            kinds: vec![0, 3],
        }]
    );
}

#[test]
#[should_panic(expected = "types: not VTK_VERTEX")]
fn check_vtk_refuses_a_cell_that_is_no_vertex() {
    let dir = Scratch::new("vtk-types");
    check_vtk(&tiny_collection(dir.path(), "1 3", "1 2"));
}

#[test]
#[should_panic(expected = "offsets are not 1..=2")]
fn check_vtk_refuses_wrong_offsets() {
    let dir = Scratch::new("vtk-offsets");
    check_vtk(&tiny_collection(dir.path(), "1 1", "1 3"));
}
