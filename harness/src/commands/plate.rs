//! `harness plate`, `harness sweep plate` and `harness run` of a plate
//! file: check every case, build them, create the folders, run them on the
//! pool, then report each against the reference table and its like-for-like
//! reference, and a sweep's table.

use super::*;

/// The plate cases a command runs.
pub(super) struct PlateList<'a> {
    /// The angles (deg), in the order given.
    angles: &'a [f32],
    /// The cases' names are `{prefix}_{angle}deg`.
    prefix: &'a str,
    /// The group's folder (a sweep's), if the cases form one.
    group: Option<String>,
    /// Whether the angles came from the command line (the messages name
    /// the argument, not the case file's key).
    from_cli: bool,
    /// A sweep's shard: only its slice of the angles runs.
    shard: Option<Shard>,
}

impl<'a> PlateList<'a> {
    /// The plate at `angles`, named `{prefix}_{angle}deg`, no group.
    pub(super) fn one(angles: &'a [f32], prefix: &'a str, from_cli: bool) -> Self {
        PlateList {
            angles,
            prefix,
            group: None,
            from_cli,
            shard: None,
        }
    }
    /// `harness sweep plate`: the angles of the command line in the group
    /// `sweep_plate`, or the shard's slice of them.
    pub(super) fn sweep(angles: &'a [f32], shard: Option<Shard>) -> Self {
        PlateList {
            angles,
            prefix: "plate",
            group: Some("sweep_plate".to_string()),
            from_cli: true,
            shard,
        }
    }
}

/// Runs the plate cases of `list` (with a shard, only its slice of them).
/// Every case folder gets its `sweep_row.json`; a group (a sweep) run
/// whole also gets the sweep table in its folder, rendered from those rows.
pub(super) fn run_plates(
    cli: &Cli,
    cases: &Path,
    spec: &PlateSpec,
    list: PlateList<'_>,
) -> Result<(), HarnessError> {
    let PlateList {
        angles,
        prefix,
        group,
        from_cli,
        shard,
    } = list;
    let settings = cli.settings(spec.settings);
    // 1. Check every case of the list (a shard too: every shard refuses
    //    the same bad input).
    let mut cases_v = Vec::new();
    for a in angles {
        let case = spec.file.case_at(*a);
        check_plate_case(&spec.path, &spec.text, &case, from_cli)?;
        cases_v.push(case);
    }
    // A shard runs the angles at positions K, K+N, ... of the list.
    let picked: Vec<usize> = (0..angles.len())
        .filter(|&i| shard.is_none_or(|s| s.takes(i)))
        .collect();
    let run_angles: Vec<f32> = picked.iter().map(|&i| angles[i]).collect();
    let names: Vec<String> = run_angles
        .iter()
        .map(|a| format!("{prefix}_{}deg", angle_label(*a)))
        .collect();
    // 2. Build every case to run, then read the reference table.
    let (root, dirs) = out_dirs(cli, &names, &group);
    let mut jobs: Vec<Job> = Vec::new();
    let run_cases = cases_v
        .into_iter()
        .enumerate()
        .filter(|(i, _)| picked.contains(i))
        .map(|(_, c)| c);
    for ((case, name), dir) in run_cases.zip(&names).zip(&dirs) {
        jobs.push(job::prepare_plate(
            name.clone(),
            &spec.path,
            &spec.text,
            case,
            settings,
            dir.clone(),
        )?);
    }
    let reference = Reference::load(&cases.join("reference"))?;
    // The like-for-like reference of each case (it depends on the case
    // only): the reason in place of one the case does not allow.
    let likes: std::collections::BTreeMap<String, Result<PlateReference, String>> = jobs
        .iter()
        .filter_map(|j| match &j.case {
            job::JobCase::Plate(case) => Some((
                j.name.clone(),
                crate::analysis::wagner_plate::for_case(case).map_err(|e| e.to_string()),
            )),
            _ => None,
        })
        .collect();
    let like_of = |name: &str| -> Result<&PlateReference, &str> {
        match likes.get(name) {
            Some(Ok(l)) => Ok(l),
            Some(Err(e)) => Err(e.as_str()),
            None => Err("not computed"),
        }
    };
    if let (Some(s), true) = (shard, jobs.is_empty()) {
        say!(
            "harness: shard {s} of a sweep of {} angle(s): no angle falls to this shard; nothing to run, nothing written",
            angles.len()
        );
        return Ok(());
    }
    // 3. Only now create the output folders.
    create_dirs(&root, &dirs)?;
    let first = &jobs[0];
    say!(
        "harness: {} case(s) from {}: U = {} m/s, end time {} s, VTK snapshots every {} s",
        jobs.len(),
        shown(&spec.path),
        spec.file.plate.velocity_m_s,
        settings.end_time,
        settings.output_interval
    );
    if let Some(s) = shard {
        say!(
            "  shard {s}: {} of the sweep's {} angles ({} deg)",
            run_angles.len(),
            angles.len(),
            run_angles
                .iter()
                .map(|a| angle_label(*a))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    say!("  {}", counts_line(&first.built.counts, "plate"));
    for j in &jobs {
        if let job::JobCase::Plate(case) = &j.case {
            say!(
                "  {}: alpha = {} deg -> {}",
                j.name,
                case.angle_deg,
                shown(&j.out_dir)
            );
        }
    }
    let sweep_of = crate::analysis::sweep::sweep_of(
        &spec.path,
        &spec.text,
        settings.end_time,
        angles,
        &reference,
    );
    let row_of = |o: &Outcome| {
        report::as_plate(o)
            .map(|p| SweepRow::of(o, p, &reference, like_of(&o.name).ok(), &sweep_of, shard))
    };
    let mode = Mode::detect(cli.quiet);
    let results = job::execute(jobs, cli.threads(), mode);
    let total = results.len();
    let (ok, failed) = summarise(results, |o| {
        let p = report::as_plate(o)?;
        let (text, summary) = report::plate_report(o, p, &reference, like_of(&o.name));
        let row = row_of(o)?;
        Some((text, summary, vec![(ROW_FILE, row.to_json())]))
    })?;
    if let Some(root) = &root {
        if let Some(s) = shard {
            if !ok.is_empty() {
                for p in crate::report::sweep_table::remove_stale_table(root)? {
                    say!(
                        "  removed {} of an earlier run: it no longer describes the folder's cases",
                        shown(&p)
                    );
                }
            }
            say!(
                "\nshard {s}: no sweep table (it would be incomplete); once every shard has run: harness collect DIR... (the shards' --out folders)"
            );
        } else {
            let mut rows: Vec<SweepRow> = ok.iter().filter_map(row_of).collect();
            crate::analysis::sweep::sort_rows(&mut rows);
            if !rows.is_empty() {
                let text = crate::report::sweep_table::write_table(root, root, &rows)?;
                say!("\n{text}");
            }
        }
    }
    finish(failed, total)
}
