//! 2-D influence operator of the bush surface (Θ, z) for the static finite solver: the
//! flattened elastic layer on a rigid base, periodic in Θ, axial end faces restrained,
//! solved by the Fourier (layer) solution. See the [parent module](super) docs and
//! `docs/theory-bush.md` §4.

use super::{layer_compliance, BushMaterial, Compliance};
use crate::error::{require_count_at_least, require_positive, InputError};
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::f64::consts::{PI, TAU};
use std::sync::Arc;

/// The surface compliance of the bush on a uniform (Θ, z) grid: Θ_u = u·2π/N (u < N),
/// z_j = j·Δz, Δz = (L/2)/m, j = 0 (mid-plane) … m (edge). Pressures and deformations are
/// stored as `i·m + j` for j < m (the edge node j = m carries p = 0, as in the finite
/// solver, and its deformation is not returned) — the layout of
/// `finite::ReynoldsWorkspace::pressure`.
///
/// Model: the bush is flattened into a layer of thickness t on a rigid base (the housing),
/// with arc length x = RΘ (t ≪ R; the curvature error is O(t/R), measured against the
/// annulus FE in the tests). Periodicity in Θ gives Fourier modes e^{ikΘ}, ξ_x = k/R. The
/// mid-plane symmetry and **restrained end faces** (at z = ±L/2: no axial displacement and
/// no shear traction, i.e. the bush slides on rigid end plates) make the field even about
/// z = 0 and about z = L/2, so cos(qπz/(L/2)) modes, ξ_z = qπ/(L/2), are exact. Each mode
/// (k, q) deforms by [`layer_compliance`] at ξ = |(ξ_x, ξ_z)| (the normal response of an
/// isotropic layer depends only on |ξ|). The nodal pressures are taken as samples of the
/// band-limited field (trigonometric in Θ, cosine DCT-I in z): no cell-shape filter.
///
/// Precomputed: for every circumferential harmonic k ≤ N/2, the m × m axial influence
/// matrix A_k (Σ over the m + 1 cosine modes). Applying costs m FFTs of length N each way
/// plus N·m² complex multiply–adds, and allocates nothing.
pub struct SurfaceCompliance {
    material: BushMaterial,
    radius_m: f64,
    half_length_m: f64,
    n_theta: usize,
    n_axial: usize,
    /// A_k[j][j'] at (k·m + j)·m + j'.
    axial: Vec<f64>,
    fwd: Arc<dyn Fft<f64>>,
    inv: Arc<dyn Fft<f64>>,
    /// Scratch: uniform-grid pressure and deformation (i·m + j), spectrum (j·N + i),
    /// one axial line, FFT scratch.
    p_u: Vec<f64>,
    d_u: Vec<f64>,
    spec: Vec<Complex<f64>>,
    line: Vec<Complex<f64>>,
    fft_scratch: Vec<Complex<f64>>,
}

impl std::fmt::Debug for SurfaceCompliance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SurfaceCompliance")
            .field("material", &self.material)
            .field("radius_m", &self.radius_m)
            .field("half_length_m", &self.half_length_m)
            .field("n_theta", &self.n_theta)
            .field("n_axial", &self.n_axial)
            .finish_non_exhaustive()
    }
}

impl SurfaceCompliance {
    /// Builds the operator for a bush of bore radius `radius_m` and length 2·`half_length_m`
    /// on `n_theta` uniform circumferential nodes (even, ≥ 8) and `n_axial` axial intervals
    /// on the half length (≥ 1; use the finite solver's `grid.n_axial`).
    pub fn new(
        material: &BushMaterial,
        radius_m: f64,
        half_length_m: f64,
        n_theta: usize,
        n_axial: usize,
    ) -> Result<Self, InputError> {
        material.validate()?;
        require_positive("bush.radius_m", radius_m)?;
        require_positive("bush.half_length_m", half_length_m)?;
        require_count_at_least("bush.surface.n_theta", n_theta, 8)?;
        if !n_theta.is_multiple_of(2) {
            return Err(InputError::range("bush.surface.n_theta", n_theta, "even"));
        }
        require_count_at_least("bush.surface.n_axial", n_axial, 1)?;
        let (n, m) = (n_theta, n_axial);
        let nk = n / 2 + 1;
        // cos(qπj/m) for q, j = 0..=m and DCT-I weights.
        let w = |j: usize| if j == 0 || j == m { 0.5 } else { 1.0 };
        let cos: Vec<f64> = (0..=m)
            .flat_map(|q| (0..=m).map(move |j| (PI * (q * j) as f64 / m as f64).cos()))
            .collect();
        let mut axial = vec![0.0; nk * m * m];
        let mut mult = vec![0.0; m + 1];
        for k in 0..nk {
            let xk = k as f64 / radius_m;
            for (q, c) in mult.iter_mut().enumerate() {
                let xq = q as f64 * PI / half_length_m;
                *c = layer_compliance(material, xk.hypot(xq));
            }
            for j in 0..m {
                for jp in 0..m {
                    let mut s = 0.0;
                    for q in 0..=m {
                        s += w(q) * mult[q] * cos[q * (m + 1) + j] * cos[q * (m + 1) + jp];
                    }
                    axial[(k * m + j) * m + jp] = 2.0 / m as f64 * s * w(jp);
                }
            }
        }
        let mut planner = FftPlanner::new();
        let fwd = planner.plan_fft_forward(n);
        let inv = planner.plan_fft_inverse(n);
        let scratch_len = fwd
            .get_inplace_scratch_len()
            .max(inv.get_inplace_scratch_len());
        Ok(Self {
            material: *material,
            radius_m,
            half_length_m,
            n_theta: n,
            n_axial: m,
            axial,
            fwd,
            inv,
            p_u: vec![0.0; n * m],
            d_u: vec![0.0; n * m],
            spec: vec![Complex::new(0.0, 0.0); n * m],
            line: vec![Complex::new(0.0, 0.0); m],
            fft_scratch: vec![Complex::new(0.0, 0.0); scratch_len],
        })
    }

    /// Uniform circumferential nodes N.
    pub fn n_theta(&self) -> usize {
        self.n_theta
    }

    /// Axial intervals m on the half length.
    pub fn n_axial(&self) -> usize {
        self.n_axial
    }

    /// Axial spacing Δz = (L/2)/m, m.
    pub fn dz_m(&self) -> f64 {
        self.half_length_m / self.n_axial as f64
    }

    /// δ = D·p on the uniform grid (`i·m + j`, i < N, j < m). No allocation.
    ///
    /// # Panics
    /// If a slice length differs from N·m.
    pub fn apply_uniform(&mut self, pressure_pa: &[f64], deformation_m: &mut [f64]) {
        let (n, m) = (self.n_theta, self.n_axial);
        assert_eq!(
            pressure_pa.len(),
            n * m,
            "SurfaceCompliance: pressure length"
        );
        assert_eq!(
            deformation_m.len(),
            n * m,
            "SurfaceCompliance: output length"
        );
        for j in 0..m {
            let row = &mut self.spec[j * n..(j + 1) * n];
            for (i, s) in row.iter_mut().enumerate() {
                *s = Complex::new(pressure_pa[i * m + j], 0.0);
            }
            self.fwd.process_with_scratch(row, &mut self.fft_scratch);
        }
        for k in 0..n {
            let kk = k.min(n - k);
            for j in 0..m {
                self.line[j] = self.spec[j * n + k];
            }
            let a = &self.axial[kk * m * m..(kk + 1) * m * m];
            for j in 0..m {
                let mut acc = Complex::new(0.0, 0.0);
                for (coef, v) in a[j * m..(j + 1) * m].iter().zip(&self.line) {
                    acc += v * *coef;
                }
                self.spec[j * n + k] = acc;
            }
        }
        let scale = 1.0 / n as f64;
        for j in 0..m {
            let row = &mut self.spec[j * n..(j + 1) * n];
            self.inv.process_with_scratch(row, &mut self.fft_scratch);
            for (i, s) in row.iter().enumerate() {
                deformation_m[i * m + j] = s.re * scale;
            }
        }
    }

    /// δ = D·p on the finite solver's nodes: circumferential angles `theta` (rad, strictly
    /// increasing, spanning less than 2π, any start — the possibly stretched Θᵢ of
    /// `ReynoldsWorkspace::theta`), the same m axial intervals, index `i·m + j`. The
    /// pressure is interpolated (periodic, linear in Θ) to the uniform grid, deformed there
    /// and interpolated back. No allocation.
    ///
    /// # Panics
    /// If a slice length differs from `theta.len()`·m; `theta` is checked by
    /// [`SurfaceDeformer::new`].
    pub fn apply_nodes(&mut self, theta: &[f64], pressure_pa: &[f64], deformation_m: &mut [f64]) {
        let (n, m) = (self.n_theta, self.n_axial);
        let nf = theta.len();
        assert_eq!(
            pressure_pa.len(),
            nf * m,
            "SurfaceCompliance: pressure length"
        );
        assert_eq!(
            deformation_m.len(),
            nf * m,
            "SurfaceCompliance: output length"
        );
        let t0 = theta[0];
        let du = TAU / n as f64;
        for u in 0..n {
            let s = t0 + (u as f64 * du - t0).rem_euclid(TAU);
            let i = theta.partition_point(|&t| t <= s).max(1) - 1;
            let (inext, tnext) = if i + 1 < nf {
                (i + 1, theta[i + 1])
            } else {
                (0, t0 + TAU)
            };
            let f = ((s - theta[i]) / (tnext - theta[i])).clamp(0.0, 1.0);
            for j in 0..m {
                self.p_u[u * m + j] =
                    (1.0 - f) * pressure_pa[i * m + j] + f * pressure_pa[inext * m + j];
            }
        }
        let (mut p_u, mut d_u) = (std::mem::take(&mut self.p_u), std::mem::take(&mut self.d_u));
        self.apply_uniform(&p_u, &mut d_u);
        for (i, &t) in theta.iter().enumerate() {
            let s = t.rem_euclid(TAU) / du;
            let u = (s.floor() as usize).min(n - 1);
            let f = s - u as f64;
            let un = (u + 1) % n;
            for j in 0..m {
                deformation_m[i * m + j] = (1.0 - f) * d_u[u * m + j] + f * d_u[un * m + j];
            }
        }
        std::mem::swap(&mut self.p_u, &mut p_u);
        std::mem::swap(&mut self.d_u, &mut d_u);
    }
}

/// A [`SurfaceCompliance`] bound to the fluid nodes Θᵢ of one solve, as a [`Compliance`]
/// for [`super::couple`].
#[derive(Debug)]
pub struct SurfaceDeformer<'a> {
    surface: &'a mut SurfaceCompliance,
    theta: &'a [f64],
}

impl<'a> SurfaceDeformer<'a> {
    /// Binds `surface` to the nodes `theta` (rad): at least 4, finite, strictly increasing,
    /// spanning less than 2π.
    pub fn new(surface: &'a mut SurfaceCompliance, theta: &'a [f64]) -> Result<Self, InputError> {
        require_count_at_least("bush.theta.len", theta.len(), 4)?;
        for (i, w) in theta.windows(2).enumerate() {
            if w[1] <= w[0] || !w[0].is_finite() || !w[1].is_finite() {
                return Err(InputError::range(
                    format!("bush.theta[{}]", i + 1),
                    w[1],
                    format!("finite and > theta[{i}] = {}", w[0]),
                ));
            }
        }
        let span = theta[theta.len() - 1] - theta[0];
        if span >= TAU {
            return Err(InputError::range("bush.theta span", span, "< 2 pi"));
        }
        Ok(Self { surface, theta })
    }
}

impl Compliance for SurfaceDeformer<'_> {
    fn deform(&mut self, pressure_pa: &[f64], deformation_m: &mut [f64]) {
        self.surface
            .apply_nodes(self.theta, pressure_pa, deformation_m);
    }
}
