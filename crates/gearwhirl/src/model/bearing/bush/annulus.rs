//! Plane-strain annulus finite-element model of the bush and its circulant 1-D influence
//! coefficients. Element and boundary conditions: the [parent module](super) docs and
//! `docs/theory-bush.md` §2–§3.

use super::{BushError, BushMaterial, Compliance};
use crate::error::{require_count_at_least, require_positive, InputError};
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::Llt;
use faer::sparse::{SparseColMat, Triplet};
use faer::{MatMut, Side};
use std::f64::consts::TAU;

/// Gauss points of the 2 × 2 rule on [−1, 1].
const GAUSS_2: [f64; 2] = [-0.577_350_269_189_625_8, 0.577_350_269_189_625_8];

/// Finite-element resolution of the annulus behind a [`CirculantCompliance`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AnnulusMesh {
    /// Elements per fluid cell around the circumference (≥ 1): the FE mesh has
    /// n·`elements_per_cell` elements around, and fluid node k is FE node k·`elements_per_cell`.
    pub elements_per_cell: usize,
    /// Elements through the bush thickness (≥ 1).
    pub radial_elements: usize,
}

impl Default for AnnulusMesh {
    /// 2 elements per fluid cell, 6 through the thickness: on the spec's nitrile bush at
    /// n = 144 the deformation under a smooth (Ocvirk) load is within 0.2 % of the (8, 24)
    /// mesh and the uniform-load compliance within 1.2e-5; the near-field entries of the
    /// column itself differ by 2.4 % (test `circulant_column_converges_under_refinement`).
    fn default() -> Self {
        Self {
            elements_per_cell: 2,
            radial_elements: 6,
        }
    }
}

impl AnnulusMesh {
    /// Checks both counts are ≥ 1.
    pub fn validate(&self) -> Result<(), InputError> {
        require_count_at_least("bush.mesh.elements_per_cell", self.elements_per_cell, 1)?;
        require_count_at_least("bush.mesh.radial_elements", self.radial_elements, 1)
    }
}

/// Finite-element model of a plane-strain annulus R ≤ r ≤ R + t whose outer surface is fixed
/// (bonded to a rigid housing) and whose inner surface carries a radial pressure.
///
/// Unknowns: the polar displacement components (u_r, u_Θ) at the nodes of a uniform
/// (r, Θ) grid, periodic in Θ, interpolated bilinearly in (r, Θ) over each element (so the
/// circular geometry is exact). Strains ε_rr = ∂u_r/∂r, ε_ΘΘ = (u_r + ∂u_Θ/∂Θ)/r,
/// γ = ∂u_r/∂Θ/r + ∂u_Θ/∂r − u_Θ/r. Stiffness ∫ Bᵀ D B r dr dΘ with selective reduced
/// integration (the shear-modulus part by the 2 × 2 Gauss rule, the λ (dilatational) part
/// at the element centre), which removes volumetric locking as ν → ½. The stiffness is
/// symmetric positive definite; it is factorised once (sparse Cholesky, `faer`) and reused
/// for every load.
pub struct AnnulusModel {
    material: BushMaterial,
    radius_m: f64,
    n_theta: usize,
    n_radial: usize,
    llt: Llt<usize, f64>,
}

impl std::fmt::Debug for AnnulusModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AnnulusModel")
            .field("material", &self.material)
            .field("radius_m", &self.radius_m)
            .field("n_theta", &self.n_theta)
            .field("n_radial", &self.n_radial)
            .finish_non_exhaustive()
    }
}

impl AnnulusModel {
    /// Builds and factorises the model: bush bore radius `radius_m` (the journal-side
    /// surface, m), `n_theta` elements around (≥ 8), `n_radial` through the thickness (≥ 1).
    pub fn new(
        material: &BushMaterial,
        radius_m: f64,
        n_theta: usize,
        n_radial: usize,
    ) -> Result<Self, BushError> {
        material.validate()?;
        require_positive("bush.radius_m", radius_m)?;
        require_count_at_least("bush.mesh.theta_elements", n_theta, 8)?;
        require_count_at_least("bush.mesh.radial_elements", n_radial, 1)?;
        let (lam, mu) = (material.lame_lambda_pa(), material.shear_modulus_pa());
        let hr = material.thickness_m / n_radial as f64;
        let dth = TAU / n_theta as f64;
        let ndof = 2 * n_theta * n_radial;
        let mut triplets = Vec::with_capacity(n_theta * n_radial * 36);
        let dof = |rb: usize, ta: usize, c: usize| -> Option<usize> {
            (rb < n_radial).then(|| 2 * (rb * n_theta + ta % n_theta) + c)
        };
        for b in 0..n_radial {
            let r0 = radius_m + hr * b as f64;
            let ke = element_stiffness(r0, hr, dth, lam, mu);
            for a in 0..n_theta {
                let mut idx = [None; 8];
                for (corner, (ir, it)) in CORNERS.iter().enumerate() {
                    for c in 0..2 {
                        idx[2 * corner + c] = dof(b + ir, a + it, c);
                    }
                }
                for (p, ip) in idx.iter().enumerate() {
                    let Some(ip) = *ip else { continue };
                    for (q, iq) in idx.iter().enumerate() {
                        let Some(iq) = *iq else { continue };
                        if ip >= iq {
                            triplets.push(Triplet::new(ip, iq, ke[p][q]));
                        }
                    }
                }
            }
        }
        let k = SparseColMat::<usize, f64>::try_new_from_triplets(ndof, ndof, &triplets)
            .map_err(|e| BushError::Factorisation(format!("{e:?}")))?;
        let llt = k
            .sp_cholesky(Side::Lower)
            .map_err(|e| BushError::Factorisation(e.to_string()))?;
        Ok(Self {
            material: *material,
            radius_m,
            n_theta,
            n_radial,
            llt,
        })
    }

    /// Elements around the circumference (= inner-surface nodes).
    pub fn theta_elements(&self) -> usize {
        self.n_theta
    }

    /// Elements through the thickness.
    pub fn radial_elements(&self) -> usize {
        self.n_radial
    }

    /// Solves for the nodal radial loads `load_n_per_rad` on the inner-surface nodes
    /// (generalised force per radian of node a's u_r, N/m of axial length per rad; length
    /// `theta_elements()`), returns u_r (m) at the inner-surface nodes Θ_a = a·2π/n_theta.
    pub fn solve_nodal_loads(&self, load: &[f64]) -> Result<Vec<f64>, InputError> {
        if load.len() != self.n_theta {
            return Err(InputError::range(
                "bush.load.len",
                load.len(),
                format!("= {} (inner-surface nodes)", self.n_theta),
            ));
        }
        let ndof = 2 * self.n_theta * self.n_radial;
        let mut rhs = vec![0.0; ndof];
        for (a, f) in load.iter().enumerate() {
            rhs[2 * a] = *f;
        }
        self.llt
            .solve_in_place(MatMut::from_column_major_slice_mut(&mut rhs, ndof, 1));
        Ok((0..self.n_theta).map(|a| rhs[2 * a]).collect())
    }

    /// Radial displacement u_r (m) of the inner-surface nodes under a pressure (Pa) that is
    /// piecewise linear between the given nodal values (consistent nodal loads
    /// RΔΘ(p_{a−1} + 4p_a + p_{a+1})/6).
    pub fn solve_nodal_pressure(&self, pressure_pa: &[f64]) -> Result<Vec<f64>, InputError> {
        let n = self.n_theta;
        if pressure_pa.len() != n {
            return Err(InputError::range(
                "bush.pressure.len",
                pressure_pa.len(),
                format!("= {n} (inner-surface nodes)"),
            ));
        }
        let w = self.radius_m * TAU / n as f64 / 6.0;
        let load: Vec<f64> = (0..n)
            .map(|a| {
                w * (pressure_pa[(a + n - 1) % n] + 4.0 * pressure_pa[a] + pressure_pa[(a + 1) % n])
            })
            .collect();
        self.solve_nodal_loads(&load)
    }

    /// The radial deformation at the n fluid nodes Θ_k = k·2π/n (FE node k·s, with
    /// s = theta_elements/n an integer) under a unit pressure (1 Pa) on fluid cell `l`,
    /// Θ ∈ [Θ_l − π/n, Θ_l + π/n]: column l of the influence matrix D, m/Pa. Consistent
    /// loads: the exact integral of each inner node's hat function over the cell.
    pub fn cell_response(&self, n: usize, l: usize) -> Result<Vec<f64>, InputError> {
        if n == 0 || !self.n_theta.is_multiple_of(n) || l >= n {
            return Err(InputError::range(
                "bush.cells",
                format!("n = {n}, l = {l}"),
                format!("n divides {} and l < n", self.n_theta),
            ));
        }
        let s = self.n_theta / n;
        let nt = self.n_theta as isize;
        let half = 0.5 * s as f64;
        let scale = self.radius_m * TAU / self.n_theta as f64;
        let centre = (l * s) as isize;
        let load: Vec<f64> = (0..nt)
            .map(|a| {
                let mut d = (a - centre).rem_euclid(nt);
                if d > nt / 2 {
                    d -= nt;
                }
                let d = d as f64;
                scale * (hat_cdf(half - d) - hat_cdf(-half - d))
            })
            .collect();
        let u = self.solve_nodal_loads(&load)?;
        Ok((0..n).map(|k| u[k * s]).collect())
    }
}

/// ∫_{−∞}^{y} max(0, 1 − |x|) dx.
fn hat_cdf(y: f64) -> f64 {
    if y <= -1.0 {
        0.0
    } else if y <= 0.0 {
        0.5 * (1.0 + y) * (1.0 + y)
    } else if y <= 1.0 {
        1.0 - 0.5 * (1.0 - y) * (1.0 - y)
    } else {
        1.0
    }
}

/// Element corners as (radial, circumferential) offsets.
const CORNERS: [(usize, usize); 4] = [(0, 0), (1, 0), (1, 1), (0, 1)];

/// Stiffness of the element r0 ≤ r ≤ r0 + hr, Θ over dth (dofs: corner-major, u_r then u_Θ).
fn element_stiffness(r0: f64, hr: f64, dth: f64, lam: f64, mu: f64) -> [[f64; 8]; 8] {
    let mut ke = [[0.0; 8]; 8];
    // B rows (ε_rr, ε_ΘΘ, γ) at (ξ, η), and the area factor r dr dΘ.
    let bmat = |xi: f64, eta: f64| -> ([[f64; 8]; 3], f64) {
        let r = r0 + 0.5 * hr * (1.0 + xi);
        let mut b = [[0.0; 8]; 3];
        for (c, (ir, it)) in CORNERS.iter().enumerate() {
            let (sr, st) = (2.0 * *ir as f64 - 1.0, 2.0 * *it as f64 - 1.0);
            let n = 0.25 * (1.0 + sr * xi) * (1.0 + st * eta);
            let dndr = 0.25 * sr * (1.0 + st * eta) * 2.0 / hr;
            let dndt = 0.25 * st * (1.0 + sr * xi) * 2.0 / dth;
            b[0][2 * c] = dndr;
            b[1][2 * c] = n / r;
            b[2][2 * c] = dndt / r;
            b[1][2 * c + 1] = dndt / r;
            b[2][2 * c + 1] = dndr - n / r;
        }
        (b, r * 0.25 * hr * dth)
    };
    for &xi in &GAUSS_2 {
        for &eta in &GAUSS_2 {
            let (b, w) = bmat(xi, eta);
            let dmu = [2.0 * mu, 2.0 * mu, mu];
            for p in 0..8 {
                for q in 0..8 {
                    let mut s = 0.0;
                    for row in 0..3 {
                        s += b[row][p] * dmu[row] * b[row][q];
                    }
                    ke[p][q] += w * s;
                }
            }
        }
    }
    let (b, w) = bmat(0.0, 0.0);
    let w = 4.0 * w * lam;
    for p in 0..8 {
        for q in 0..8 {
            ke[p][q] += w * (b[0][p] + b[1][p]) * (b[0][q] + b[1][q]);
        }
    }
    ke
}

/// The 1-D influence coefficients D(Θ_k, Θ_l) of the bush (plane-strain annulus in a rigid
/// housing) on n equally spaced nodes Θ_k = k·2π/n, for the z-mean pressure of the dynamics
/// (spec §5.6). D_kl (m/Pa) is the radial deformation at node k under 1 Pa on cell l.
///
/// The annulus and its mesh are invariant under the rotation Θ → Θ + 2π/n, which maps
/// cell l to cell l + 1 and node k to node k + 1, so D_{k+1,l+1} = D_kl: D is **circulant**
/// and one column c_d = D_{d,0} defines it, D_kl = c_{(k−l) mod n}. The reflection
/// Θ → −Θ also maps the mesh onto itself, so c_d = c_{n−d} and D is symmetric
/// (Maxwell–Betti). Only that column is computed (one FE solve) and stored.
#[derive(Debug, Clone, PartialEq)]
pub struct CirculantCompliance {
    column: Vec<f64>,
}

impl CirculantCompliance {
    /// Computes the column from the FE model of `material` with bore radius `radius_m` on
    /// `n` nodes (≥ 8) at the resolution `mesh`.
    pub fn from_fe(
        material: &BushMaterial,
        radius_m: f64,
        n: usize,
        mesh: AnnulusMesh,
    ) -> Result<Self, BushError> {
        require_count_at_least("bush.nodes", n, 8)?;
        mesh.validate()?;
        let model = AnnulusModel::new(
            material,
            radius_m,
            n * mesh.elements_per_cell,
            mesh.radial_elements,
        )?;
        Ok(Self {
            column: model.cell_response(n, 0)?,
        })
    }

    /// A circulant compliance from its first column c_d = D_{d,0} (m/Pa), e.g. a stored one.
    pub fn from_column(column: Vec<f64>) -> Result<Self, InputError> {
        require_count_at_least("bush.column.len", column.len(), 1)?;
        for (d, c) in column.iter().enumerate() {
            crate::error::require_finite(format_args!("bush.column[{d}]"), *c)?;
        }
        Ok(Self { column })
    }

    /// Number of nodes n.
    pub fn len(&self) -> usize {
        self.column.len()
    }

    /// Always false (n ≥ 1); for clippy's `len_without_is_empty`.
    pub fn is_empty(&self) -> bool {
        self.column.is_empty()
    }

    /// The stored column c_d = D_{d,0}, m/Pa.
    pub fn column(&self) -> &[f64] {
        &self.column
    }

    /// D_kl, m/Pa (k, l < n).
    pub fn coefficient(&self, k: usize, l: usize) -> f64 {
        let n = self.column.len();
        self.column[(k + n - l % n) % n]
    }

    /// Deformation under a uniform pressure, Σ_l D_kl (m/Pa): the compliance of the k = 0
    /// harmonic.
    pub fn uniform_compliance(&self) -> f64 {
        self.column.iter().sum()
    }

    /// δ = D·p on the n nodes: `deformation_m[k] = Σ_l c_{(k−l) mod n} pressure_pa[l]`.
    /// O(n²) multiply–adds (≈ 2·10⁴ at n = 144), no allocation, no modulo in the loop.
    /// (The FFT would make it O(n log n) but needs scratch space; at n ≤ 180 the direct sum
    /// is faster.)
    ///
    /// # Panics
    /// If either slice's length differs from n (a programming error).
    pub fn apply(&self, pressure_pa: &[f64], deformation_m: &mut [f64]) {
        let n = self.column.len();
        assert_eq!(
            pressure_pa.len(),
            n,
            "CirculantCompliance::apply: pressure length"
        );
        assert_eq!(
            deformation_m.len(),
            n,
            "CirculantCompliance::apply: output length"
        );
        let c = &self.column;
        for (k, out) in deformation_m.iter_mut().enumerate() {
            // l ≤ k: c[k − l]; l > k: c[k + n − l].
            let head: f64 = c[..=k]
                .iter()
                .rev()
                .zip(&pressure_pa[..=k])
                .map(|(a, b)| a * b)
                .sum();
            let tail: f64 = c[k + 1..]
                .iter()
                .rev()
                .zip(&pressure_pa[k + 1..])
                .map(|(a, b)| a * b)
                .sum();
            *out = head + tail;
        }
    }
}

impl Compliance for CirculantCompliance {
    fn deform(&mut self, pressure_pa: &[f64], deformation_m: &mut [f64]) {
        self.apply(pressure_pa, deformation_m);
    }
}
