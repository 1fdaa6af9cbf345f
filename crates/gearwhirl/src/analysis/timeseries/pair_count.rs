//! The pair-counting kernel of the correlation sum (see [`super::correlation`] for the
//! method): delay vectors projected on principal directions (Euclidean) or taken as they are
//! (maximum norm), sorted into columns of a grid on projections 1 … g−1 and by projection 0
//! inside each column; windows `|Δp₀| ≤ r_max` found by pointers that only move forward;
//! tiles of queries against each window; a vectorised distance loop (portable, or AVX-512F
//! chosen at run time: `avx512.rs`); a branch-free queue of the pairs within `r_max`; and a
//! table-driven binning of the queue. The Theiler window is applied by subtracting the
//! directly counted pairs `0 < j − i ≤ w` (small windows) or by a mask inside the distance
//! loop (large windows). Deterministic: integer histograms of fixed blocks, summed in block
//! order.

use super::correlation::{MAX_CELLS_PER_VECTOR, MAX_RADII};
use rayon::prelude::*;

#[cfg(target_arch = "x86_64")]
mod avx512;

/// A distance loop: the portable one, or a vector-ISA one chosen at run time. Every
/// implementation computes the same IEEE distances and queues the same pairs.
trait Scan: Copy + Send + Sync {
    /// Queues the squared distances within `r_max` between each query of `tile` and the
    /// vectors of its candidate range inside `lo..hi` of the kernel's columns (see
    /// [`scan_tile`]); `uniform` says that every query's range is all of `lo..hi`.
    fn scan_tile<const MAX: bool, const M: usize, const MASK: bool>(
        self,
        k: &Kernel,
        tile: &Tile,
        lo: usize,
        hi: usize,
        uniform: bool,
        acc: &mut Accumulator,
    );

    /// Bins the queued distances of `acc` (see [`Accumulator::flush`]).
    fn flush(self, acc: &mut Accumulator, binner: &Binner);
}

/// The portable distance loop ([`scan_tile`]).
#[derive(Debug, Clone, Copy)]
struct Portable;

impl Scan for Portable {
    #[inline(always)]
    fn scan_tile<const MAX: bool, const M: usize, const MASK: bool>(
        self,
        k: &Kernel,
        tile: &Tile,
        lo: usize,
        hi: usize,
        _uniform: bool,
        acc: &mut Accumulator,
    ) {
        scan_tile::<MAX, M, MASK, Portable>(k, tile, lo, hi, acc, self)
    }

    #[inline(always)]
    fn flush(self, acc: &mut Accumulator, binner: &Binner) {
        acc.flush(binner)
    }
}

/// Queries processed together: each candidate vector of a window is loaded once for all of
/// them (consecutive queries of a column have nearly the same windows), which divides the
/// memory traffic of the distance loop by up to `TILE`.
const TILE: usize = 8;

/// Up to [`TILE`] queries: coordinates, original indices (for the Theiler mask) and, per
/// query, the exact range of candidate positions it may pair with.
struct Tile {
    /// Queries in the tile.
    len: usize,
    /// Coordinates, query-major (`TILE · m`).
    q: Vec<f64>,
    /// Original indices.
    tq: [f64; TILE],
    /// Candidates `lo[t] .. hi[t]` (clipped to the window) are admissible for query t.
    lo: [usize; TILE],
    hi: [usize; TILE],
    m: usize,
}

impl Tile {
    fn new(m: usize) -> Tile {
        Tile {
            len: 0,
            q: vec![0.0; TILE * m],
            tq: [0.0; TILE],
            lo: [0; TILE],
            hi: [0; TILE],
            m,
        }
    }

    /// Sets query t to vector `i` of `cols` (original index `time`), admissible with the
    /// candidates `lo..hi`.
    #[inline]
    fn set(&mut self, t: usize, cols: &[&[f64]], i: usize, time: f64, lo: usize, hi: usize) {
        for (a, c) in cols.iter().enumerate() {
            self.q[t * self.m + a] = c[i];
        }
        self.tq[t] = time;
        self.lo[t] = lo;
        self.hi[t] = hi;
    }

    /// The coordinates of query t.
    #[inline(always)]
    fn query(&self, t: usize) -> &[f64] {
        &self.q[t * self.m..(t + 1) * self.m]
    }
}

/// Which distance loop [`pair_histogram_with`] uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Isa {
    /// The fastest the CPU supports (AVX-512F on x86-64 when present, else portable).
    Best,
    /// The portable loop.
    #[cfg_attr(not(test), allow(dead_code))]
    Portable,
}

/// Query vectors per parallel work unit (fixed, so the decomposition never depends on the
/// thread count).
const BLOCK: usize = 512;

/// Coordinates used to restrict the candidates: coordinate 0 exactly (a window
/// `|Δx₀| ≤ r_max` in the sorted columns) and coordinates 1 … `GRID_AXES − 1` by the
/// columns of the grid (cells of side ≥ `r_max`, the forward half of the 3^{g−1} − 1
/// neighbouring columns). On the W7 workload (m = 4) three column axes (14 windows per
/// query) examine fewer pairs than two (5 windows), and the windows cost little because
/// they move monotonically.
const GRID_AXES: usize = 4;

/// Most forward neighbour columns: (Π (2·SUBDIVISION + 1) − 1)/2.
const MAX_NEIGHBOURS: usize = 37;

/// Distances computed per vectorised block (8: the block's partial sums stay in the 16
/// SSE2 registers; 16 spilled them to the stack).
const LANES: usize = 8;

/// Theiler windows up to this many samples are applied by subtraction: the pairs
/// `0 < j − i ≤ w` are counted directly (`n·w` distances) and subtracted from the counts of
/// all pairs, so the distance loop carries no Theiler test. Larger windows are masked inside
/// the loop instead (one comparison of the original indices per candidate), which is cheaper
/// once `n·w` approaches the number of candidates.
pub(super) const THEILER_SUBTRACT_MAX: usize = 256;

/// Capacity of the queue of squared distances within `r_max`.
const PENDING: usize = 1024;

/// Histogram copies: consecutive queue entries go to different copies, so increments of
/// the same bin do not wait on each other.
const COPIES: usize = 4;

/// The delay vectors sorted by column and, inside a column, by their first pruning
/// coordinate.
struct Columns {
    /// Coordinates in sorted order, one vector per embedding coordinate, each padded with
    /// `LANES` zeros so a vectorised block may read past a window's end.
    cols: Vec<Vec<f64>>,
    /// The first pruning coordinate p₀ of each sorted vector (non-decreasing inside a
    /// column): the coordinate of the windows.
    key: Vec<f64>,
    /// Original index of each sorted vector (as `f64`, exact below 2^53), padded likewise.
    time: Vec<f64>,
    /// `start[c] .. start[c + 1]` is the range of column `c`.
    start: Vec<usize>,
    /// Offsets (in column ids) of the forward neighbour columns.
    neighbours: Vec<usize>,
    /// Half-width of the p₀ windows: `r_max` enlarged by the rounding of the projections and
    /// of the window bounds, so that every pair whose rounded squared distance is `≤ r_max²`
    /// is inside the window.
    half_width: f64,
}

/// Subdivision of the column cells: axis k of the columns has cells of side `≥ r_max /
/// SUBDIVISION[k]`, so a pair within `r_max` is at most `SUBDIVISION[k]` cells apart along it.
/// The first column axis (the second principal direction, along which the attractor of a
/// flow extends most after the first) is split in two: the examined band shrinks from 3 to
/// 2.5 times `r_max` there, for 5/3 as many windows.
const SUBDIVISION: [usize; GRID_AXES - 1] = [2, 2, 1];

/// Unit vectors of the principal directions of the delay vectors (eigenvectors of their
/// covariance, by cyclic Jacobi rotations), largest variance first; `m × m`, row k is
/// direction k.
fn principal_axes(series: &[f64], m: usize, tau: usize, n: usize) -> Vec<Vec<f64>> {
    let coord = |i: usize, a: usize| series[i + a * tau];
    let mut mean = vec![0.0; m];
    for i in 0..n {
        for (a, v) in mean.iter_mut().enumerate() {
            *v += coord(i, a);
        }
    }
    for v in &mut mean {
        *v /= n as f64;
    }
    let mut c = vec![vec![0.0; m]; m];
    for i in 0..n {
        for a in 0..m {
            let da = coord(i, a) - mean[a];
            for b in a..m {
                c[a][b] += da * (coord(i, b) - mean[b]);
            }
        }
    }
    for a in 0..m {
        for b in 0..a {
            c[a][b] = c[b][a];
        }
    }
    let mut v: Vec<Vec<f64>> = (0..m)
        .map(|a| (0..m).map(|b| if a == b { 1.0 } else { 0.0 }).collect())
        .collect();
    for _sweep in 0..50 {
        let off: f64 = (0..m)
            .flat_map(|a| (0..m).filter(move |&b| b != a).map(move |b| (a, b)))
            .map(|(a, b)| c[a][b] * c[a][b])
            .sum();
        let diag: f64 = (0..m).map(|a| c[a][a] * c[a][a]).sum();
        if off <= 1e-30 * diag {
            break;
        }
        for p in 0..m {
            for q in p + 1..m {
                if c[p][q] == 0.0 {
                    continue;
                }
                let theta = (c[q][q] - c[p][p]) / (2.0 * c[p][q]);
                let sign = if theta < 0.0 { -1.0 } else { 1.0 };
                let t = sign / (theta.abs() + (theta * theta + 1.0).sqrt());
                let cs = 1.0 / (t * t + 1.0).sqrt();
                let sn = t * cs;
                for k in 0..m {
                    let (ckp, ckq) = (c[k][p], c[k][q]);
                    c[k][p] = cs * ckp - sn * ckq;
                    c[k][q] = sn * ckp + cs * ckq;
                }
                for k in 0..m {
                    let (cpk, cqk) = (c[p][k], c[q][k]);
                    c[p][k] = cs * cpk - sn * cqk;
                    c[q][k] = sn * cpk + cs * cqk;
                }
                for row in v.iter_mut() {
                    let (vp, vq) = (row[p], row[q]);
                    row[p] = cs * vp - sn * vq;
                    row[q] = sn * vp + cs * vq;
                }
            }
        }
    }
    // Columns of v are the eigenvectors; order by eigenvalue, largest first.
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| c[b][b].total_cmp(&c[a][a]).then(a.cmp(&b)));
    order
        .iter()
        .map(|&k| {
            let e: Vec<f64> = (0..m).map(|a| v[a][k]).collect();
            let norm = e.iter().map(|x| x * x).sum::<f64>().sqrt();
            e.iter().map(|x| x / norm).collect()
        })
        .collect()
}

impl Columns {
    /// Columns of the delay vectors on `g` pruning coordinates: p₀ sorted inside columns,
    /// p₁ … p_{g−1} cut into cells. With the Euclidean distance the pruning coordinates are
    /// projections on the first g principal directions (a unit vector u has
    /// `|u·(X_i − X_j)| ≤ ‖X_i − X_j‖`, so every pair within `r_max` is within `r_max` in each);
    /// with the maximum norm they are the first g coordinates themselves (a rotation would not
    /// bound the maximum norm). Distances are always computed from the coordinates.
    fn new(
        series: &[f64],
        m: usize,
        tau: usize,
        n: usize,
        r_max: f64,
        g: usize,
        maximum: bool,
    ) -> Columns {
        let coord = |i: usize, a: usize| series[i + a * tau];
        let axes: Vec<Vec<f64>> = if maximum || m == 1 {
            (0..g)
                .map(|k| (0..m).map(|a| if a == k { 1.0 } else { 0.0 }).collect())
                .collect()
        } else {
            let pc: Vec<Vec<f64>> = principal_axes(series, m, tau, n)
                .into_iter()
                .take(g)
                .collect();
            if pc.iter().flatten().all(|v| v.is_finite()) {
                pc
            } else {
                // Degenerate covariance: the coordinate axes prune as well as anything.
                (0..g)
                    .map(|k| (0..m).map(|a| if a == k { 1.0 } else { 0.0 }).collect())
                    .collect()
            }
        };
        let project = |i: usize, u: &[f64]| -> f64 {
            let mut p = 0.0;
            for (a, &ua) in u.iter().enumerate() {
                p += ua * coord(i, a);
            }
            p
        };
        let p: Vec<Vec<f64>> = axes
            .iter()
            .map(|u| (0..n).map(|i| project(i, u)).collect())
            .collect();
        // Rounding of a projection: at most (m + 1)·ε·Σ|u_a x_a| ≤ (m + 1)·ε·‖u‖₁·max|x|, and
        // ‖u‖ = 1 up to rounding. Two computed projections of a pair within r_max then differ
        // by at most r_max(1 + 1e-9) + 2·err; the window bounds fl(p ± w) add ε(|p| + w).
        let scale = (0..series.len()).fold(0.0f64, |a, i| a.max(series[i].abs()));
        let err = (m as f64 + 1.0) * f64::EPSILON * (m as f64).sqrt() * scale;
        let reach = r_max * (1.0 + 1e-9) + 2.0 * err;
        let half_width = reach + 4.0 * f64::EPSILON * (scale * (m as f64).sqrt() + reach);
        let ncol = g.saturating_sub(1);
        let sub: Vec<usize> = (0..ncol).map(|k| SUBDIVISION[k]).collect();
        let mut lo = vec![f64::INFINITY; ncol];
        let mut hi = vec![f64::NEG_INFINITY; ncol];
        for k in 0..ncol {
            for &v in &p[k + 1] {
                lo[k] = lo[k].min(v);
                hi[k] = hi[k].max(v);
            }
        }
        // Cell side ≥ reach / sub; enlarged until the padded grid is at most linear in n.
        // The cell index ⌊(x − min)/h⌋ is computed in floating point with a relative error of
        // a few ε on a quotient of at most `cap`, so a side larger by 16·ε·cap guarantees that
        // two coordinates within `reach` never land more than `sub` cells apart.
        let cap = MAX_CELLS_PER_VECTOR * n + 64;
        let mut scale_h = 1.0 + 16.0 * f64::EPSILON * cap as f64;
        let (dims, h) = loop {
            let h: Vec<f64> = sub.iter().map(|&s| reach * scale_h / s as f64).collect();
            let dims: Vec<usize> = (0..ncol)
                .map(|k| {
                    let cells = ((hi[k] - lo[k]) / h[k]).floor();
                    // Cap before converting so a huge ratio cannot overflow.
                    cells.min(cap as f64) as usize + 1 + 2 * sub[k]
                })
                .collect();
            let total = dims.iter().try_fold(1usize, |acc, &d| acc.checked_mul(d));
            match total {
                Some(t) if t <= cap => break (dims, h),
                _ => scale_h *= 1.5,
            }
        };
        let mut stride = vec![1usize; ncol];
        for k in 1..ncol {
            stride[k] = stride[k - 1] * dims[k - 1];
        }
        let total: usize = dims.iter().product();
        // Column of each vector, with `sub` empty cells of padding on each side of every axis.
        let column: Vec<usize> = (0..n)
            .map(|i| {
                (0..ncol)
                    .map(|k| {
                        let c = ((p[k + 1][i] - lo[k]) / h[k]).floor() as usize + sub[k];
                        c.min(dims[k] - 1 - sub[k]) * stride[k]
                    })
                    .sum()
            })
            .collect();
        // Counting sort by column, then each column by (p₀, index): deterministic.
        let mut start = vec![0usize; total + 1];
        for &c in &column {
            start[c + 1] += 1;
        }
        for c in 0..total {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut order = vec![0usize; n];
        for (i, &c) in column.iter().enumerate() {
            order[fill[c]] = i;
            fill[c] += 1;
        }
        let p0 = &p[0];
        for c in 0..total {
            order[start[c]..start[c + 1]]
                .sort_unstable_by(|&a, &b| p0[a].total_cmp(&p0[b]).then(a.cmp(&b)));
        }
        let padded = |f: &dyn Fn(usize) -> f64| -> Vec<f64> {
            let mut v: Vec<f64> = order.iter().map(|&i| f(i)).collect();
            v.resize(n + LANES, 0.0);
            v
        };
        let cols = (0..m).map(|a| padded(&|i| coord(i, a))).collect();
        let time = padded(&|i| i as f64);
        let key = order.iter().map(|&i| p0[i]).collect();
        // Forward neighbour columns: offsets (o_1 … o_{g−1}), |o_k| ≤ sub_k, not all zero,
        // whose most significant non-zero component is positive, so every pair of
        // neighbouring columns is visited once, from the lower column id. The offset is
        // positive (the most significant component outweighs the lower ones) and stays inside
        // the padded grid.
        let mut neighbours = Vec::new();
        let combos: usize = sub.iter().map(|&s| 2 * s + 1).product();
        for code in 0..combos {
            let mut offs = vec![0i64; ncol];
            let mut c = code;
            for (k, o) in offs.iter_mut().enumerate() {
                let span = 2 * sub[k] + 1;
                *o = (c % span) as i64 - sub[k] as i64;
                c /= span;
            }
            let positive = offs.iter().rev().find(|&&o| o != 0).is_some_and(|&o| o > 0);
            if positive {
                let off: i64 = offs
                    .iter()
                    .enumerate()
                    .map(|(k, &o)| o * stride[k] as i64)
                    .sum();
                neighbours.push(off as usize);
            }
        }
        debug_assert!(neighbours.len() <= MAX_NEIGHBOURS);
        Columns {
            cols,
            key,
            time,
            start,
            neighbours,
            half_width,
        }
    }
}

/// Finds the bin of a squared distance `d ≤ r_max²`: the smallest `k` with `d ≤ r_k²`,
/// branch-free. A table indexed by the top bits of `d`'s IEEE representation (exponent
/// and the leading mantissa bits: a bucket of relative width ≤ 2^−b) gives, per bucket, the
/// number of squared radii below it and the next squared radius, so when every bucket holds
/// at most one radius the bin costs one table load and one comparison. The bit count b is
/// the smallest that separates the radii (at most [`TABLE`] buckets: a small table stays in
/// L1); radii too dense for that take `corrections` comparisons. Distances below the first
/// bucket are raised to its lower edge first, which keeps them in bin 0, so no index is
/// clamped; the table has a power-of-two length and its index is masked, so it needs no
/// bounds check.
struct Binner {
    /// Squared radii, padded with +∞.
    r2: Vec<f64>,
    /// Lower edge of the first bucket (≤ r_0²).
    lowest: f64,
    /// Bucket key of the smallest squared radius.
    key_min: u64,
    shift: u32,
    /// Per bucket: the radii below it, and the squared radius with that index (+∞ past
    /// the last).
    table: Box<[Bucket; TABLE]>,
    corrections: usize,
    bins: usize,
}

/// One bucket of the binning table (`repr(C)`: the AVX-512 flush gathers both fields by
/// their byte offsets, 0 and 8).
#[derive(Debug, Clone, Copy)]
#[repr(C)]
struct Bucket {
    below: u64,
    next: f64,
}

/// Buckets of the binning table (a power of two).
const TABLE: usize = 4096;

impl Binner {
    fn new(radii: &[f64]) -> Binner {
        let r2: Vec<f64> = radii.iter().map(|r| r * r).collect();
        let (first, last) = (r2[0], r2[r2.len() - 1]);
        // Most radii in one bucket at a given shift.
        let crowding = |shift: u32| {
            let key = |v: f64| v.to_bits() >> shift;
            let (mut most, mut run) = (0usize, 0usize);
            for k in 0..r2.len() {
                run = if k > 0 && key(r2[k]) == key(r2[k - 1]) {
                    run + 1
                } else {
                    1
                };
                most = most.max(run);
            }
            (most, (key(last) - key(first) + 1) as usize)
        };
        // From 2 mantissa bits (4 buckets per octave) finer, until the radii are separated
        // or the next refinement would not fit the table.
        let mut shift = 52 - 2;
        let (mut most, mut size) = crowding(shift);
        while most > 1 && shift > 0 {
            let (m2, s2) = crowding(shift - 1);
            if s2 > TABLE {
                break;
            }
            (most, size, shift) = (m2, s2, shift - 1);
        }
        // A range too wide for the table at the coarsest start: coarser buckets.
        while size > TABLE {
            shift += 1;
            (most, size) = crowding(shift);
        }
        let key_min = first.to_bits() >> shift;
        let mut padded = r2.clone();
        padded.resize(r2.len() + most + 1, f64::INFINITY);
        // Radii below each bucket's lowest value, by one merge walk (O(TABLE + nr)).
        let mut table = Box::new(
            [Bucket {
                below: 0,
                next: f64::INFINITY,
            }; TABLE],
        );
        let mut below = 0usize;
        for (b, entry) in table.iter_mut().enumerate().take(size) {
            let low = f64::from_bits((key_min + b as u64) << shift);
            while below < r2.len() && r2[below] < low {
                below += 1;
            }
            *entry = Bucket {
                below: below as u64,
                next: padded[below],
            };
        }
        Binner {
            bins: r2.len(),
            r2: padded,
            lowest: f64::from_bits(key_min << shift),
            key_min,
            shift,
            table,
            corrections: most,
        }
    }

    /// Number of radii.
    fn bins(&self) -> usize {
        self.bins
    }

    /// The bucket of `d` (`0 ≤ d ≤ r_max²`).
    #[inline(always)]
    fn bucket(&self, d: f64) -> Bucket {
        // lowest ≤ max(d, lowest) ≤ r_max², so the key lies in key_min ..= key(r_max²),
        // fewer than TABLE buckets: the mask changes nothing.
        let d = if d > self.lowest { d } else { self.lowest };
        self.table[((d.to_bits() >> self.shift) - self.key_min) as usize & (TABLE - 1)]
    }

    /// The bin of `d` (`0 ≤ d ≤ r_max²`) when every bucket holds at most one radius.
    #[inline(always)]
    fn bin_one(&self, d: f64) -> usize {
        let b = self.bucket(d);
        b.below as usize + (d > b.next) as usize
    }

    /// The bin of `d` (`0 ≤ d ≤ r_max²`), any number of radii per bucket.
    #[inline(always)]
    fn bin_any(&self, d: f64) -> usize {
        let mut k = self.bucket(d).below as usize;
        for _ in 0..self.corrections {
            k += (d > self.r2[k]) as usize;
        }
        k
    }
}

/// Per-radius histogram of the admissible pairs: `h[k]` = pairs `i < j`, `j − i > w`, with
/// `r_{k−1}² < d² ≤ r_k²`.
pub(super) fn pair_histogram<const MAX: bool>(
    series: &[f64],
    m: usize,
    tau: usize,
    n: usize,
    w: usize,
    radii: &[f64],
) -> Vec<u64> {
    pair_histogram_with::<MAX>(series, m, tau, n, w, radii, Isa::Best)
}

/// [`pair_histogram`] with a chosen distance loop.
pub(super) fn pair_histogram_with<const MAX: bool>(
    series: &[f64],
    m: usize,
    tau: usize,
    n: usize,
    w: usize,
    radii: &[f64],
    isa: Isa,
) -> Vec<u64> {
    #[cfg(target_arch = "x86_64")]
    if isa == Isa::Best {
        if let Some(v) = avx512::Avx512::detect() {
            return histogram::<MAX, _>(series, m, tau, n, w, radii, v);
        }
    }
    let _ = isa;
    histogram::<MAX, _>(series, m, tau, n, w, radii, Portable)
}

/// [`pair_histogram`] with the distance loop `v`.
fn histogram<const MAX: bool, S: Scan>(
    series: &[f64],
    m: usize,
    tau: usize,
    n: usize,
    w: usize,
    radii: &[f64],
    v: S,
) -> Vec<u64> {
    let nr = radii.len();
    let r_max = radii[nr - 1];
    let binner = Binner::new(radii);
    let rmax2 = r_max * r_max;
    let grid = Columns::new(series, m, tau, n, r_max, m.min(GRID_AXES), MAX);
    let mask = w > THEILER_SUBTRACT_MAX;
    let cols: Vec<&[f64]> = grid.cols.iter().map(|c| c.as_slice()).collect();
    let k = Kernel {
        cols: &cols,
        time: &grid.time,
        rmax2,
        window: w as f64,
        binner: &binner,
    };
    let blocks = n.div_ceil(BLOCK);
    let partial: Vec<Vec<u64>> = (0..blocks)
        .into_par_iter()
        .map_init(
            || Accumulator::new(nr),
            |acc, b| {
                let range = b * BLOCK..((b + 1) * BLOCK).min(n);
                // Monomorphised for the common dimensions, so the loop over the coordinates is
                // unrolled; M = 0 is the general case.
                macro_rules! go {
                ($($m:literal),*) => {
                    match (m, mask) {
                        $(($m, false) => block::<MAX, $m, false, S>(&grid, &k, range, acc, v),
                          ($m, true) => block::<MAX, $m, true, S>(&grid, &k, range, acc, v),)*
                        (_, false) => block::<MAX, 0, false, S>(&grid, &k, range, acc, v),
                        (_, true) => block::<MAX, 0, true, S>(&grid, &k, range, acc, v),
                    }
                };
            }
                go!(1, 2, 3, 4, 5, 6)
            },
        )
        .collect();
    let mut hist = vec![0u64; nr];
    for h in &partial {
        for k in 0..nr {
            hist[k] += h[k];
        }
    }
    if !mask && w > 0 {
        let near = near_pair_histogram::<MAX, S>(series, m, tau, n, w, rmax2, &binner, v);
        for k in 0..nr {
            // Every near pair within r_max was counted, in the same bin, by the grid.
            hist[k] -= near[k];
        }
    }
    hist
}

/// The histogram of the pairs `0 < j − i ≤ w` (all within `r_max`), counted directly over
/// the delay vectors in their original order: what the subtraction removes.
fn near_pair_histogram<const MAX: bool, S: Scan>(
    series: &[f64],
    m: usize,
    tau: usize,
    n: usize,
    w: usize,
    rmax2: f64,
    binner: &Binner,
    v: S,
) -> Vec<u64> {
    let mut padded = series.to_vec();
    padded.resize(series.len() + LANES, 0.0);
    // Coordinate a of delay vector j is padded[j + a·τ]: the columns are shifted views of
    // the series, so the distance loop is the same as the grid's.
    let cols: Vec<&[f64]> = (0..m).map(|a| &padded[a * tau..]).collect();
    let k = Kernel {
        cols: &cols,
        time: &[],
        rmax2,
        window: 0.0,
        binner,
    };
    let blocks = n.div_ceil(BLOCK);
    let partial: Vec<Vec<u64>> = (0..blocks)
        .into_par_iter()
        .map_init(
            || Accumulator::new(binner.bins()),
            |acc, b| {
                let mut tile = Tile::new(m);
                let (first, end) = (b * BLOCK, ((b + 1) * BLOCK).min(n));
                let mut i0 = first;
                while i0 < end {
                    let i1 = (i0 + TILE).min(end);
                    tile.len = i1 - i0;
                    for (t, i) in (i0..i1).enumerate() {
                        tile.set(t, &cols, i, 0.0, i + 1, (i + w).min(n - 1) + 1);
                    }
                    let (lo, hi) = (i0 + 1, (i1 - 1 + w).min(n - 1) + 1);
                    match m {
                        1 => v.scan_tile::<MAX, 1, false>(&k, &tile, lo, hi, false, acc),
                        2 => v.scan_tile::<MAX, 2, false>(&k, &tile, lo, hi, false, acc),
                        3 => v.scan_tile::<MAX, 3, false>(&k, &tile, lo, hi, false, acc),
                        4 => v.scan_tile::<MAX, 4, false>(&k, &tile, lo, hi, false, acc),
                        5 => v.scan_tile::<MAX, 5, false>(&k, &tile, lo, hi, false, acc),
                        6 => v.scan_tile::<MAX, 6, false>(&k, &tile, lo, hi, false, acc),
                        _ => v.scan_tile::<MAX, 0, false>(&k, &tile, lo, hi, false, acc),
                    }
                    i0 = i1;
                }
                v.flush(acc, binner);
                acc.take_histogram()
            },
        )
        .collect();
    let mut hist = vec![0u64; binner.bins()];
    for h in &partial {
        for (a, b) in hist.iter_mut().zip(h) {
            *a += b;
        }
    }
    hist
}

/// What the distance loop reads.
struct Kernel<'a> {
    /// Coordinate columns (padded by `LANES`).
    cols: &'a [&'a [f64]],
    /// Original indices of the columns' vectors (padded), for the Theiler mask.
    time: &'a [f64],
    rmax2: f64,
    /// Theiler window w (masked path).
    window: f64,
    binner: &'a Binner,
}

/// The histogram of the pairs whose first vector (in sorted order) is in `range`.
fn block<const MAX: bool, const M: usize, const MASK: bool, S: Scan>(
    grid: &Columns,
    k: &Kernel,
    range: std::ops::Range<usize>,
    acc: &mut Accumulator,
    v: S,
) -> Vec<u64> {
    let x0 = &grid.key;
    let start = &grid.start;
    let nb = grid.neighbours.len();
    let (mut lo, mut hi) = ([0usize; MAX_NEIGHBOURS], [0usize; MAX_NEIGHBOURS]);
    let mut tile = Tile::new(k.cols.len());
    // The column holding range.start.
    let mut c = start.partition_point(|&p| p <= range.start) - 1;
    let mut s = range.start;
    while s < range.end {
        while start[c + 1] <= s {
            c += 1;
        }
        let col_end = start[c + 1];
        let seg_end = col_end.min(range.end);
        // Windows of the first query of this column segment by binary search; later tiles
        // of the column (p₀ non-decreasing) only move them forward.
        let (a, z) = (x0[s] - grid.half_width, x0[s] + grid.half_width);
        for (j, &off) in grid.neighbours.iter().enumerate() {
            let (p, q) = (start[c + off], start[c + off + 1]);
            lo[j] = p + x0[p..q].partition_point(|&v| v < a);
            hi[j] = p + x0[p..q].partition_point(|&v| v <= z);
        }
        let mut hi_own = s + 1 + x0[s + 1..col_end].partition_point(|&v| v <= z);
        let mut s0 = s;
        while s0 < seg_end {
            let s1 = (s0 + TILE).min(seg_end);
            tile.len = s1 - s0;
            // The union of the tile's windows: from the first query's lower bound to the
            // last query's upper bound (the extra candidates are rejected by distance).
            let (a, z) = (x0[s0] - grid.half_width, x0[s1 - 1] + grid.half_width);
            while hi_own < col_end && x0[hi_own] <= z {
                hi_own += 1;
            }
            // Own column: query s pairs with the later vectors t > s only.
            for (t, s) in (s0..s1).enumerate() {
                let tq = if MASK { k.time[s] } else { 0.0 };
                tile.set(t, k.cols, s, tq, s + 1, hi_own);
            }
            v.scan_tile::<MAX, M, MASK>(k, &tile, s0 + 1, hi_own, false, acc);
            for j in 0..nb {
                let end = start[c + grid.neighbours[j] + 1];
                while lo[j] < end && x0[lo[j]] < a {
                    lo[j] += 1;
                }
                while hi[j] < end && x0[hi[j]] <= z {
                    hi[j] += 1;
                }
                for t in 0..tile.len {
                    tile.lo[t] = lo[j];
                    tile.hi[t] = hi[j];
                }
                v.scan_tile::<MAX, M, MASK>(k, &tile, lo[j], hi[j], true, acc);
            }
            s0 = s1;
        }
        s = seg_end;
    }
    v.flush(acc, k.binner);
    acc.take_histogram()
}

/// Histogram slots per copy: `MAX_RADII`, a power of two, so a masked bin index needs no
/// bounds check.
const SLOTS: usize = MAX_RADII;

/// The squared distances within `r_max` waiting to be binned, and the histograms. Reused
/// from block to block (each block's counts are taken out in block order).
struct Accumulator {
    /// Squared distances of the pending pairs (written for every candidate, advanced only
    /// for those within `r_max`: no branch per candidate).
    dist: Vec<f64>,
    len: usize,
    /// The bins of the queued distances (scratch of the vectorised flush).
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    bins: Vec<u64>,
    /// `COPIES` histograms; only the first `nbins` slots of each are used.
    hist: Box<[[u64; SLOTS]; COPIES]>,
    nbins: usize,
}

impl Accumulator {
    fn new(nbins: usize) -> Self {
        debug_assert!(nbins <= SLOTS);
        Accumulator {
            dist: vec![0.0; PENDING + LANES],
            len: 0,
            bins: vec![0; PENDING + LANES],
            hist: Box::new([[0; SLOTS]; COPIES]),
            nbins,
        }
    }

    /// Bins the pending distances (branch-free), entry e into copy e mod `COPIES`.
    fn flush(&mut self, binner: &Binner) {
        if binner.corrections <= 1 {
            self.flush_with(|d| binner.bin_one(d));
        } else {
            self.flush_with(|d| binner.bin_any(d));
        }
    }

    #[inline(always)]
    fn flush_with(&mut self, bin: impl Fn(f64) -> usize) {
        let dist = &self.dist[..self.len];
        #[cfg(test)]
        stats::KEPT.fetch_add(self.len as u64, std::sync::atomic::Ordering::Relaxed);
        let h = &mut *self.hist;
        let mut chunks = dist.chunks_exact(COPIES);
        for ch in &mut chunks {
            for c in 0..COPIES {
                h[c][bin(ch[c]) & (SLOTS - 1)] += 1;
            }
        }
        for &d in chunks.remainder() {
            h[0][bin(d) & (SLOTS - 1)] += 1;
        }
        self.len = 0;
    }

    /// Returns the summed histogram and clears it for the next block (the queue must
    /// have been flushed).
    fn take_histogram(&mut self) -> Vec<u64> {
        debug_assert_eq!(self.len, 0);
        let out = (0..self.nbins)
            .map(|k| self.hist.iter().map(|h| h[k]).sum())
            .collect();
        for h in self.hist.iter_mut() {
            h[..self.nbins].fill(0);
        }
        out
    }
}

/// Queues the squared distances within `r_max` between each query t of `tile` and the
/// vectors `max(lo, tile.lo[t]) .. min(hi, tile.hi[t])` of the kernel's columns, binning
/// whenever the queue fills. With `MASK`, pairs whose original indices differ by at most the
/// Theiler window are dropped. Each block of `LANES` candidates is read once for the whole
/// tile.
#[inline(always)]
fn scan_tile<const MAX: bool, const M: usize, const MASK: bool, S: Scan>(
    k: &Kernel,
    tile: &Tile,
    lo: usize,
    hi: usize,
    acc: &mut Accumulator,
    v: S,
) {
    let m = if M > 0 { M } else { k.cols.len() };
    let cols = &k.cols[..m];
    #[cfg(test)]
    stats::CANDIDATES.fetch_add(
        (0..tile.len)
            .map(|t| tile.hi[t].min(hi).saturating_sub(tile.lo[t].max(lo)) as u64)
            .sum(),
        std::sync::atomic::Ordering::Relaxed,
    );
    // The queue length is kept in a register (through `acc.len` every store would wait for
    // the previous one: the loop-carried chain would run through memory).
    let mut len = acc.len;
    let mut j = lo;
    while j < hi {
        for t in 0..tile.len {
            // The admissible lanes of this block for query t.
            let (a, b) = (tile.lo[t].max(j), tile.hi[t].min(hi).min(j + LANES));
            if a >= b {
                continue;
            }
            let q = &tile.query(t)[..m];
            let mut d = [0.0f64; LANES];
            for (col, &qa) in cols.iter().zip(q) {
                let x: &[f64; LANES] = col[j..j + LANES].try_into().expect("padded columns");
                for u in 0..LANES {
                    let e = x[u] - qa;
                    if MAX {
                        d[u] = d[u].max(e * e);
                    } else {
                        d[u] += e * e;
                    }
                }
            }
            if MASK {
                let tt: &[f64; LANES] = k.time[j..j + LANES].try_into().expect("padded times");
                for u in 0..LANES {
                    if (tt[u] - tile.tq[t]).abs() <= k.window {
                        d[u] = f64::INFINITY;
                    }
                }
            }
            // Drop the lanes outside the query's range (only at the ends of a window).
            if a > j || b < j + LANES {
                for (u, du) in d.iter_mut().enumerate() {
                    if j + u < a || j + u >= b {
                        *du = f64::INFINITY;
                    }
                }
            }
            // Branch-free compaction: every candidate is written, only those within r_max
            // advance the queue (at step u at most u entries were kept, so n ≤ u < LANES).
            let dist: &mut [f64; LANES] = (&mut acc.dist[len..len + LANES])
                .try_into()
                .expect("room for LANES");
            let mut n = 0;
            for u in 0..LANES {
                dist[n % LANES] = d[u];
                n += (d[u] <= k.rmax2) as usize;
            }
            len += n;
            if len > PENDING {
                acc.len = len;
                v.flush(acc, k.binner);
                len = 0;
            }
        }
        j += LANES;
    }
    acc.len = len;
}

/// Work counters of the kernel (test builds only; read by the timing test).
#[cfg(test)]
pub(super) mod stats {
    use std::sync::atomic::AtomicU64;
    /// Candidate pairs whose distance was computed.
    pub(crate) static CANDIDATES: AtomicU64 = AtomicU64::new(0);
    /// Pairs within `r_max` that were binned.
    pub(crate) static KEPT: AtomicU64 = AtomicU64::new(0);
}
