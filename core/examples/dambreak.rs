//! Development probe: dam break front vs Martin & Moyce.
use mps_core::cases::{build_dam_break, DamBreakCase};
use mps_core::{Kind, PlateSolver};
fn main() {
    let scale: u32 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(move || {
            let mut s: Box<PlateSolver> = Box::new(PlateSolver::new());
            let mut c = DamBreakCase::standard();
            c.width *= scale;
            c.config.l0 /= scale as f32;
            let counts = build_dam_break(&mut s, &c).unwrap();
            println!("{counts:?}");
            let a = c.a();
            let g = 9.81f32;
            let tscale = (2.0 * g / a).sqrt();
            let mut next = 0.25f32;
            while s.time() * tscale < 3.2 {
                s.step().unwrap();
                if s.time() * tscale >= next {
                    let p = s.particles();
                    let mut z = 0.0f32;
                    for i in 0..s.len() {
                        if p.kind[i] == Kind::Fluid && s.is_active(i) && p.y[i] < 2.0 * c.config.l0
                        {
                            z = z.max(p.x[i]);
                        }
                    }
                    println!(
                        "T={:.3} Z={:.3}",
                        s.time() * tscale,
                        (z + 0.5 * c.config.l0) / a
                    );
                    next += 0.25;
                }
            }
        })
        .unwrap()
        .join()
        .unwrap();
}
