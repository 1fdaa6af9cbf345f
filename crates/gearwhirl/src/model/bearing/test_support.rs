//! Test-only helpers shared by the bearing tests: a deterministic PRNG (no dependency) and
//! the random-state sampler used by the closed-form-versus-quadrature tests.

/// SplitMix64 (Steele, Lea & Flood 2014): tiny, deterministic, and good enough to spread
/// test states; it is not used for anything statistical.
pub(crate) struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator with the given seed.
    pub(crate) fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// Next raw 64-bit output.
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi) with 53 random bits.
    pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        lo + (hi - lo) * u
    }
}

/// Largest eccentricity ratio sampled by the random-state tests (the brief's |(x, y)| ≤ 0.9).
pub(crate) const MAX_SAMPLED_ECCENTRICITY: f64 = 0.9;

/// A random state (x, y, x′, y′): (x, y) uniform over the disc of radius
/// [`MAX_SAMPLED_ECCENTRICITY`], velocities uniform in [−1, 1].
pub(crate) fn random_state(rng: &mut SplitMix64) -> [f64; 4] {
    let r = MAX_SAMPLED_ECCENTRICITY * rng.uniform(0.0, 1.0).sqrt();
    let a = rng.uniform(0.0, 2.0 * std::f64::consts::PI);
    [
        r * a.cos(),
        r * a.sin(),
        rng.uniform(-1.0, 1.0),
        rng.uniform(-1.0, 1.0),
    ]
}

/// |a − b| / (|b| + floor), Euclidean norms of the 2-vectors.
pub(crate) fn rel_err(a: [f64; 2], b: [f64; 2], floor: f64) -> f64 {
    let d = (a[0] - b[0]).hypot(a[1] - b[1]);
    d / (b[0].hypot(b[1]) + floor)
}
