//! Development lab for the impact-physics work: runs one test case with
//! configuration overrides and prints one line of measurements.
//!
//! `cargo run --release -p harness --example lab -- TEST [key=value ...]`
//! with TEST one of `still`, `plate:ANGLE`, `dambreak`, `block:DENSITY`.
use mps_core::cases::*;
use mps_core::config::{Collision, GradientForm, PpeOperator, Source, SurfaceTest};
use mps_core::{Config, Kind, PlateSolver, StepReport};

/// The divergence source with `s`'s relaxation (and its relaxation time, or
/// the default one).
fn divergence(s: Source) -> Source {
    let t = match s {
        Source::Divergence { density_time, .. } => density_time,
        _ => Config::default().pressure.source.density_time(),
    };
    Source::Divergence {
        relaxation: s.relaxation(),
        density_time: t,
    }
}

fn apply(cfg: &mut Config, kv: &[(String, String)], extra: &mut Vec<(String, String)>) {
    for (k, v) in kv {
        let f = || v.parse::<f32>().unwrap();
        match k.as_str() {
            "gradient" => {
                cfg.pressure.gradient = match v.as_str() {
                    "printed" => GradientForm::Printed,
                    "stabilised" => GradientForm::Stabilised,
                    "pairwise" => GradientForm::Pairwise,
                    _ => panic!("gradient {v}"),
                }
            }
            "source" => {
                let relaxation = cfg.pressure.source.relaxation();
                cfg.pressure.source = match v.as_str() {
                    "density" => Source::Density { relaxation },
                    "mixed" => Source::Mixed { relaxation },
                    "div" => divergence(cfg.pressure.source),
                    _ => panic!("source {v}"),
                }
            }
            "gamma" => cfg.pressure.source.set_relaxation(f()),
            "op" => {
                cfg.pressure.operator = if v == "lap" {
                    PpeOperator::Laplacian
                } else {
                    PpeOperator::Projection { blend: f() }
                }
            }
            "proj" => {
                // The energy-consistent scheme: pairwise gradient, divergence
                // source, projection operator with blend v.
                cfg.pressure.gradient = GradientForm::Pairwise;
                cfg.pressure.source = divergence(cfg.pressure.source);
                cfg.pressure.operator = PpeOperator::Projection { blend: f() };
            }
            "alpha" => cfg.pressure.compressibility = f(),
            "collision" => {
                if v == "off" {
                    cfg.collision = None
                } else {
                    cfg.collision = Some(Collision {
                        distance: 0.5,
                        restitution: f(),
                    })
                }
            }
            "beta" => cfg.surface.beta = f(),
            "surface" => {
                cfg.surface.test = if v == "nd" {
                    SurfaceTest::NumberDensity
                } else {
                    SurfaceTest::Distribution { threshold: f() }
                }
            }
            "re_small" => cfg.kernel.re_small = f(),
            "re_lap" => cfg.kernel.re_lap = f(),
            "courant" => cfg.time.courant = f(),
            "dtmax" => cfg.time.dt_max = f(),
            "nu" => cfg.physics.nu = f(),
            "clamp" => cfg.pressure.clamp_negative = v == "on",
            "tol" => cfg.linear_solver.tolerance = f(),
            "wallsurf" => cfg.surface.wall_surface = v == "on",
            "cbody" => cfg.time.body_courant = f(),
            "tdens" => cfg.pressure.source.set_density_time(f()),
            "shift" => cfg.shifting = Some(mps_core::config::Shifting { coefficient: f() }),
            _ => extra.push((k.clone(), v.clone())),
        }
    }
}

fn get(extra: &[(String, String)], k: &str) -> Option<f64> {
    extra
        .iter()
        .find(|(a, _)| a == k)
        .map(|(_, v)| v.parse().unwrap())
}

type S = PlateSolver;

fn fluid_speeds<const N: usize, const M: usize>(s: &mps_core::Solver<N, M>) -> (f64, f64) {
    let p = s.particles();
    let (mut sum, mut n, mut mx) = (0.0f64, 0usize, 0.0f64);
    for i in 0..s.len() {
        if p.kind[i] == Kind::Fluid && s.is_active(i) {
            let v2 = (p.u[i] as f64).powi(2) + (p.v[i] as f64).powi(2);
            sum += v2;
            n += 1;
            mx = mx.max(v2);
        }
    }
    ((sum / n.max(1) as f64).sqrt(), mx.sqrt())
}

fn run_loop<const N: usize, const M: usize>(
    s: &mut mps_core::Solver<N, M>,
    end: f64,
    mut each: impl FnMut(&mps_core::Solver<N, M>, &StepReport),
) -> Result<(), String> {
    while (s.time() as f64) < end {
        match s.step() {
            Ok(r) => each(s, &r),
            Err(e) => return Err(format!("FAIL at t={:.5}: {e}", s.time())),
        }
    }
    Ok(())
}

/// `dump=T`: at the step nearest time `T`, every particle (`x,y,u,v,p,kind,surf`)
/// to `/tmp/dump.csv`.
fn dump_at<const N: usize, const M: usize>(
    s: &mps_core::Solver<N, M>,
    r: &StepReport,
    at: Option<f64>,
) {
    let Some(td) = at else { return };
    if (r.time as f64 - td).abs() < 0.5 * r.dt as f64 {
        let p = s.particles();
        let mut o = String::from("x,y,u,v,p,kind,surf\n");
        for i in 0..s.len() {
            o += &format!(
                "{},{},{},{},{},{},{}\n",
                p.x[i],
                p.y[i],
                p.u[i],
                p.v[i],
                p.p[i],
                p.kind[i] as u8,
                s.is_surface(i) as u8
            );
        }
        std::fs::write("/tmp/dump.csv", o).unwrap();
    }
}

/// The overrides `kv` applied to a case's configuration `c` and its tank's
/// `wall` and `dummy` layers (`layers=1`: the dummy layers become wall
/// layers, and walls are not surface-tested); returns the keys that are the
/// lab's own (`end`, `dump`, ...).
fn overrides(
    kv: &[(String, String)],
    c: &mut Config,
    wall: &mut u32,
    dummy: &mut u32,
) -> Vec<(String, String)> {
    let mut extra = vec![];
    apply(c, kv, &mut extra);
    if get(&extra, "layers").is_some() {
        *wall += *dummy;
        *dummy = 0;
        c.surface.wall_surface = false;
    }
    extra
}

fn still(kv: &[(String, String)]) {
    let mut c = HydrostaticCase::standard();
    c.config.kernel.re_small = 2.1;
    c.config.kernel.re_lap = 4.0;
    c.config.physics.nu = 0.0;
    let extra = overrides(kv, &mut c.config, &mut c.wall_layers, &mut c.dummy_layers);
    if let Some(d) = get(&extra, "dummies") {
        // The paper's tank: one wall layer and dummies behind it.
        let n = c.wall_layers + c.dummy_layers;
        c.wall_layers = n - d as u32;
        c.dummy_layers = d as u32;
    }
    // `preset=printed` or `preset=legacy`: that configuration at this
    // spacing and largest step.
    for (name, preset) in [("printed", Config::printed()), ("legacy", Config::legacy())] {
        if extra.iter().any(|(k, v)| k == "preset" && v == name) {
            let (l0, dt_max) = (c.config.kernel.l0, c.config.time.dt_max);
            c.config = {
                let mut c = preset;
                c.kernel.l0 = l0;
                c.time.dt_max = dt_max;
                c
            };
        }
    }
    let end = get(&extra, "end").unwrap_or(3.0);
    let mut s: Box<S> = Box::new(S::new());
    build_hydrostatic(&mut s, &c).unwrap();
    let l0 = c.config.kernel.l0 as f64;
    let h = c.head(0) as f64;
    let g = 9.81f64;
    let sgh = (g * h).sqrt();
    let e0 = s.energy();
    let (mut psum, mut pn) = (0.0f64, 0usize);
    let (mut rms_sum, mut rms_n, mut vmax_all, mut vmax_late, mut rms_max_late) =
        (0.0f64, 0usize, 0.0f64, 0.0f64, 0.0f64);
    let mut exc_max = f64::NEG_INFINITY;
    let mut steps = 0;
    let trace = get(&extra, "trace");
    let dump = get(&extra, "dump");
    let mut worst = String::new();
    let mut pstep: Vec<f64> = vec![];
    let mut prow = vec![(0.0f64, 0usize); 25];
    let res = run_loop(&mut s, end, |s, r| {
        steps = r.step;
        let (rms, mx) = fluid_speeds(s);
        dump_at(s, r, dump);
        if mx > vmax_all {
            let p = s.particles();
            let k = (0..s.len())
                .filter(|&i| p.kind[i] == Kind::Fluid && s.is_active(i))
                .max_by(|&a, &b| {
                    (p.u[a].hypot(p.v[a]))
                        .partial_cmp(&p.u[b].hypot(p.v[b]))
                        .unwrap()
                })
                .unwrap();
            worst = format!(
                "t={:.3} at ({:.3},{:.3}) surf={} v={:.3}",
                r.time,
                p.x[k],
                p.y[k],
                s.is_surface(k),
                mx
            );
        }
        if let Some(every) = trace {
            if r.step % every as u32 == 0 {
                let p = s.particles();
                let (mut ps, mut pn) = (0.0f64, 0);
                for i in 0..s.len() {
                    if p.kind[i] == Kind::Fluid && s.is_active(i) && (p.y[i] as f64) < 0.5 * l0 {
                        ps += p.p[i] as f64;
                        pn += 1;
                    }
                }
                println!(
                    "  t={:.4} dt={:.2e} it={} surf={} rms={:.4} vmax={:.4} pbot={:.1} ke={:.4}",
                    r.time,
                    r.dt,
                    r.iterations,
                    r.surface,
                    rms,
                    mx,
                    ps / pn.max(1) as f64,
                    s.energy().fluid_kinetic
                );
            }
        }
        vmax_all = vmax_all.max(mx);
        let t = r.time as f64;
        if t > 1.0 {
            vmax_late = vmax_late.max(mx);
            rms_sum += rms;
            rms_n += 1;
            rms_max_late = rms_max_late.max(rms);
        }
        if t > end - 1.0 {
            let p = s.particles();
            let (mut a, mut b) = (0.0f64, 0usize);
            for i in 0..s.len() {
                if p.kind[i] == Kind::Fluid && s.is_active(i) && (p.y[i] as f64) < 0.5 * l0 {
                    psum += p.p[i] as f64;
                    pn += 1;
                    a += p.p[i] as f64;
                    b += 1;
                }
            }
            let m = a / b.max(1) as f64;
            pstep.push(m);
            for i in 0..s.len() {
                if s.is_active(i) && p.kind[i] != Kind::Dummy && p.x[i] > 0.0 && p.x[i] < 0.19 {
                    let j = ((p.y[i] as f64 / l0).round() + 1.0) as usize;
                    if j < 25 {
                        prow[j].0 += p.p[i] as f64;
                        prow[j].1 += 1;
                    }
                }
            }
        }
        exc_max = exc_max.max(s.energy().excess_over(&e0));
    });
    let pref = 1000.0 * g * h;
    if get(&extra, "profile").is_some() {
        let rows = &prow;
        for (j, r) in rows.iter().enumerate() {
            if r.1 > 0 {
                let head = (h / l0) - (j as f64 - 1.0);
                println!(
                    "  row {:>3}: p={:8.1} ref={:8.1} ratio={:.4}",
                    j as i64 - 1,
                    r.0 / r.1 as f64,
                    1000.0 * g * head * l0,
                    r.0 / r.1 as f64 / (1000.0 * g * head * l0)
                );
            }
        }
    }
    println!(
        "still: {} steps={} bottom={:+.2}% rms(t>1)={:.2}% rms_max(t>1)={:.2}% vmax(all)={:.1}% vmax(t>1)={:.1}% excess_max={:.3e} J/m E0={:.3}",
        res.err().unwrap_or_else(|| "ok".into()),
        steps,
        100.0 * (psum / pn.max(1) as f64 - pref) / pref,
        100.0 * rms_sum / rms_n.max(1) as f64 / sgh,
        100.0 * rms_max_late / sgh,
        100.0 * vmax_all / sgh,
        100.0 * vmax_late / sgh,
        exc_max,
        e0.total()
    );
    let pm = pstep.iter().sum::<f64>() / pstep.len().max(1) as f64;
    let psd =
        (pstep.iter().map(|v| (v - pm).powi(2)).sum::<f64>() / pstep.len().max(1) as f64).sqrt();
    println!("  fastest: {worst}; bottom-row mean over the last second {pm:.1} Pa, its step-to-step sd {:.1}%", 100.0 * psd / pm);
}

fn plate(angle: f32, kv: &[(String, String)]) {
    let mut extra = vec![];
    let mut cfg = mps_core::Config::default();
    apply(&mut cfg, kv, &mut extra);
    match get(&extra, "refine") {
        Some(f) if f > 1.6 => plate_n::<48000, { 48000 * 56 }>(angle, kv, f),
        Some(f) if f > 1.0 => plate_n::<24000, { 24000 * 56 }>(angle, kv, f),
        _ => plate_n::<11532, { 11532 * 56 }>(angle, kv, 1.0),
    }
}

fn plate_n<const N: usize, const M: usize>(angle: f32, kv: &[(String, String)], refine: f64) {
    let mut c = PlateCase::paper(angle);
    if refine > 1.0 {
        c = harness::analysis::converge::scale_plate(
            &c,
            &harness::analysis::converge::Variant {
                label: "r",
                factor: refine,
                courant_div: 1.0,
            },
        );
    }
    let extra = overrides(
        kv,
        &mut c.config,
        &mut c.tank.wall_layers,
        &mut c.tank.dummy_layers,
    );
    if let Some(g) = get(&extra, "gap") {
        c.gap = g as f32;
    }
    let end = get(&extra, "end").unwrap_or(0.045);
    let window = get(&extra, "window").unwrap_or(0.002);
    let mut s: Box<mps_core::Solver<N, M>> = Box::new(mps_core::Solver::new());
    build_plate(&mut s, &c).unwrap();
    let e0 = s.energy();
    let hy = (c.plate_ny as f32 - 1.0) * 0.5 * c.config.kernel.l0;
    // History: t, dt, gauges, fy, ke
    let mut hist: Vec<(f64, f64, [f64; 3], f64, f64)> = vec![];
    let (mut vmax, mut kemax, mut exc_max) = (0.0f64, 0.0f64, f64::NEG_INFINITY);
    let mut best = (0.0f32, 0.0f64, 0.0f32, 0.0f32); // p, t, u, v of nearest
    let mut steps = 0;
    let mut min_dt = f64::INFINITY;
    let dump = get(&extra, "dump");
    let res = run_loop(&mut s, end, |s, r| {
        steps = r.step;
        dump_at(s, r, dump);
        min_dt = min_dt.min(r.dt as f64);
        let g = s.gauges();
        let gv = [g[0].value as f64, g[1].value as f64, g[2].value as f64];
        let b = s.bodies()[0];
        let en = s.energy();
        hist.push((
            r.time as f64,
            r.dt as f64,
            gv,
            b.fy as f64,
            en.fluid_kinetic,
        ));
        let (_, mx) = fluid_speeds(s);
        vmax = vmax.max(mx);
        kemax = kemax.max(en.fluid_kinetic);
        exc_max = exc_max.max(en.excess_over(&e0));
        let pk = gv.iter().cloned().fold(0.0, f64::max) as f32;
        if pk > best.0 {
            // nearest fluid particle to the bottom centre
            let (sa, ca) = (b.angle.sin(), b.angle.cos());
            let bx = b.cx + sa * hy;
            let by = b.cy - ca * hy;
            let p = s.particles();
            let mut dmin = f32::INFINITY;
            let mut k = 0;
            for i in 0..s.len() {
                if p.kind[i] == Kind::Fluid && s.is_active(i) {
                    let d = (p.x[i] - bx).powi(2) + (p.y[i] - by).powi(2);
                    if d < dmin {
                        dmin = d;
                        k = i;
                    }
                }
            }
            best = (pk, r.time as f64, p.u[k], p.v[k]);
        }
    });
    let en = s.energy();
    // Contact: the first step whose plate force exceeds 5 % of its largest.
    let fmax = hist.iter().map(|h| h.3).fold(0.0, f64::max);
    let tc = hist
        .iter()
        .find(|h| h.3 > 0.05 * fmax)
        .map(|h| h.0 - h.1)
        .unwrap_or(f64::NAN);
    let integ = |w: f64| {
        let mut imp = [0.0f64; 3];
        let mut fimp = 0.0f64;
        for h in &hist {
            if h.0 - h.1 >= tc - 1e-12 && h.0 <= tc + w + 1e-12 {
                for (v, g) in imp.iter_mut().zip(h.2) {
                    *v += g * h.1;
                }
                fimp += h.3 * h.1;
            }
        }
        (imp, fimp)
    };
    let (imp, fimp) = integ(window);
    {
        // Geometric contact: the plate's bottom face reaches the still-water
        // surface (top row + l0/2): travel = gap.
        let l0 = c.config.kernel.l0 as f64;
        let u = c.velocity as f64;
        let t0 = c.gap as f64 / u;
        let (a, b, e) = (t0 - l0 / u, t0 + 2.0 * l0 / u, t0 + 4.0 * l0 / u);
        let mean = |k: usize, lo: f64, hi: f64| {
            let (mut s, mut w) = (0.0, 0.0);
            for h in &hist {
                if h.0 > lo && h.0 <= hi {
                    let v = if k < 3 { h.2[k] } else { h.3 };
                    s += v * h.1;
                    w += h.1;
                }
            }
            (s, w)
        };
        let mut out = vec![];
        for k in 0..4 {
            let (s_imp, _) = mean(k, a, b);
            let (s_base, w_base) = mean(k, b, e);
            let base = s_base / w_base.max(1e-12);
            out.push((s_imp - base * (b - a), base));
        }
        println!("  pulse impulse [t0-l0/U, t0+2l0/U] above the plateau of the next 2 l0/U: gauges {:.2}/{:.2}/{:.2} Pa s (plateaus {:.0}/{:.0}/{:.0} Pa), plate {:.3} N s/m (plateau {:.1} N/m)", out[0].0, out[1].0, out[2].0, out[0].1, out[1].1, out[2].1, out[3].0, out[3].1);
    }
    let (_, f1) = integ(0.001);
    let (i3, f3) = integ(0.003);
    println!(
        "  F impulse over 1/2/3 ms: {f1:.3}/{fimp:.3}/{f3:.3} N s/m; centre over 3 ms {:.2}",
        i3[1]
    );
    let g = s.gauges();
    let q = 0.5 * 1000.0 * c.velocity as f64 * c.velocity as f64;
    println!(
        "plate{angle}: {} steps={} tc={:.5} peaks(Pa)={:.0}/{:.0}/{:.0} Cp={:.1}/{:.1}/{:.1} imp[{:.1}ms](Pa s)={:.2}/{:.2}/{:.2} F_imp={:.4} N s/m vmax={:.2} KEmax={:.3} W_plate={:.3} excess_max={:.3} dtmin={:.2e} nearest(u,v)=({:.3},{:.3})@{:.5}",
        res.err().unwrap_or_else(|| "ok".into()),
        steps,
        tc,
        g[0].max, g[1].max, g[2].max,
        g[0].max as f64 / q, g[1].max as f64 / q, g[2].max as f64 / q,
        window * 1e3,
        imp[0], imp[1], imp[2],
        fimp,
        vmax,
        kemax,
        en.work.forced,
        exc_max,
        min_dt,
        best.2, best.3, best.1
    );
    if get(&extra, "trace").is_some() {
        for h in &hist {
            if h.0 > tc - 0.001 && h.0 < tc + 0.006 {
                println!(
                    "  t={:.5} dt={:.2e} g={:.0}/{:.0}/{:.0} fy={:.1} ke={:.4}",
                    h.0, h.1, h.2[0], h.2[1], h.2[2], h.3, h.4
                );
            }
        }
    }
}

fn mm() -> Vec<(f64, f64)> {
    let t = std::fs::read_to_string("cases/reference/dambreak_martin_moyce.csv").unwrap();
    t.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('T'))
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            (v[0].parse().unwrap(), v[1].parse().unwrap())
        })
        .collect()
}

fn dambreak(kv: &[(String, String)]) {
    let mut c = DamBreakCase::standard();
    let extra = overrides(kv, &mut c.config, &mut c.wall_layers, &mut c.dummy_layers);
    if let Some(w) = get(&extra, "width") {
        c.width = w as u32;
        c.config.kernel.l0 = 0.1 / w as f32;
    }
    let a = c.a() as f64;
    let k = (2.0 * 9.81 / a).sqrt();
    let end = get(&extra, "end").unwrap_or(3.2 / k);
    let mut s: Box<S> = Box::new(S::new());
    build_dam_break(&mut s, &c).unwrap();
    let l0 = c.config.kernel.l0;
    let e0 = s.energy();
    let mut front = vec![];
    let mut exc_max = f64::NEG_INFINITY;
    let mut vmax = 0.0f64;
    let res = run_loop(&mut s, end, |s, r| {
        let p = s.particles();
        let mut xm = f32::NEG_INFINITY;
        for i in 0..s.len() {
            if p.kind[i] == Kind::Fluid && s.is_active(i) && p.y[i] < l0 {
                xm = xm.max(p.x[i]);
            }
        }
        front.push((r.time as f64 * k, (xm + 0.5 * l0) as f64 / a));
        exc_max = exc_max.max(s.energy().excess_over(&e0));
        vmax = vmax.max(fluid_speeds(s).1);
    });
    let data = mm();
    let (mut s2, mut n, mut mean) = (0.0, 0, 0.0);
    for &(t, z) in data.iter().filter(|d| d.0 <= 3.0) {
        let kk = front.partition_point(|p| p.0 < t);
        if kk == 0 || kk >= front.len() {
            continue;
        }
        let (p0, p1) = (front[kk - 1], front[kk]);
        let zs = p0.1 + (p1.1 - p0.1) * (t - p0.0) / (p1.0 - p0.0);
        s2 += ((zs - z) / z).powi(2);
        mean += (zs - z) / z;
        n += 1;
    }
    let e = s.energy();
    println!(
        "dambreak: {} steps={} rms={:.1}% bias={:+.1}% vmax={:.2} excess_max={:.4} J/m (E0={:.3}, KE_end={:.3}, W_p={:.3}, W_c={:.3})",
        res.err().unwrap_or_else(|| "ok".into()),
        s.steps(),
        100.0 * (s2 / n.max(1) as f64).sqrt(),
        100.0 * mean / n.max(1) as f64,
        vmax,
        exc_max,
        e0.total(),
        e.fluid_kinetic,
        e.work.pressure,
        e.work.collision
    );
}

fn block(density: f32, kv: &[(String, String)]) {
    let mut c = BlockCase::paper(density);
    let extra = overrides(
        kv,
        &mut c.config,
        &mut c.tank.wall_layers,
        &mut c.tank.dummy_layers,
    );
    let end = get(&extra, "end").unwrap_or(3.0);
    let mut s: Box<S> = Box::new(S::new());
    build_block(&mut s, &c).unwrap();
    let e0 = s.energy();
    let mut exc_max = f64::NEG_INFINITY;
    let mut marks = vec![];
    let mut next = 0.5;
    let mut peak = 0.0f32;
    let mut ymin = f32::INFINITY;
    let res = run_loop(&mut s, end, |s, r| {
        exc_max = exc_max.max(s.energy().excess_over(&e0));
        let b = s.bodies()[0];
        ymin = ymin.min(b.cy);
        peak = peak.max(s.gauges()[0].value);
        if r.time as f64 >= next {
            marks.push(format!(
                "t={:.1}:y={:.3},a={:.1}",
                r.time,
                b.cy,
                b.angle.to_degrees()
            ));
            next += 0.5;
        }
    });
    let b = s.bodies()[0];
    println!(
        "block{density}: {} steps={} peak={:.0} ymin={:.3} end y={:.4} angle={:.2}deg excess_max={:.4} [{}]",
        res.err().unwrap_or_else(|| "ok".into()),
        s.steps(),
        peak,
        ymin,
        b.cy,
        b.angle.to_degrees(),
        exc_max,
        marks.join(" ")
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let test = args[0].clone();
    let kv: Vec<(String, String)> = args[1..]
        .iter()
        .map(|a| {
            let (k, v) = a.split_once('=').expect("key=value");
            (k.to_string(), v.to_string())
        })
        .collect();
    std::thread::Builder::new()
        .stack_size(512 << 20)
        .spawn(move || {
            if test == "still" {
                still(&kv)
            } else if test == "dambreak" {
                dambreak(&kv)
            } else if let Some(a) = test.strip_prefix("plate:") {
                plate(a.parse().unwrap(), &kv)
            } else if let Some(d) = test.strip_prefix("block:") {
                block(d.parse().unwrap(), &kv)
            } else {
                panic!("unknown test {test}")
            }
        })
        .unwrap()
        .join()
        .unwrap();
}
