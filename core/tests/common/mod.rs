//! Shared helpers of the core's integration tests.
#![allow(dead_code)]

/// Runs `f` on a thread with a stack big enough for a solver by value.
pub fn big_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new()
        .stack_size(512 << 20)
        .spawn(f)
        .expect("spawn")
        .join()
        .expect("test thread panicked")
}

/// xorshift64* pseudo-random numbers (deterministic).
pub struct Rng(pub u64);
impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// The paper's plate case at a quarter of its resolution (`l0` = 2.5 mm,
/// 40 x 40 fluid in a 4-layer tank, a 24 x 2 plate: 6 cm x 5 mm) at
/// `angle_deg`, its lowest particles `gap` (m) above the water.
pub fn small_plate(angle_deg: f32, gap: f32) -> mps_core::cases::PlateCase {
    let mut c = mps_core::cases::PlateCase::paper_square(angle_deg);
    c.config.kernel.l0 = 0.0025;
    c.tank = mps_core::cases::Tank {
        inner_width: 40,
        side_height: 40,
        wall_layers: 4,
        dummy_layers: 0,
    };
    c.fluid_nx = 40;
    c.fluid_ny = 40;
    c.plate_nx = 24;
    c.plate_ny = 2;
    c.gap = gap;
    c
}
