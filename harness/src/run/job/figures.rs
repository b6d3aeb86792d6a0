//! The figures of a run: the snapshot pictures written beside its outputs.

use super::*;

/// Writes the run's snapshot figures into `out/snapshots/`; returns their
/// final paths (under `final_dir`).
pub(crate) fn write_figures(
    job: &str,
    tracker: &Tracker,
    frames: &FrameLog,
    peak: Option<&(f32, Frame)>,
    out: &Path,
    final_dir: &Path,
) -> Result<Vec<PathBuf>, HarnessError> {
    let dir = out.join("snapshots");
    std::fs::create_dir_all(&dir)
        .map_err(|e| HarnessError::runtime(format!("{}: cannot create: {e}", dir.display())))?;
    let top = |fs: &[&Frame]| fs.iter().map(|f| f.p_max()).fold(0.0f32, f32::max);
    let mut files: Vec<(&str, Vec<u8>)> = Vec::new();
    match tracker {
        Tracker::Plate(t) => {
            let c = t.record.case();
            let q = crate::run::plate::dynamic_pressure(c);
            let (caption, peak_frame) = match peak {
                Some((p, f)) => (
                    format!(
                        "overall peak transducer reading {:.1} kPa, Cp = {:.2}",
                        p / 1000.0,
                        *p as f64 / q
                    ),
                    Some(f),
                ),
                None => (
                    "no pressure on the gauges yet: the last instant".to_string(),
                    None,
                ),
            };
            let Some(pf) = peak_frame.or(frames.frames.last()) else {
                return Ok(Vec::new());
            };
            // The scale's top: the peak transducer reading (what Cp is
            // made of); the one-particle spikes above it take the top colour.
            let p_top = match peak {
                Some((p, _)) => *p,
                None => top(&[pf]),
            };
            let title = format!(
                "{job}: the plate at {} deg entering at {} m/s, fluid pressure at the peak",
                c.angle_deg, c.velocity
            );
            let one = [Shown {
                frame: pf,
                caption: caption.clone(),
            }];
            files.push((
                "peak.svg",
                snapshot::panel_svg(&title, &one, p_top).into_bytes(),
            ));
            files.push((
                "peak.png",
                snapshot::frame_png(pf, p_top, 800).map_err(|e| {
                    HarnessError::runtime(format!("{job}: cannot encode peak.png: {e}"))
                })?,
            ));
            // The impact panel: instants around the peak (the peak frame
            // itself at 0), or spread over the run without one.
            let picked: Vec<(&Frame, String)> = match peak {
                Some((_, f)) => IMPACT_PANEL
                    .iter()
                    .filter_map(|&d| {
                        let fr = if d == 0.0 {
                            Some(f)
                        } else {
                            frames.nearest(f.time as f64 + d)
                        }?;
                        Some((fr, format!("peak {:+.0} ms", d * 1000.0)))
                    })
                    .collect(),
                None => frames
                    .spread(IMPACT_PANEL.len())
                    .into_iter()
                    .map(|f| (f, "no peak yet".to_string()))
                    .collect(),
            };
            let shown: Vec<Shown> = picked
                .iter()
                .map(|(f, c)| Shown {
                    frame: f,
                    caption: c.clone(),
                })
                .collect();
            let fs: Vec<&Frame> = picked.iter().map(|(f, _)| *f).collect();
            let title = format!("{job}: around the impact, fluid pressure on one scale");
            let scale = peak.map(|(p, _)| *p).unwrap_or_else(|| top(&fs));
            files.push((
                "impact.svg",
                snapshot::panel_svg(&title, &shown, scale).into_bytes(),
            ));
        }
        Tracker::Block(_, c) => {
            let fs = frames.spread(BLOCK_PANEL);
            let shown: Vec<Shown> = fs
                .iter()
                .enumerate()
                .map(|(k, f)| Shown {
                    frame: f,
                    caption: if k == 0 {
                        "release".into()
                    } else {
                        format!("instant {k}")
                    },
                })
                .collect();
            let title = format!(
                "{job}: the {} kg/m^3 block from release to the end of the run",
                c.density
            );
            files.push((
                "drop.svg",
                snapshot::panel_svg(&title, &shown, top(&fs)).into_bytes(),
            ));
        }
    }
    let mut paths = Vec::new();
    for (name, bytes) in files {
        write_file(&dir.join(name), &bytes)?;
        paths.push(final_dir.join("snapshots").join(name));
    }
    Ok(paths)
}
