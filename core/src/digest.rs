//! 64-bit digests of the particle state, for regression tests.
//!
//! FNV-1a over the bit patterns of the values in index order, so two states
//! have the same digest only if (with overwhelming probability) every value
//! is bit-identical.

/// FNV-1a 64-bit hasher.
#[derive(Clone, Copy, Debug)]
pub struct Fnv64(u64);

impl Fnv64 {
    /// A fresh hasher.
    pub const fn new() -> Self {
        Fnv64(0xcbf2_9ce4_8422_2325)
    }
    /// Feeds bytes.
    #[inline]
    pub fn bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 ^= x as u64;
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    /// Feeds a u32 (little endian).
    #[inline]
    pub fn u32(&mut self, v: u32) {
        self.bytes(&v.to_le_bytes());
    }
    /// Feeds the bit pattern of an f32.
    #[inline]
    pub fn f32(&mut self, v: f32) {
        self.u32(v.to_bits());
    }
    /// The digest.
    pub fn finish(&self) -> u64 {
        self.0
    }
}

impl Default for Fnv64 {
    fn default() -> Self {
        Self::new()
    }
}

/// Digests of each part of the state, so that a mismatch can name the first
/// field that differs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct FieldDigests {
    /// Kinds and flags (active, surface).
    pub flags: u64,
    /// Positions, x.
    pub x: u64,
    /// Positions, y.
    pub y: u64,
    /// Velocities, x.
    pub u: u64,
    /// Velocities, y.
    pub v: u64,
    /// Pressures.
    pub p: u64,
    /// Body states and gauge maxima, time and step.
    pub bodies: u64,
}

impl FieldDigests {
    /// Names of the fields, in the order [`FieldDigests::as_array`] uses.
    pub const NAMES: [&'static str; 7] = ["flags", "x", "y", "u", "v", "p", "bodies"];

    /// The fields as an array, in the order of [`FieldDigests::NAMES`].
    pub fn as_array(&self) -> [u64; 7] {
        [
            self.flags,
            self.x,
            self.y,
            self.u,
            self.v,
            self.p,
            self.bodies,
        ]
    }

    /// One digest combining all fields.
    pub fn combined(&self) -> u64 {
        let mut h = Fnv64::new();
        for d in self.as_array() {
            h.bytes(&d.to_le_bytes());
        }
        h.finish()
    }
}
