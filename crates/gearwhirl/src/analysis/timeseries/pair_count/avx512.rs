//! The distance loop and the binning of the pair count with AVX-512F, chosen at run time when
//! the CPU has it.
//!
//! They do exactly what the portable [`super::scan`] and [`super::Accumulator::flush`] do,
//! eight entries at a time, so the counts are identical (tested against the portable code):
//! - distances: the squared differences are summed in coordinate order starting from zero (or
//!   maximised, for the maximum norm), with no fused multiply-add, so every distance is the
//!   same IEEE value bit for bit; the candidates within `r_max` are packed into the queue by a
//!   register compress (`vcompresspd`) and one full-width store, instead of one scalar store
//!   and comparison per candidate, which dominated the portable loop (AVX-512 code generation
//!   of the portable loop alone gains nothing);
//! - binning: the bucket keys of eight distances are computed in one vector, the two fields
//!   of their buckets are gathered, and only the eight histogram increments stay scalar.
//!
//! **Unsafe code.** The crate denies `unsafe_code`; this module allows it for four things,
//! each with its reason next to it: calling the `#[target_feature]` functions (sound because
//! [`Avx512::detect`] is the only way to obtain an [`Avx512`] and checks the CPU first); the
//! unaligned vector loads and stores, which take raw pointers into slices whose length of
//! eight is checked just before; and the table gathers, whose indices are masked into the
//! table first.
#![allow(unsafe_code)]

use super::{Accumulator, Binner, Bucket, Kernel, Scan, Tile, PENDING, SLOTS, TABLE};
use std::arch::x86_64::{
    __m512d, __m512i, _mm512_abs_pd, _mm512_add_pd, _mm512_and_si512, _mm512_castpd_si512,
    _mm512_i64gather_epi64, _mm512_i64gather_pd, _mm512_loadu_pd, _mm512_mask_add_epi64,
    _mm512_mask_cmp_pd_mask, _mm512_maskz_compress_pd, _mm512_max_pd, _mm512_mul_pd,
    _mm512_set1_epi64, _mm512_set1_pd, _mm512_setzero_pd, _mm512_slli_epi64, _mm512_srlv_epi64,
    _mm512_storeu_epi64, _mm512_storeu_pd, _mm512_sub_epi64, _mm512_sub_pd, _CMP_GT_OQ, _CMP_LE_OQ,
};

/// Vectors of eight `f64`.
const W: usize = 8;

/// Proof that the CPU supports AVX-512F and POPCNT: only [`Avx512::detect`] makes one.
#[derive(Debug, Clone, Copy)]
pub(super) struct Avx512 {
    _checked: (),
}

impl Avx512 {
    /// `Some` when the running CPU supports AVX-512F and POPCNT.
    pub(super) fn detect() -> Option<Avx512> {
        (std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("popcnt"))
        .then_some(Avx512 { _checked: () })
    }
}

impl Scan for Avx512 {
    #[inline(always)]
    fn scan_tile<const MAX: bool, const M: usize, const MASK: bool>(
        self,
        k: &Kernel,
        tile: &Tile,
        lo: usize,
        hi: usize,
        uniform: bool,
        acc: &mut Accumulator,
    ) {
        // SAFETY: an `Avx512` exists only if `detect` found AVX-512F and POPCNT on this CPU,
        // the only requirement of the `#[target_feature]` function.
        unsafe { scan_tile::<MAX, M, MASK>(k, tile, lo, hi, uniform, acc, self) }
    }

    #[inline(always)]
    fn flush(self, acc: &mut Accumulator, binner: &Binner) {
        if binner.corrections <= 1 {
            // SAFETY: as in `scan`.
            unsafe { flush(acc, binner) }
        } else {
            acc.flush(binner);
        }
    }
}

/// Eight `f64` from `s[j..j + 8]` (bounds-checked).
#[inline]
#[target_feature(enable = "avx512f")]
fn load(s: &[f64], j: usize) -> __m512d {
    let x = &s[j..j + W];
    // SAFETY: `x` has exactly eight elements; the load is unaligned.
    unsafe { _mm512_loadu_pd(x.as_ptr()) }
}

/// The portable `scan_tile` with eight lanes per vector and a compress compaction.
#[target_feature(enable = "avx512f,popcnt")]
fn scan_tile<const MAX: bool, const M: usize, const MASK: bool>(
    k: &Kernel,
    tile: &Tile,
    lo: usize,
    hi: usize,
    uniform: bool,
    acc: &mut Accumulator,
    v: Avx512,
) {
    let m = if M > 0 { M } else { k.cols.len() };
    // The first eight columns in registers (their slices are not reloaded per vector).
    let mut cols = [&[][..]; 8];
    for (a, c) in k.cols.iter().take(8).enumerate() {
        cols[a] = c;
    }
    let limit = _mm512_set1_pd(k.rmax2);
    let window = _mm512_set1_pd(k.window);
    // The queue length is kept in a register (through `acc.len` every store would wait for
    // the previous one: the loop-carried chain would run through memory).
    let mut len = acc.len;
    let mut j = lo;
    while j < hi {
        // The candidates' coordinates, loaded once for the tile.
        let mut x = [_mm512_setzero_pd(); 8];
        for (a, xa) in x.iter_mut().enumerate().take(m.min(8)) {
            *xa = load(cols[a], j);
        }
        let time = if MASK {
            load(k.time, j)
        } else {
            _mm512_setzero_pd()
        };
        // Lanes inside the window (all of them but in the last vector).
        let window_lanes = if hi - j >= W {
            0xff
        } else {
            ((1u32 << (hi - j)) - 1) as u8
        };
        for t in 0..tile.len {
            let lanes = if uniform {
                window_lanes
            } else {
                let (a, b) = (tile.lo[t].max(j), tile.hi[t].min(hi).min(j + W));
                if a >= b {
                    continue;
                }
                ((((1u32 << (b - a)) - 1) << (a - j)) & 0xff) as u8
            };
            let q = tile.query(t);
            let mut d = _mm512_setzero_pd();
            for c in 0..m {
                // The query coordinate is broadcast from memory (folded into the operand).
                let (xc, qc) = if c < 8 {
                    (x[c], _mm512_set1_pd(q[c]))
                } else {
                    (load(k.cols[c], j), _mm512_set1_pd(q[c]))
                };
                let e = _mm512_sub_pd(xc, qc);
                let e2 = _mm512_mul_pd(e, e);
                d = if MAX {
                    _mm512_max_pd(d, e2)
                } else {
                    _mm512_add_pd(d, e2)
                };
            }
            let mut keep = _mm512_mask_cmp_pd_mask::<_CMP_LE_OQ>(lanes, d, limit);
            if MASK {
                let dt = _mm512_abs_pd(_mm512_sub_pd(time, _mm512_set1_pd(tile.tq[t])));
                keep = _mm512_mask_cmp_pd_mask::<_CMP_GT_OQ>(keep, dt, window);
            }
            let out = &mut acc.dist[len..len + W];
            // Compress in a register, then one full-width store (a compress straight to
            // memory is slow); the lanes past the kept ones are overwritten by later entries.
            // SAFETY: `out` has exactly eight elements.
            unsafe { _mm512_storeu_pd(out.as_mut_ptr(), _mm512_maskz_compress_pd(keep, d)) };
            len += keep.count_ones() as usize;
            if len > PENDING {
                acc.len = len;
                v.flush(acc, k.binner);
                len = 0;
            }
        }
        j += W;
    }
    acc.len = len;
}

/// `Accumulator::flush` for bins with at most one radius per bucket: a vector pass computes
/// the bins of eight entries at a time (keys, two gathers, one comparison) into
/// `Accumulator::bins`, then a scalar pass increments the histograms (a separate loop over
/// memory: extracting the lanes one by one instead costs more than the increments).
#[target_feature(enable = "avx512f,popcnt")]
fn flush(acc: &mut Accumulator, binner: &Binner) {
    let len = acc.len;
    let lowest = _mm512_set1_pd(binner.lowest);
    let key_min = _mm512_set1_epi64(binner.key_min as i64);
    let shift = _mm512_set1_epi64(binner.shift as i64);
    let mask = _mm512_set1_epi64((TABLE - 1) as i64);
    let table: &[Bucket; TABLE] = &binner.table;
    let base = table.as_ptr() as *const u8;
    let one = _mm512_set1_epi64(1);
    let vectors = len.div_ceil(W);
    for v in 0..vectors {
        let e = v * W;
        // Entries past `len` are stale queue values (finite, ≥ 0): binned, never counted.
        let d = load(&acc.dist, e);
        // Raise to the first bucket's lower edge (the portable `if d > lowest`), key, mask.
        let raised = _mm512_max_pd(d, lowest);
        let key = _mm512_sub_epi64(
            _mm512_srlv_epi64(_mm512_castpd_si512(raised), shift),
            key_min,
        );
        let index: __m512i = _mm512_and_si512(key, mask);
        let offset = _mm512_slli_epi64::<4>(index);
        // SAFETY: every index is below TABLE (masked), so both gathers read inside `table`:
        // `below` at byte offset 16·i, `next` at 16·i + 8 (`Bucket` is repr(C)).
        let (below, next) = unsafe {
            (
                _mm512_i64gather_epi64::<1>(offset, base as *const i64),
                _mm512_i64gather_pd::<1>(offset, base.add(8) as *const f64),
            )
        };
        let over = _mm512_mask_cmp_pd_mask::<_CMP_GT_OQ>(0xff, d, next);
        let bin = _mm512_mask_add_epi64(below, over, below, one);
        let out = &mut acc.bins[e..e + W];
        // SAFETY: `out` has exactly eight elements.
        unsafe { _mm512_storeu_epi64(out.as_mut_ptr() as *mut i64, bin) };
    }
    let h = &mut *acc.hist;
    let mut chunks = acc.bins[..len].chunks_exact(4);
    for c in &mut chunks {
        h[0][c[0] as usize & (SLOTS - 1)] += 1;
        h[1][c[1] as usize & (SLOTS - 1)] += 1;
        h[2][c[2] as usize & (SLOTS - 1)] += 1;
        h[3][c[3] as usize & (SLOTS - 1)] += 1;
    }
    for &b in chunks.remainder() {
        h[0][b as usize & (SLOTS - 1)] += 1;
    }
    acc.len = 0;
}
