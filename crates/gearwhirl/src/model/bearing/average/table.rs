//! Piecewise cubic Hermite tables of the Level-1 per-point factors as functions of the film
//! H̃ = h/C (docs/theory-film-levels.md §2).
//!
//! The table holds [`FACTORS`] functions of H̃ on [`TABLE_MIN_FILM`, `TABLE_MAX_FILM`]:
//! a = A(H), b = ½φ_s′(H), c = T(Re·H̃)/φ_z(H) and k = κ_c F_{5/2}(H) (H = H̃C/σ).
//!
//! **Grid.** Octave bins indexed by the bits of the `f64`: the exponent and the top
//! [`BIN_BITS`] mantissa bits, so 2^BIN_BITS bins per octave, each of relative width
//! ≤ 2^−BIN_BITS, found without a logarithm. Constant *relative* spacing suits every factor:
//! power laws in H̃ (turbulence, φ_z of longitudinal roughness) and the exponentials of H,
//! whose scale is σ/C, a fixed fraction of H̃ near the film minimum.
//!
//! **Breakpoints.** The factors have kinks or jumps at known films (the clamps and branch
//! changes of the fits, the Hirs floor, a laminar transition). Each breakpoint is a node with
//! separate left and right data (one-sided values and derivatives), so no cubic interpolates
//! across a kink. Every other node has one value and one derivative shared by the two pieces
//! that meet there, so the interpolant is C¹ in H̃ (to round-off) wherever the factors are.
//!
//! **Data.** Values are the exact factor functions; derivatives are finite differences of
//! them (central at shared nodes with a step 10⁻⁴ of the neighbouring pieces, 3-point
//! one-sided at breakpoints, never across a breakpoint): truncation O(10⁻⁸ w²f‴) and
//! round-off O(10⁻¹² f/w) per unit H̃, far below the interpolation error O(w⁴f⁗/384).

/// Number of tabulated factors (a, b, c, k).
pub(crate) const FACTORS: usize = 4;

/// Mantissa bits used for the bin index: 64 bins per octave, relative spacing ≤ 1/64.
pub(crate) const BIN_BITS: u32 = 6;

/// Smallest tabulated film H̃ = 2⁻¹⁴ ≈ 6.1e-5 (ε ≤ 0.99994); below it the first piece's
/// cubic is extrapolated.
pub(crate) const TABLE_MIN_FILM: f64 = 1.0 / 16384.0;

/// Largest tabulated film (H̃ = 1 + ε < 2).
pub(crate) const TABLE_MAX_FILM: f64 = 2.0;

/// Shift that leaves the exponent and the top [`BIN_BITS`] mantissa bits.
const SHIFT: u32 = 52 - BIN_BITS;

/// Relative step of the finite-difference derivatives (of the width of the narrower
/// neighbouring piece).
const FD_STEP: f64 = 1e-4;

/// One piece [lo, lo + w): the cubic in t = (H̃ − lo)/w of each factor, Horner order.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    lo: f64,
    inv_width: f64,
    coef: [[f64; 4]; FACTORS],
}

/// A piecewise cubic Hermite table of the [`FACTORS`] factors in H̃.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FactorTable {
    pieces: Vec<Piece>,
    /// Per bin, the first piece starting at or before the bin's start.
    bin_first: Vec<u32>,
    /// `TABLE_MIN_FILM.to_bits() >> SHIFT`.
    bits_base: u64,
    /// Interior breakpoints (sorted, inside the table range).
    breakpoints: Vec<f64>,
}

/// Node data: value and derivative seen from the left and from the right.
struct NodeData {
    left: ([f64; FACTORS], [f64; FACTORS]),
    right: ([f64; FACTORS], [f64; FACTORS]),
}

impl FactorTable {
    /// Tabulates `f` (the exact factors) with kinks or jumps allowed at `breakpoints`
    /// (those outside the table range are ignored).
    pub(crate) fn new(f: impl Fn(f64) -> [f64; FACTORS], breakpoints: &[f64]) -> Self {
        let bits_base = TABLE_MIN_FILM.to_bits() >> SHIFT;
        let bits_top = TABLE_MAX_FILM.to_bits() >> SHIFT;
        let nbins = (bits_top - bits_base) as usize;
        let mut bps: Vec<f64> = breakpoints
            .iter()
            .copied()
            .filter(|b| b.is_finite() && *b > TABLE_MIN_FILM && *b < TABLE_MAX_FILM)
            .collect();
        bps.sort_by(f64::total_cmp);
        bps.dedup();
        // Nodes: bin edges and breakpoints, with a flag for breakpoints.
        let mut nodes: Vec<(f64, bool)> = (0..=nbins)
            .map(|j| (f64::from_bits((bits_base + j as u64) << SHIFT), false))
            .collect();
        for &b in &bps {
            match nodes.binary_search_by(|(x, _)| x.total_cmp(&b)) {
                Ok(i) => nodes[i].1 = true,
                Err(i) => nodes.insert(i, (b, true)),
            }
        }
        let data: Vec<NodeData> = (0..nodes.len())
            .map(|i| {
                let (x, is_break) = nodes[i];
                let wl = if i > 0 {
                    x - nodes[i - 1].0
                } else {
                    f64::INFINITY
                };
                let wr = if i + 1 < nodes.len() {
                    nodes[i + 1].0 - x
                } else {
                    f64::INFINITY
                };
                let d = FD_STEP * wl.min(wr);
                let one_sided = |dir: f64| {
                    // Values just inside the piece, 3-point one-sided derivative.
                    let x0 = x + dir * 1e-9 * d;
                    let (f0, f1, f2) = (f(x0), f(x0 + dir * d), f(x0 + 2.0 * dir * d));
                    let mut der = [0.0; FACTORS];
                    for m in 0..FACTORS {
                        der[m] = dir * (-3.0 * f0[m] + 4.0 * f1[m] - f2[m]) / (2.0 * d);
                    }
                    (f0, der)
                };
                if is_break || i == 0 || i + 1 == nodes.len() {
                    NodeData {
                        left: if i > 0 {
                            one_sided(-1.0)
                        } else {
                            one_sided(1.0)
                        },
                        right: if i + 1 < nodes.len() {
                            one_sided(1.0)
                        } else {
                            one_sided(-1.0)
                        },
                    }
                } else {
                    let (fm, f0, fp) = (f(x - d), f(x), f(x + d));
                    let mut der = [0.0; FACTORS];
                    for m in 0..FACTORS {
                        der[m] = (fp[m] - fm[m]) / (2.0 * d);
                    }
                    NodeData {
                        left: (f0, der),
                        right: (f0, der),
                    }
                }
            })
            .collect();
        let pieces: Vec<Piece> = (0..nodes.len() - 1)
            .map(|i| {
                let (lo, hi) = (nodes[i].0, nodes[i + 1].0);
                let w = hi - lo;
                let (v0, d0) = data[i].right;
                let (v1, d1) = data[i + 1].left;
                let mut coef = [[0.0; 4]; FACTORS];
                for m in 0..FACTORS {
                    let (a, b) = (w * d0[m], w * d1[m]);
                    coef[m] = [
                        v0[m],
                        a,
                        3.0 * (v1[m] - v0[m]) - 2.0 * a - b,
                        2.0 * (v0[m] - v1[m]) + a + b,
                    ];
                }
                Piece {
                    lo,
                    inv_width: 1.0 / w,
                    coef,
                }
            })
            .collect();
        let mut bin_first = Vec::with_capacity(nbins);
        let mut k = 0usize;
        for j in 0..nbins {
            let start = f64::from_bits((bits_base + j as u64) << SHIFT);
            while k + 1 < pieces.len() && pieces[k + 1].lo <= start {
                k += 1;
            }
            bin_first.push(k as u32);
        }
        FactorTable {
            pieces,
            bin_first,
            bits_base,
            breakpoints: bps,
        }
    }

    /// The interior breakpoints (sorted).
    pub(crate) fn breakpoints(&self) -> &[f64] {
        &self.breakpoints
    }

    /// The pieces' ranges \[lo, hi) in increasing H̃ (the last ends at [`TABLE_MAX_FILM`]).
    pub(crate) fn piece_bounds(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.pieces.iter().map(|p| (p.lo, p.lo + 1.0 / p.inv_width))
    }

    /// The piece holding `h` (the first or last piece outside the table range).
    #[inline(always)]
    fn piece(&self, h: f64) -> &Piece {
        let hc = h.clamp(TABLE_MIN_FILM, TABLE_MAX_FILM);
        let bin = ((hc.to_bits() >> SHIFT).saturating_sub(self.bits_base) as usize)
            .min(self.bin_first.len() - 1);
        let mut k = self.bin_first[bin] as usize;
        while k + 1 < self.pieces.len() && hc >= self.pieces[k + 1].lo {
            k += 1;
        }
        &self.pieces[k]
    }

    /// The factors at `h`.
    #[inline(always)]
    pub(crate) fn eval(&self, h: f64) -> [f64; FACTORS] {
        let p = self.piece(h);
        let t = (h - p.lo) * p.inv_width;
        let mut out = [0.0; FACTORS];
        for m in 0..FACTORS {
            let c = &p.coef[m];
            out[m] = c[0] + t * (c[1] + t * (c[2] + t * c[3]));
        }
        out
    }

    /// The film factors a, b, c at `h` (not the contact factor k).
    #[inline(always)]
    pub(crate) fn eval_film(&self, h: f64) -> [f64; 3] {
        let p = self.piece(h);
        let t = (h - p.lo) * p.inv_width;
        let mut out = [0.0; 3];
        for m in 0..3 {
            let c = &p.coef[m];
            out[m] = c[0] + t * (c[1] + t * (c[2] + t * c[3]));
        }
        out
    }

    /// The factors at `h` and their derivatives d/dH̃.
    #[inline(always)]
    pub(crate) fn eval_with_derivative(&self, h: f64) -> ([f64; FACTORS], [f64; FACTORS]) {
        let p = self.piece(h);
        let t = (h - p.lo) * p.inv_width;
        let mut v = [0.0; FACTORS];
        let mut d = [0.0; FACTORS];
        for m in 0..FACTORS {
            let c = &p.coef[m];
            v[m] = c[0] + t * (c[1] + t * (c[2] + t * c[3]));
            d[m] = (c[1] + t * (2.0 * c[2] + t * 3.0 * c[3])) * p.inv_width;
        }
        (v, d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Oracle: the exact functions. A smooth power law (H̃^0.96, the Ng–Pan shape) and an
    /// exponential of H = H̃/0.02 with a jump at H = 3 and a kink at H = 0.5 are
    /// interpolated within 1e-8 relative on [0.01, 1.99] (cubic Hermite error w⁴f⁗/384
    /// with relative width 1/64: ~1e-10 for the power law); the interpolant is continuous
    /// across shared nodes to 1e-14 and reproduces the jump at the breakpoint.
    #[test]
    fn table_interpolates_with_breakpoints() {
        let s = 0.02;
        let f = |h: f64| {
            let hh = (h / s).max(0.5);
            let j = if hh < 3.0 { 1.1 } else { 1.0 };
            [h.powf(0.96), j * (1.0 - 0.9 * (-0.56 * hh).exp()), 1.0, 0.0]
        };
        let t = FactorTable::new(f, &[0.5 * s, 3.0 * s]);
        let mut worst = [0.0f64; 2];
        for i in 0..20000 {
            let h = 0.01 + 1.98 * i as f64 / 20000.0;
            if (h - 3.0 * s).abs() < 1e-12 || (h - 0.5 * s).abs() < 1e-12 {
                continue;
            }
            let (want, got) = (f(h), t.eval(h));
            for m in 0..2 {
                worst[m] = worst[m].max(((got[m] - want[m]) / want[m]).abs());
            }
        }
        assert!(worst[0] < 1e-8 && worst[1] < 1e-8, "{worst:?}");
        let b = 3.0 * s;
        assert!((t.eval(b - 1e-13)[1] - 1.1 * f(b + 1e-13)[1]).abs() < 1e-9);
        assert!((t.eval(b + 1e-13)[1] - f(b + 1e-13)[1]).abs() < 1e-9);
        // Continuity at a shared node (a bin edge).
        let edge = 0.75;
        let (l, r) = (t.eval(edge * (1.0 - 1e-15)), t.eval(edge));
        assert!((l[0] - r[0]).abs() < 1e-14);
        let (_, dl) = t.eval_with_derivative(edge * (1.0 - 1e-15));
        let (_, dr) = t.eval_with_derivative(edge);
        assert!((dl[0] - dr[0]).abs() < 1e-9 * dr[0].abs());
    }
}
