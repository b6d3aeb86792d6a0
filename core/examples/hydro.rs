//! Development probe: still water, parameters from the environment.
use mps_core::cases::{add_tank, Tank};
use mps_core::{Config, Domain, Kind, Solver};
type Small = Solver<1400, { 1400 * 56 }>;
fn env(k: &str, d: f32) -> f32 {
    std::env::var(k)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(d)
}
fn main() {
    std::thread::Builder::new().stack_size(256 << 20).spawn(|| {
        let mut s: Box<Small> = Box::new(Small::new());
        let mut cfg = Config { l0: 0.01, dt_max: env("DT", 1e-3), domain: Domain { xmin: -0.055, ymin: -0.035, xmax: 0.245, ymax: 0.40 }, ..Config::default() };
        cfg.re_small = env("RES", 2.1); cfg.re_lap = env("REL", 4.0); cfg.beta = env("BETA", 0.97);
        cfg.relaxation = env("GAMMA", 0.2); cfg.compressibility = env("ALPHA", 4.5e-10); cfg.nu = env("NU", 0.0);
        cfg.courant = env("C", 0.2); if env("SRC", 0.0) == 1.0 { cfg.source = mps_core::config::Source::Mixed; }
        if env("COL", 1.0) == 0.0 { cfg.collision = None; }
        s.reset(cfg).unwrap();
        s.add_rect(Kind::Fluid, 0.0, 0.0, 20, 20).unwrap();
        add_tank(&mut s, &Tank { inner_width: 20, side_height: 30, wall_layers: 1, dummy_layers: 2 }).unwrap();
        let mut k = 0;
        let mut vm_late = 0.0f32; let mut psum = 0.0f64; let mut pc = 0;
        while s.time() < 3.0 {
            let r = s.step().unwrap(); k += 1;
            let p = s.particles();
            let (mut vmax, mut at) = (0.0f32, 0);
            for i in 0..400 { let v = (p.u[i]*p.u[i]+p.v[i]*p.v[i]).sqrt(); if v > vmax { vmax = v; at = i; } }
            if r.time > 1.0 { vm_late = vm_late.max(vmax); }
            if r.time > 2.0 { for i in 0..400 { if p.y[i] < 0.005 { psum += p.p[i] as f64; pc += 1; } } }
            let mut ke=0.0f32; let mut n5=0; for i in 0..400 { let v2=p.u[i]*p.u[i]+p.v[i]*p.v[i]; ke+=v2; if v2.sqrt()>0.07 {n5+=1;} } let vrms=(ke/400.0).sqrt();
            if k % 250 == 0 { println!("vrms={:.4} n>0.07={} t={:.2} dt={:.1e} it={} surf={} vmax={:.3} at ({:.3},{:.3}) surf?{} p0={:.0}", vrms, n5, r.time, r.dt, r.iterations, r.surface, vmax, p.x[at], p.y[at], s.is_surface(at), p.p[10]); }
        }
        println!("vmax_late={:.4} pbottom={:.1} (ref 1863.9)", vm_late, psum / pc as f64);
    }).unwrap().join().unwrap();
}
