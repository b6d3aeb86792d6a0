//! The runs the checks read: the case files they come from ([`Inputs`]),
//! their names ([`RunKey`]) and the finished runs ([`Runs`]).

use crate::analysis::dam_break::load_martin_moyce;
use crate::analysis::wagner_plate::{self, PlateReference};
use crate::casefile::{
    check_plate_case, dam_break_file, hydrostatic_file, plate_file, wedge_file, DamBreakSpec,
    HydrostaticSpec, PlateSpec, WedgeFile, WedgeSpec,
};
use crate::cli::Cli;
use crate::error::HarnessError;
use crate::run::validation::{
    run_dam_break, run_hydrostatic, run_plate, DamBreakRun, FrontRule, HydrostaticRun, PlateRun,
    Task,
};
use crate::run::wedge::{checked_case, instants_of, run_wedge, WedgeRun};
use std::cell::OnceCell;
use std::fmt::Write as _;
use std::path::Path;

use super::PLATE_SHORT_END;

/// A run that a check reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RunKey {
    /// Still water (`cases/hydrostatic.toml`).
    Hydrostatic,
    /// The dam break (`cases/dambreak.toml`).
    DamBreak,
    /// The plate at an incident angle (degrees; `cases/plate.toml`, to the
    /// short end time or `--end-time`).
    Plate(f32),
    /// The wedge at a deadrise angle (degrees; `cases/wedge.toml`).
    Wedge(f32),
}

/// A finished run.
pub enum Piece {
    /// Still water.
    Hydro(HydrostaticRun),
    /// The dam break.
    Dam(DamBreakRun),
    /// A plate.
    Plate(PlateRun),
    /// A wedge.
    Wedge(Box<WedgeRun>),
}

/// The case files of the checks and what they read besides: loaded and
/// checked before anything is written.
pub struct Inputs {
    /// `cases/hydrostatic.toml`.
    pub hydrostatic: HydrostaticSpec,
    /// `cases/dambreak.toml`.
    pub dam_break: DamBreakSpec,
    /// `cases/plate.toml`.
    pub plate: PlateSpec,
    /// `cases/wedge.toml`.
    pub wedge: WedgeSpec,
    /// Martin & Moyce's front, `(T, Z)` (`cases/reference/`).
    pub martin_moyce: Vec<(f64, f64)>,
    /// End time of the plate runs (s).
    pub plate_end: f64,
}

impl Inputs {
    /// Reads the case files of `cases`.
    pub fn load(cli: &Cli, cases: &Path) -> Result<Inputs, HarnessError> {
        Ok(Inputs {
            hydrostatic: hydrostatic_file(&cases.join("hydrostatic.toml"))?,
            dam_break: dam_break_file(&cases.join("dambreak.toml"))?,
            plate: plate_file(&cases.join("plate.toml"))?,
            wedge: wedge_file(&cases.join("wedge.toml"))?,
            martin_moyce: load_martin_moyce(&cases.join("reference"))?,
            plate_end: cli.end_time.unwrap_or(PLATE_SHORT_END),
        })
    }

    /// The run of `key`, checked (a wedge is also built once: a builder's
    /// error names the file's key).
    pub fn task(&self, key: RunKey) -> Result<Task<Piece>, HarnessError> {
        Ok(match key {
            RunKey::Hydrostatic => {
                let s = &self.hydrostatic;
                let (c, from, end) = (s.case, s.file.analysis.average_from_s, s.settings.end_time);
                Task::named("hydrostatic", end, 1.0, move |slot, name| {
                    run_hydrostatic(c, from, end, name, slot, None).map(Piece::Hydro)
                })
            }
            RunKey::DamBreak => {
                let s = &self.dam_break;
                let (c, rule, end) = (s.case, FrontRule::of(s), s.settings.end_time);
                Task::named("dambreak", end, 1.0, move |slot, name| {
                    run_dam_break(c, rule, end, name, slot, None, Default::default())
                        .map(Piece::Dam)
                })
            }
            RunKey::Plate(a) => {
                let s = &self.plate;
                let case = s.file.case_at(a);
                check_plate_case(&s.path, &s.text, &case, false)?;
                let end = self.plate_end;
                Task::named(format!("plate_{a}deg"), end, 10.0, move |slot, name| {
                    run_plate(case, end, name, slot).map(Piece::Plate)
                })
            }
            RunKey::Wedge(d) => {
                let (s, name) = (&self.wedge, format!("wedge_{d}deg"));
                let case = checked_case(s, d, false, &name)?;
                let end = s.file.settings(&case).end_time;
                let inst = instants_of(&s.file, &case);
                let a = s.file.analysis.average_fraction;
                let contact = WedgeFile::contact_time(&case);
                Task::named(name, end, 30.0, move |slot, name| {
                    run_wedge(case, contact, &inst, a, end, name, slot, None)
                        .map(|w| Piece::Wedge(Box::new(w)))
                })
            }
        })
    }

    /// The runs of `keys` in words, for the start line.
    pub fn describe(&self, keys: &[RunKey]) -> String {
        let angles = |f: fn(&RunKey) -> Option<f32>| -> Vec<String> {
            keys.iter().filter_map(f).map(|a| a.to_string()).collect()
        };
        let plates = angles(|k| {
            if let RunKey::Plate(a) = k {
                Some(*a)
            } else {
                None
            }
        });
        let wedges = angles(|k| {
            if let RunKey::Wedge(d) = k {
                Some(*d)
            } else {
                None
            }
        });
        let mut parts = Vec::new();
        if keys.contains(&RunKey::Hydrostatic) {
            parts.push(format!(
                "hydrostatic ({} s)",
                self.hydrostatic.settings.end_time
            ));
        }
        if keys.contains(&RunKey::DamBreak) {
            parts.push(format!(
                "dam break ({} s)",
                self.dam_break.settings.end_time
            ));
        }
        if !plates.is_empty() {
            parts.push(format!(
                "plate at {} deg ({} s each)",
                plates.join(", "),
                self.plate_end
            ));
        }
        if !wedges.is_empty() {
            parts.push(format!("wedge at {} deg", wedges.join(", ")));
        }
        parts.join(", ")
    }
}

/// The finished runs, by key, and the like-for-like reference of each
/// plate run, solved once when a check first asks for it.
pub struct Runs {
    items: Vec<(RunKey, Piece)>,
    references: Vec<(RunKey, OnceCell<Result<PlateReference, String>>)>,
}

fn missing(key: RunKey) -> HarnessError {
    HarnessError::runtime(format!("validate: the run {key:?} is missing"))
}

impl Runs {
    /// The runs, or the first run's error.
    pub fn new(
        results: impl Iterator<Item = Result<(RunKey, Piece), HarnessError>>,
    ) -> Result<Runs, HarnessError> {
        let items: Vec<(RunKey, Piece)> = results.collect::<Result<_, _>>()?;
        let references = items
            .iter()
            .filter(|(k, _)| matches!(k, RunKey::Plate(_)))
            .map(|(k, _)| (*k, OnceCell::new()))
            .collect();
        Ok(Runs { items, references })
    }

    /// How many runs.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    fn get(&self, key: RunKey) -> Result<&Piece, HarnessError> {
        self.items
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, p)| p)
            .ok_or_else(|| missing(key))
    }

    /// The still-water run.
    pub fn hydrostatic(&self) -> Result<&HydrostaticRun, HarnessError> {
        match self.get(RunKey::Hydrostatic)? {
            Piece::Hydro(h) => Ok(h),
            _ => Err(missing(RunKey::Hydrostatic)),
        }
    }

    /// The dam-break run.
    pub fn dam_break(&self) -> Result<&DamBreakRun, HarnessError> {
        match self.get(RunKey::DamBreak)? {
            Piece::Dam(d) => Ok(d),
            _ => Err(missing(RunKey::DamBreak)),
        }
    }

    /// The plate at `angle` (degrees).
    pub fn plate(&self, angle: f32) -> Result<&PlateRun, HarnessError> {
        match self.get(RunKey::Plate(angle))? {
            Piece::Plate(p) => Ok(p),
            _ => Err(missing(RunKey::Plate(angle))),
        }
    }

    /// The plates at `angles`, in that order.
    pub fn plates(&self, angles: &[f32]) -> Result<Vec<&PlateRun>, HarnessError> {
        angles.iter().map(|a| self.plate(*a)).collect()
    }

    /// The like-for-like reference of the plate at `angle` (degrees;
    /// [`wagner_plate::for_case`]), or why there is none.
    pub fn plate_reference(
        &self,
        angle: f32,
    ) -> Result<&Result<PlateReference, String>, HarnessError> {
        let run = self.plate(angle)?;
        let key = RunKey::Plate(angle);
        let (_, cell) = self
            .references
            .iter()
            .find(|(k, _)| *k == key)
            .ok_or_else(|| missing(key))?;
        Ok(cell.get_or_init(|| wagner_plate::for_case(&run.case).map_err(|e| e.to_string())))
    }

    /// The wedge at `deadrise` (degrees).
    pub fn wedge(&self, deadrise: f32) -> Result<&WedgeRun, HarnessError> {
        match self.get(RunKey::Wedge(deadrise))? {
            Piece::Wedge(w) => Ok(w),
            _ => Err(missing(RunKey::Wedge(deadrise))),
        }
    }

    /// The report's table of runs: particles, steps and wall time of each.
    pub fn table(&self) -> String {
        let mut t = String::new();
        let _ = writeln!(
            t,
            "| case | particles | steps | wall (s) |\n| --- | ---: | ---: | ---: |"
        );
        for (_, p) in &self.items {
            let (name, stats) = match p {
                Piece::Hydro(h) => ("hydrostatic".to_string(), &h.stats),
                Piece::Dam(d) => ("dam break".to_string(), &d.stats),
                Piece::Plate(p) => (format!("plate {} deg", p.case.angle_deg), &p.stats),
                Piece::Wedge(w) => (format!("wedge {} deg", w.case.deadrise_deg), &w.stats),
            };
            let _ = writeln!(
                t,
                "| {name} | {} | {} | {:.1} |",
                stats.counts.total(),
                stats.steps,
                stats.wall_seconds
            );
        }
        t
    }
}
