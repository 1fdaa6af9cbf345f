//! A k-d tree over delay vectors for nearest-neighbour, k-nearest and fixed-radius queries
//! with a Theiler exclusion: `O(N log N)` to build, about `O(log N)` per query in the low
//! dimensions of delay embeddings, `O(N·m)` memory.
//!
//! The tree splits at the median of the widest coordinate (`select_nth_unstable`, so the
//! build is deterministic) down to leaves of at most [`LEAF_SIZE`] points, and stores the
//! points in tree order so a leaf is contiguous in memory. Queries descend to the nearer
//! child first and visit the farther child only when the splitting plane is closer than the
//! current bound; the coordinate difference to the plane bounds both the Euclidean and the
//! maximum norm, so one pruning rule serves both metrics. Distances are handled squared
//! (`Σ d_k²` or `max d_k²`), so no square root is taken inside the search.

use super::Metric;

/// Largest number of points in a leaf. Small leaves prune better; 12 balances that against
/// the per-node overhead in 2–6 dimensions.
const LEAF_SIZE: usize = 12;

/// Marks a leaf in [`Node::axis`].
const LEAF: usize = usize::MAX;

#[derive(Debug, Clone, Copy)]
struct Node {
    /// Tree-order range of the node's points.
    start: usize,
    end: usize,
    /// Splitting coordinate, or [`LEAF`].
    axis: usize,
    /// Splitting value: left points have `x[axis] ≤ split`, right points `≥ split`.
    split: f64,
    left: usize,
    right: usize,
}

/// A k-d tree over `n` points of dimension `dim`.
#[derive(Debug, Clone)]
pub(crate) struct KdTree {
    dim: usize,
    metric: Metric,
    /// Points in tree order, row-major.
    points: Vec<f64>,
    /// Original index of each tree-ordered point.
    ids: Vec<usize>,
    nodes: Vec<Node>,
}

impl KdTree {
    /// Builds the tree over the row-major `points` (`points.len() / dim` points, index =
    /// row).
    pub(crate) fn new(points: &[f64], dim: usize, metric: Metric) -> Self {
        assert!(dim > 0 && points.len().is_multiple_of(dim));
        let n = points.len() / dim;
        let mut perm: Vec<usize> = (0..n).collect();
        let mut nodes = Vec::with_capacity(2 * n / LEAF_SIZE + 1);
        if n > 0 {
            build(points, dim, &mut perm, 0, n, &mut nodes);
        }
        let mut ordered = Vec::with_capacity(points.len());
        for &p in &perm {
            ordered.extend_from_slice(&points[p * dim..(p + 1) * dim]);
        }
        KdTree {
            dim,
            metric,
            points: ordered,
            ids: perm,
            nodes,
        }
    }

    /// Squared distance (`Σ d²` or `max d²`) from `q` to tree point `t`, or any value
    /// `≥ bound` once it is known to exceed `bound`.
    #[inline]
    fn dist2_bounded(&self, q: &[f64], t: usize, bound: f64) -> f64 {
        let p = &self.points[t * self.dim..(t + 1) * self.dim];
        let mut acc = 0.0f64;
        match self.metric {
            Metric::Euclidean => {
                for (a, b) in q.iter().zip(p) {
                    let d = a - b;
                    acc += d * d;
                    if acc > bound {
                        return acc;
                    }
                }
            }
            Metric::Maximum => {
                for (a, b) in q.iter().zip(p) {
                    let d = (a - b) * (a - b);
                    if d > acc {
                        acc = d;
                        if acc > bound {
                            return acc;
                        }
                    }
                }
            }
        }
        acc
    }

    /// The nearest point to `q` (original index and *squared* distance) among the points
    /// whose index is not excluded by `exclude` and whose squared distance exceeds
    /// `min_d2` (0 skips exact repeats; a negative value accepts them); ties go to the
    /// first found. `None` when no point qualifies.
    pub(crate) fn nearest(
        &self,
        q: &[f64],
        min_d2: f64,
        exclude: impl Fn(usize) -> bool + Copy,
    ) -> Option<(usize, f64)> {
        let mut best = (usize::MAX, f64::INFINITY);
        if !self.nodes.is_empty() {
            self.nearest_in(0, q, min_d2, exclude, &mut best);
        }
        (best.0 != usize::MAX).then_some(best)
    }

    fn nearest_in(
        &self,
        node: usize,
        q: &[f64],
        min_d2: f64,
        exclude: impl Fn(usize) -> bool + Copy,
        best: &mut (usize, f64),
    ) {
        let nd = self.nodes[node];
        if nd.axis == LEAF {
            for t in nd.start..nd.end {
                let id = self.ids[t];
                if exclude(id) {
                    continue;
                }
                let d = self.dist2_bounded(q, t, best.1);
                if d < best.1 && d > min_d2 {
                    *best = (id, d);
                }
            }
            return;
        }
        let diff = q[nd.axis] - nd.split;
        let (near, far) = if diff < 0.0 {
            (nd.left, nd.right)
        } else {
            (nd.right, nd.left)
        };
        self.nearest_in(near, q, min_d2, exclude, best);
        if diff * diff < best.1 {
            self.nearest_in(far, q, min_d2, exclude, best);
        }
    }

    /// The `k` nearest admissible points to `q`, nearest first, as (original index, squared
    /// distance), written into `out` (cleared first; fewer than `k` when fewer are
    /// admissible).
    pub(crate) fn k_nearest(
        &self,
        q: &[f64],
        k: usize,
        exclude: impl Fn(usize) -> bool + Copy,
        out: &mut Vec<(usize, f64)>,
    ) {
        out.clear();
        if k == 0 || self.nodes.is_empty() {
            return;
        }
        self.k_nearest_in(0, q, k, exclude, out);
    }

    fn k_nearest_in(
        &self,
        node: usize,
        q: &[f64],
        k: usize,
        exclude: impl Fn(usize) -> bool + Copy,
        out: &mut Vec<(usize, f64)>,
    ) {
        let bound = |out: &Vec<(usize, f64)>| {
            if out.len() < k {
                f64::INFINITY
            } else {
                out[k - 1].1
            }
        };
        let nd = self.nodes[node];
        if nd.axis == LEAF {
            for t in nd.start..nd.end {
                let id = self.ids[t];
                if exclude(id) {
                    continue;
                }
                let b = bound(out);
                let d = self.dist2_bounded(q, t, b);
                if d < b {
                    let pos = out.partition_point(|e| e.1 <= d);
                    out.insert(pos, (id, d));
                    out.truncate(k);
                }
            }
            return;
        }
        let diff = q[nd.axis] - nd.split;
        let (near, far) = if diff < 0.0 {
            (nd.left, nd.right)
        } else {
            (nd.right, nd.left)
        };
        self.k_nearest_in(near, q, k, exclude, out);
        if diff * diff < bound(out) {
            self.k_nearest_in(far, q, k, exclude, out);
        }
    }

    /// Appends to `out` the original indices of the admissible points within squared
    /// distance `r2` of `q` (`≤ r2`), in tree order.
    pub(crate) fn within(
        &self,
        q: &[f64],
        r2: f64,
        exclude: impl Fn(usize) -> bool + Copy,
        out: &mut Vec<usize>,
    ) {
        if !self.nodes.is_empty() {
            self.within_in(0, q, r2, exclude, out);
        }
    }

    fn within_in(
        &self,
        node: usize,
        q: &[f64],
        r2: f64,
        exclude: impl Fn(usize) -> bool + Copy,
        out: &mut Vec<usize>,
    ) {
        let nd = self.nodes[node];
        if nd.axis == LEAF {
            for t in nd.start..nd.end {
                let id = self.ids[t];
                if !exclude(id) && self.dist2_bounded(q, t, r2) <= r2 {
                    out.push(id);
                }
            }
            return;
        }
        let diff = q[nd.axis] - nd.split;
        let (near, far) = if diff < 0.0 {
            (nd.left, nd.right)
        } else {
            (nd.right, nd.left)
        };
        self.within_in(near, q, r2, exclude, out);
        if diff * diff <= r2 {
            self.within_in(far, q, r2, exclude, out);
        }
    }
}

/// Builds the subtree over `perm[lo..hi]`, returns its node index.
fn build(
    points: &[f64],
    dim: usize,
    perm: &mut [usize],
    lo: usize,
    hi: usize,
    nodes: &mut Vec<Node>,
) -> usize {
    let id = nodes.len();
    nodes.push(Node {
        start: lo,
        end: hi,
        axis: LEAF,
        split: 0.0,
        left: 0,
        right: 0,
    });
    if hi - lo <= LEAF_SIZE {
        return id;
    }
    // Widest coordinate of the node's bounding box.
    let (mut axis, mut widest) = (0, -1.0);
    for a in 0..dim {
        let (mut mn, mut mx) = (f64::INFINITY, f64::NEG_INFINITY);
        for &p in &perm[lo..hi] {
            let v = points[p * dim + a];
            mn = mn.min(v);
            mx = mx.max(v);
        }
        if mx - mn > widest {
            widest = mx - mn;
            axis = a;
        }
    }
    if widest <= 0.0 {
        // All points coincide: one (large) leaf.
        return id;
    }
    let mid = lo + (hi - lo) / 2;
    perm[lo..hi].select_nth_unstable_by(mid - lo, |&a, &b| {
        points[a * dim + axis].total_cmp(&points[b * dim + axis])
    });
    let split = points[perm[mid] * dim + axis];
    let left = build(points, dim, perm, lo, mid, nodes);
    let right = build(points, dim, perm, mid, hi, nodes);
    let nd = &mut nodes[id];
    nd.axis = axis;
    nd.split = split;
    nd.left = left;
    nd.right = right;
    id
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::testing::SplitMix64;

    fn brute_dist2(a: &[f64], b: &[f64], metric: Metric) -> f64 {
        let it = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y));
        match metric {
            Metric::Euclidean => it.sum(),
            Metric::Maximum => it.fold(0.0, f64::max),
        }
    }

    /// Oracle: brute-force search over all points (exact agreement of distances: the same
    /// squared differences are summed in the same order).
    #[test]
    fn queries_agree_with_brute_force() {
        let mut rng = SplitMix64(11);
        for (dim, metric) in [
            (1, Metric::Euclidean),
            (3, Metric::Euclidean),
            (4, Metric::Maximum),
        ] {
            let n = 700;
            let pts: Vec<f64> = (0..n * dim).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let tree = KdTree::new(&pts, dim, metric);
            let w = 5;
            let mut knn = Vec::new();
            let mut inside = Vec::new();
            for i in (0..n).step_by(7) {
                let q = &pts[i * dim..(i + 1) * dim];
                let excl = |j: usize| j.abs_diff(i) <= w;
                let mut all: Vec<(usize, f64)> = (0..n)
                    .filter(|&j| !excl(j))
                    .map(|j| (j, brute_dist2(q, &pts[j * dim..(j + 1) * dim], metric)))
                    .collect();
                all.sort_by(|a, b| a.1.total_cmp(&b.1));
                let (_, d) = tree.nearest(q, -1.0, excl).unwrap();
                assert_eq!(d, all[0].1);
                tree.k_nearest(q, 5, excl, &mut knn);
                let got: Vec<f64> = knn.iter().map(|e| e.1).collect();
                let want: Vec<f64> = all[..5].iter().map(|e| e.1).collect();
                assert_eq!(got, want);
                let r2 = all[20].1;
                inside.clear();
                tree.within(q, r2, excl, &mut inside);
                inside.sort_unstable();
                let mut want: Vec<usize> = all.iter().filter(|e| e.1 <= r2).map(|e| e.0).collect();
                want.sort_unstable();
                assert_eq!(inside, want);
            }
        }
    }

    /// Oracle: with every point excluded there is no neighbour (None, not a panic).
    #[test]
    fn all_excluded_gives_none() {
        let pts = [0.0, 1.0, 2.0];
        let tree = KdTree::new(&pts, 1, Metric::Euclidean);
        assert!(tree.nearest(&[0.5], -1.0, |_| true).is_none());
        // Exact repeats are skipped with min_d2 = 0.
        let pts = [0.0, 0.0, 3.0];
        let tree = KdTree::new(&pts, 1, Metric::Euclidean);
        assert_eq!(tree.nearest(&[0.0], 0.0, |j| j == 0), Some((2, 9.0)));
        assert_eq!(tree.nearest(&[0.0], -1.0, |j| j == 0), Some((1, 0.0)));
    }
}
