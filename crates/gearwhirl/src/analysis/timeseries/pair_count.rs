//! The pair-counting kernel of the correlation sum (see [`super::correlation`] for the
//! method): a grid of cells of side `≥ r_max`, a vectorised distance loop over contiguous
//! strips of cells, a branch-free queue of the pairs within `r_max`, and a table-driven
//! binning of the queue. Deterministic: integer histograms of fixed blocks, summed in
//! block order.

use super::correlation::MAX_CELLS_PER_VECTOR;
use rayon::prelude::*;

/// Vectors per parallel work unit (fixed, so the decomposition never depends on the thread
/// count).
const BLOCK: usize = 512;

/// The grid is built on the first `min(m, GRID_AXES)` coordinates. On the W7 workload the
/// fraction of pairs examined falls from 19.5 % (2 axes) to 12.7 % (3) and 9.1 % (4); more
/// axes multiply the strips per vector (1 + (3^{g−1} − 1)/2) faster than they prune.
const GRID_AXES: usize = 4;

/// Distances computed per vectorised block.
const LANES: usize = 16;

/// The delay vectors sorted into a grid of cells on their first `g` coordinates.
struct Grid {
    /// Coordinates in cell order, one column per embedding coordinate.
    cols: Vec<Vec<f64>>,
    /// Original index of each cell-ordered vector.
    ids: Vec<u64>,
    /// Cell of each cell-ordered vector.
    cell: Vec<usize>,
    /// `start[c] .. start[c + 1]` is the range of cell `c`.
    start: Vec<usize>,
    /// Offsets (in cell ids) of the first cell of each forward strip of three cells along
    /// axis 0, relative to the query's cell minus one along axis 0.
    strips: Vec<usize>,
}

impl Grid {
    /// Grid on the first `g` coordinates with cells of side `≥ r_max`.
    fn new(series: &[f64], m: usize, tau: usize, n: usize, r_max: f64, g: usize) -> Grid {
        let coord = |i: usize, a: usize| series[i + a * tau];
        let mut lo = vec![f64::INFINITY; g];
        let mut hi = vec![f64::NEG_INFINITY; g];
        for a in 0..g {
            for i in 0..n {
                lo[a] = lo[a].min(coord(i, a));
                hi[a] = hi[a].max(coord(i, a));
            }
        }
        // Cell side ≥ r_max; enlarged until the padded grid is at most linear in n. The
        // cell index ⌊(x − min)/h⌋ is computed in floating point with a relative error of
        // a few ε on a quotient of at most `cap`, so a side larger than r_max by 16·ε·cap
        // guarantees that two coordinates within r_max never land two cells apart.
        let cap = MAX_CELLS_PER_VECTOR * n + 64;
        let mut h = r_max * (1.0 + 16.0 * f64::EPSILON * cap as f64);
        let dims = loop {
            let dims: Vec<usize> = (0..g)
                .map(|a| {
                    let cells = ((hi[a] - lo[a]) / h).floor();
                    // Cap before converting so a huge ratio cannot overflow.
                    cells.min(cap as f64) as usize + 3
                })
                .collect();
            let total = dims.iter().try_fold(1usize, |acc, &d| acc.checked_mul(d));
            match total {
                Some(t) if t <= cap => break dims,
                _ => h *= 1.5,
            }
        };
        let mut stride = vec![1usize; g];
        for a in 1..g {
            stride[a] = stride[a - 1] * dims[a - 1];
        }
        let total: usize = dims.iter().product();
        // Cell of each vector (axis 0 fastest), with an empty cell of padding on each side.
        let cell_of = |i: usize| -> usize {
            (0..g)
                .map(|a| {
                    let k = ((coord(i, a) - lo[a]) / h).floor() as usize + 1;
                    k.min(dims[a] - 2) * stride[a]
                })
                .sum()
        };
        let cells: Vec<usize> = (0..n).map(cell_of).collect();
        // Counting sort by cell (stable: original order within a cell).
        let mut start = vec![0usize; total + 1];
        for &c in &cells {
            start[c + 1] += 1;
        }
        for c in 0..total {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut order = vec![0usize; n];
        for (i, &c) in cells.iter().enumerate() {
            order[fill[c]] = i;
            fill[c] += 1;
        }
        let cols = (0..m)
            .map(|a| order.iter().map(|&i| coord(i, a)).collect())
            .collect();
        let ids = order.iter().map(|&i| i as u64).collect();
        let cell = order.iter().map(|&i| cells[i]).collect();
        // Forward strips: offsets (o_1 … o_{g−1}) ∈ {−1, 0, 1}^{g−1} whose most significant
        // non-zero component is positive; each strip covers o_0 = −1 … 1. The offset
        // relative to (query cell − 1) is positive, because the most significant offset
        // outweighs the lower ones, and stays inside the padded grid.
        let mut strips = Vec::new();
        let higher = g - 1;
        for code in 0..3usize.pow(higher as u32) {
            let mut offs = vec![0i64; higher];
            let mut c = code;
            for o in offs.iter_mut() {
                *o = (c % 3) as i64 - 1;
                c /= 3;
            }
            let positive = offs.iter().rev().find(|&&o| o != 0).is_some_and(|&o| o > 0);
            if positive {
                let off: i64 = offs
                    .iter()
                    .enumerate()
                    .map(|(k, &o)| o * stride[k + 1] as i64)
                    .sum();
                strips.push(off as usize);
            }
        }
        Grid {
            cols,
            ids,
            cell,
            start,
            strips,
        }
    }
}

/// Finds the bin of a squared distance `d ≤ r_max²`: the smallest `k` with `d ≤ r_k²`,
/// branch-free. A table indexed by the top bits of `d`'s IEEE representation (exponent
/// and the leading mantissa bits: a bucket of relative width ≤ 2^−b) gives the number of
/// squared radii below the bucket; `corrections` comparisons with the radii inside the
/// bucket finish the job. The bit count b is raised (up to a table of
/// [`MAX_BIN_TABLE`] entries) until each bucket holds at most one radius.
struct Binner {
    /// Squared radii, padded with +∞.
    r2: Vec<f64>,
    /// Bucket key of the smallest squared radius.
    key_min: u64,
    /// Largest bucket index.
    last: usize,
    shift: u32,
    /// Radii below each bucket.
    table: Vec<u16>,
    corrections: usize,
}

/// Largest bucket table of [`Binner`].
const MAX_BIN_TABLE: usize = 1 << 20;

impl Binner {
    fn new(radii: &[f64]) -> Binner {
        let r2: Vec<f64> = radii.iter().map(|r| r * r).collect();
        let (first, last) = (r2[0], r2[r2.len() - 1]);
        let mut shift = 52 - 8;
        loop {
            let key = |v: f64| v.to_bits() >> shift;
            let (kmin, kmax) = (key(first), key(last));
            let size = (kmax - kmin + 1) as usize;
            // Radii per bucket.
            let mut most = 0usize;
            let mut run = 0usize;
            for k in 0..r2.len() {
                run = if k > 0 && key(r2[k]) == key(r2[k - 1]) {
                    run + 1
                } else {
                    1
                };
                most = most.max(run);
            }
            let grow = most > 1 && shift > 20 && 2 * size <= MAX_BIN_TABLE;
            if !grow {
                // Radii below each bucket's lowest value, by one merge walk (O(size + nr)).
                let mut below = 0usize;
                let table = (0..size as u64)
                    .map(|b| {
                        let low = f64::from_bits((kmin + b) << shift);
                        while below < r2.len() && r2[below] < low {
                            below += 1;
                        }
                        below as u16
                    })
                    .collect();
                let mut padded = r2.clone();
                padded.resize(r2.len() + most + 1, f64::INFINITY);
                return Binner {
                    r2: padded,
                    key_min: kmin,
                    last: size - 1,
                    shift,
                    table,
                    corrections: most,
                };
            }
            shift -= 1;
        }
    }

    /// Number of radii.
    fn bins(&self) -> usize {
        self.r2.len() - self.corrections - 1
    }

    #[inline(always)]
    fn bin(&self, d: f64) -> usize {
        let key = (d.to_bits() >> self.shift).saturating_sub(self.key_min) as usize;
        let mut k = self.table[key.min(self.last)] as usize;
        if self.corrections == 1 {
            k += (d > self.r2[k]) as usize;
        } else {
            for _ in 0..self.corrections {
                k += (d > self.r2[k]) as usize;
            }
        }
        k
    }
}

/// Per-radius histogram of the admissible pairs: `h[k]` = pairs with
/// `r_{k−1}² < d² ≤ r_k²`.
pub(super) fn pair_histogram<const MAX: bool>(
    series: &[f64],
    m: usize,
    tau: usize,
    n: usize,
    w: usize,
    radii: &[f64],
) -> Vec<u64> {
    let nr = radii.len();
    let r_max = radii[nr - 1];
    let binner = Binner::new(radii);
    let rmax2 = r_max * r_max;
    let grid = Grid::new(series, m, tau, n, r_max, m.min(GRID_AXES));
    let blocks = n.div_ceil(BLOCK);
    let w = w as u64;
    let partial: Vec<Vec<u64>> = (0..blocks)
        .into_par_iter()
        .map(|b| {
            let range = b * BLOCK..((b + 1) * BLOCK).min(n);
            // Monomorphised for the common dimensions, so the loop over the coordinates is
            // unrolled; M = 0 is the general case.
            match m {
                1 => block::<MAX, 1>(&grid, range, rmax2, &binner, w),
                2 => block::<MAX, 2>(&grid, range, rmax2, &binner, w),
                3 => block::<MAX, 3>(&grid, range, rmax2, &binner, w),
                4 => block::<MAX, 4>(&grid, range, rmax2, &binner, w),
                5 => block::<MAX, 5>(&grid, range, rmax2, &binner, w),
                6 => block::<MAX, 6>(&grid, range, rmax2, &binner, w),
                _ => block::<MAX, 0>(&grid, range, rmax2, &binner, w),
            }
        })
        .collect();
    let mut hist = vec![0u64; nr];
    for h in &partial {
        for k in 0..nr {
            hist[k] += h[k];
        }
    }
    hist
}

/// The histogram of the pairs whose first vector (in cell order) is in `range`.
fn block<const MAX: bool, const M: usize>(
    grid: &Grid,
    range: std::ops::Range<usize>,
    rmax2: f64,
    binner: &Binner,
    w: u64,
) -> Vec<u64> {
    let m = grid.cols.len();
    let mut acc = Accumulator::new(binner.bins());
    let mut q = vec![0.0; m];
    for s in range {
        for (a, col) in grid.cols.iter().enumerate() {
            q[a] = col[s];
        }
        let c = grid.cell[s];
        acc.id = grid.ids[s];
        // Own cell after s, then the next cell along axis 0.
        let end = grid.start[c + 2];
        scan::<MAX, M>(grid, &q, s + 1, end, rmax2, binner, w, &mut acc);
        for &off in &grid.strips {
            let first = c - 1 + off;
            let (a, z) = (grid.start[first], grid.start[first + 3]);
            scan::<MAX, M>(grid, &q, a, z, rmax2, binner, w, &mut acc);
        }
        acc.flush(grid, binner, w);
    }
    acc.histogram()
}

/// Capacity of the buffer of candidate pairs within `r_max`.
const PENDING: usize = 1024;

/// Histogram copies: consecutive pairs go to different copies, so increments of the same
/// bin do not wait on each other.
const COPIES: usize = 4;

/// The pairs of one query within `r_max`, waiting to be binned, and the histograms.
struct Accumulator {
    /// Original index of the query.
    id: u64,
    /// Squared distances and cell-order positions of the pending pairs (written for every
    /// candidate, advanced only for those within `r_max`: no branch per candidate).
    dist: Vec<f64>,
    pos: Vec<u32>,
    len: usize,
    /// `COPIES` histograms of `nr + 1` bins; the last bin of each collects the pairs
    /// inside the Theiler window.
    hist: Vec<u64>,
    bins: usize,
}

impl Accumulator {
    fn new(nr: usize) -> Self {
        Accumulator {
            id: 0,
            dist: vec![0.0; PENDING + LANES],
            pos: vec![0; PENDING + LANES],
            len: 0,
            hist: vec![0; COPIES * (nr + 1)],
            bins: nr + 1,
        }
    }

    /// Bins the pending pairs (branch-free).
    fn flush(&mut self, grid: &Grid, binner: &Binner, w: u64) {
        let spare = self.bins - 1;
        for e in 0..self.len {
            let d = self.dist[e];
            let keep = grid.ids[self.pos[e] as usize].abs_diff(self.id) > w;
            let k = binner.bin(d);
            let k = if keep { k } else { spare };
            self.hist[(e % COPIES) * self.bins + k] += 1;
        }
        self.len = 0;
    }

    /// The summed histogram (without the spare bins).
    fn histogram(&self) -> Vec<u64> {
        (0..self.bins - 1)
            .map(|k| (0..COPIES).map(|c| self.hist[c * self.bins + k]).sum())
            .collect()
    }
}

/// Queues the pairs of the query `q` with the cell-ordered vectors `lo..hi` that are
/// within `r_max`, binning them whenever the queue fills.
#[inline]
fn scan<const MAX: bool, const M: usize>(
    grid: &Grid,
    q: &[f64],
    lo: usize,
    hi: usize,
    rmax2: f64,
    binner: &Binner,
    w: u64,
    acc: &mut Accumulator,
) {
    let m = if M > 0 { M } else { grid.cols.len() };
    let (cols, q) = (&grid.cols[..m], &q[..m]);
    let mut j = lo;
    while j + LANES <= hi {
        let mut d = [0.0f64; LANES];
        for a in 0..m {
            let x: &[f64; LANES] = cols[a][j..j + LANES].try_into().expect("block of LANES");
            let qa = q[a];
            for t in 0..LANES {
                let e = x[t] - qa;
                if MAX {
                    d[t] = d[t].max(e * e);
                } else {
                    d[t] += e * e;
                }
            }
        }
        // Branch-free compaction: every candidate is written, only those within r_max
        // advance the queue (at step t at most t entries were kept, so n ≤ t < LANES).
        let base = acc.len;
        let dist: &mut [f64; LANES] = (&mut acc.dist[base..base + LANES])
            .try_into()
            .expect("room for LANES");
        let pos: &mut [u32; LANES] = (&mut acc.pos[base..base + LANES])
            .try_into()
            .expect("room for LANES");
        let mut n = 0;
        for t in 0..LANES {
            dist[n.min(LANES - 1)] = d[t];
            pos[n.min(LANES - 1)] = (j + t) as u32;
            n += (d[t] <= rmax2) as usize;
        }
        acc.len += n;
        if acc.len > PENDING {
            acc.flush(grid, binner, w);
        }
        j += LANES;
    }
    for j in j..hi {
        let mut d = 0.0f64;
        for (col, &a) in grid.cols.iter().zip(q) {
            let e = col[j] - a;
            if MAX {
                d = d.max(e * e);
            } else {
                d += e * e;
            }
        }
        acc.dist[acc.len] = d;
        acc.pos[acc.len] = j as u32;
        acc.len += (d <= rmax2) as usize;
        if acc.len > PENDING {
            acc.flush(grid, binner, w);
        }
    }
}
