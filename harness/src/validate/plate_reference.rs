//! The plate at 2-10 degrees: each gauge's transducer Cp against the
//! like-for-like reference ([`crate::analysis::wagner_plate`]); writes
//! `plate_cp_reference.csv` and `plate_cp_reference.svg`.

use super::{pass_fail, Check, Put, RunKey, Runs, Section, Verdict, PLATE_ANGLES};
use crate::analysis::reference::wagner_cp;
use crate::analysis::wagner_plate::{PlateReference, REFERENCE_NAME};
use crate::error::HarnessError;
use crate::output::plot;
use crate::run::validation::PlateRun;
use std::fmt::Write as _;

/// Tolerance of the plate's transducer Cp against the like-for-like
/// reference, each gauge, 2-10 degrees.
pub const PLATE_TOLERANCE: f64 = 0.15;

/// An angle check's section, from the plates at 0 degrees and
/// [`PLATE_ANGLES`] and their like-for-like references.
pub(super) type AngleSection =
    fn(&[&PlateRun], &[&Result<PlateReference, String>], &Put) -> Result<Section, HarnessError>;

/// The check: the plates of [`angle_runs`].
pub const CHECK: Check = Check::new(angle_runs, |_, runs, put| judge_angles(runs, put, section));

/// The plate runs of the angle checks: 0 degrees, then [`PLATE_ANGLES`].
pub(super) fn angle_runs() -> Vec<RunKey> {
    let mut keys = vec![RunKey::Plate(0.0)];
    keys.extend(PLATE_ANGLES.map(RunKey::Plate));
    keys
}

/// An angle check's judge: `section` of the plates of [`angle_runs`] and
/// the like-for-like reference of each (or why there is none).
pub(super) fn judge_angles(
    runs: &Runs,
    put: &Put,
    section: AngleSection,
) -> Result<Section, HarnessError> {
    let mut angles = vec![0.0f32];
    angles.extend_from_slice(&PLATE_ANGLES);
    let plates = runs.plates(&angles)?;
    let likes: Vec<_> = angles
        .iter()
        .map(|a| runs.plate_reference(*a))
        .collect::<Result<_, _>>()?;
    section(&plates, &likes, put)
}

/// What an angle check gathers of its gauges: every deviation within the
/// tolerance or not, the worst, and the MPS and reference values against
/// the angle, per gauge.
pub(super) struct GaugeTally {
    tolerance: f64,
    /// Every deviation within the tolerance.
    pub(super) all_ok: bool,
    /// The largest deviation in size, and where.
    worst: (f64, String),
    /// Per gauge, `(angle, MPS value)`.
    pub(super) mps: Vec<Vec<(f64, f64)>>,
    /// Per gauge, `(angle, reference value)`.
    pub(super) reference: Vec<Vec<(f64, f64)>>,
}

impl GaugeTally {
    /// Nothing gathered yet, of `gauges` gauges.
    pub(super) fn new(gauges: usize, tolerance: f64) -> GaugeTally {
        GaugeTally {
            tolerance,
            all_ok: true,
            worst: (0.0, String::new()),
            mps: vec![Vec::new(); gauges],
            reference: vec![Vec::new(); gauges],
        }
    }

    /// Gauge `k` at `a` degrees reads `mps` against `reference`: its
    /// relative deviation, which it gathers.
    pub(super) fn add(&mut self, a: f64, k: usize, mps: f64, reference: f64) -> f64 {
        let d = (mps - reference) / reference;
        self.all_ok &= d.abs() <= self.tolerance;
        if d.abs() > self.worst.0.abs() {
            self.worst = (d, format!("{a} deg gauge {k}"));
        }
        self.mps[k].push((a, mps));
        self.reference[k].push((a, reference));
        d
    }

    /// The worst deviation, for the summary.
    pub(super) fn largest(&self) -> String {
        format!(
            "largest deviation {:+.1} % ({})",
            100.0 * self.worst.0,
            self.worst.1
        )
    }
}

/// The plate's transducer Cp at 2-10 degrees against the like-for-like
/// reference, per gauge: summary row, report section, `plate_cp_reference.csv`
/// and `plate_cp_reference.svg`.
fn section(
    plates: &[&PlateRun],
    likes: &[&Result<PlateReference, String>],
    put: &Put,
) -> Result<Section, HarnessError> {
    let ng = plates.first().map(|p| p.gauges.len()).unwrap_or(0);
    let mut table = String::from("| alpha (deg) |");
    let mut rule = String::from("| ---: |");
    for g in 0..ng {
        let _ = write!(table, " gauge {g}: MPS / ref. / deviation |");
        rule.push_str(" --- |");
    }
    table.push_str(" wetting (ms) | wedge point peak (classic) |\n");
    let _ = writeln!(table, "{rule} ---: | ---: |");
    let mut csv = String::from("alpha_deg,gauge,local_x_m,cp_mps,t_peak_s,cp_reference,t_reference_s,deviation_percent,cp_reference_outer_only,cp_reference_half_space,wedge_point_peak_cp\n");
    let mut tally = GaugeTally::new(ng, PLATE_TOLERANCE);
    let mut overall = Vec::new();
    let mut missing = Vec::new();
    for (p, like) in plates.iter().zip(likes) {
        let a = p.case.angle_deg as f64;
        if !(a > 0.0) {
            continue;
        }
        let cps = p.gauge_cps();
        overall.push((a, p.cp()));
        let l = match like {
            Ok(l) => l,
            Err(e) => {
                missing.push(format!("{a} deg: {e}"));
                continue;
            }
        };
        let _ = write!(table, "| {a} |");
        for (k, cp) in cps.iter().enumerate() {
            let r = &l.gauges[k];
            let rc = r.cp.unwrap_or(f64::NAN);
            let d = tally.add(a, k, *cp, rc);
            let flag = if d.abs() > PLATE_TOLERANCE {
                " **beyond 15 %**"
            } else {
                ""
            };
            let _ = write!(table, " {cp:.1} / {rc:.1} / {:+.1} %{flag} |", 100.0 * d);
            let _ = writeln!(
                csv,
                "{a},{k},{},{cp},{},{rc},{},{},{},{},{}",
                r.local_x,
                p.readings[k].1,
                r.t_peak.unwrap_or(f64::NAN),
                100.0 * d,
                r.cp_outer.unwrap_or(f64::NAN),
                r.cp_half_space.unwrap_or(f64::NAN),
                wagner_cp(a)
            );
        }
        let _ = writeln!(
            table,
            " {:.2} | {:.1} |",
            1e3 * l.wetting_time,
            wagner_cp(a)
        );
    }
    let all_ok = tally.all_ok && missing.is_empty();
    put("plate_cp_reference.csv", csv)?;
    let label = |k: usize, what: &str| {
        let x = plates.first().map(|p| p.gauges[k].0).unwrap_or(0.0);
        format!("{what} gauge {k} (x = {x:+.3} m)")
    };
    put(
        "plate_cp_reference.svg",
        plot::cp_vs_angle(
            &overall,
            &(0..ng)
                .map(|k| (label(k, "MPS"), tally.mps[k].clone()))
                .collect::<Vec<_>>(),
            &(0..ng)
                .map(|k| (label(k, "reference,"), tally.reference[k].clone()))
                .collect::<Vec<_>>(),
            wagner_cp,
        )?,
    )?;
    let verdict = Verdict {
        what: "plate transducer Cp vs the one-sided Wagner plate read by the same transducer, 2-10 deg, every gauge".into(),
        measured: format!(
            "{}{}",
            tally.largest(),
            if missing.is_empty() { String::new() } else { format!("; no reference: {}", missing.join("; ")) }
        ),
        tolerance: format!("every gauge within {:.0} %", 100.0 * PLATE_TOLERANCE),
        pass: all_ok,
    };
    let mut body = String::new();
    let _ = writeln!(
        body,
        "## Plate Cp against the like-for-like reference, 2-10 degrees ({})\n\nCp = P_max / (0.5 rho U^2) of each gauge's transducer reading (the case file's face and time constant) against the {REFERENCE_NAME} (`harness::analysis::wagner_plate`: the linear theory of the one-sided entry, the contact point running up the plate at about 4U/(3 tan alpha), the jet-root inner solution matched to it, solved in the case's tank and averaged over the same face, through the same first-order filter). The theory leaves out terms of relative order 3 tan(alpha)/4 (2.6 % at 2 deg, 13 % at 10 deg), and it treats the plate as thin: the case's plate is `plate.ny` l0 thick, which by the load moves -L and the centre by -12 to +17 points of deviation and raises +L by 6-19 points (a 2 mm plate against the 5 mm one, 6-10 deg at l0/2: docs/impact-physics.md, \"The transducer reads the face's traction\"). Tolerance {:.0} % at every gauge; deviations beyond it are marked. Wagner's (1932) point peak of a symmetric wedge is shown for scale only: it is microns wide and no transducer reads it.\n\n{table}\n![Cp against the reference](plate_cp_reference.svg)\n",
        pass_fail(all_ok),
        100.0 * PLATE_TOLERANCE
    );
    Ok(Section {
        verdicts: vec![verdict],
        body,
    })
}
