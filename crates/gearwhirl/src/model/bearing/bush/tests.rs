//! Tests of the bush models: closed forms, FE oracles, circulant structure, surface
//! operator, coupling. Each names its oracle and tolerance.

use super::*;
use crate::model::bearing::finite::grid_stretch;
use std::f64::consts::{PI, TAU};

/// The spec's bush (§5.6): 10 mm nitrile, E = 7.8 MPa, ν = 0.47.
fn nitrile() -> BushMaterial {
    BushMaterial {
        modulus_pa: 7.8e6,
        poisson: 0.47,
        thickness_m: 0.01,
    }
}

/// Lamé: plane-strain thick cylinder, inner radius a under pressure p, outer radius b fixed:
/// u(a)/p = (b² − a²) / (a (2(λ+μ) + 2μ b²/a²)).
fn lame_fixed_outer(m: &BushMaterial, a: f64) -> f64 {
    let b = a + m.thickness_m;
    let (lam, mu) = (m.lame_lambda_pa(), m.shear_modulus_pa());
    (b * b - a * a) / (a * (2.0 * (lam + mu) + 2.0 * mu * b * b / (a * a)))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The spec's one-figure value (≈ 2×10⁻¹⁰ m/Pa) is met within 10 % (one significant
/// figure); the formula itself is checked to 1e-12 against t(1+ν)(1−2ν)/((1−ν)E).
const SPEC_ONE_FIGURE: f64 = 0.10;

/// Oracle: spec §5.6 [DER], a 10 mm nitrile bush (E = 7.8 MPa, ν = 0.47) has a Winkler
/// compliance ≈ 2×10⁻¹⁰ m/Pa (~20 µm at 0.1 MPa); tolerance [`SPEC_ONE_FIGURE`].
#[test]
fn winkler_compliance_of_the_spec_nitrile_bush() {
    let m = nitrile();
    let c = m.winkler_compliance();
    let direct = 0.01 * 1.47 * (1.0 - 0.94) / (0.53 * 7.8e6);
    assert!(rel(c, direct) < 1e-12, "{c:e} vs {direct:e}");
    assert!(rel(c, 2e-10) < SPEC_ONE_FIGURE, "{c:e}");
    let w = WinklerCompliance::new(&m).unwrap();
    let mut d = [0.0; 2];
    let mut w2 = w;
    w2.deform(&[1e5, 0.0], &mut d);
    assert!((d[0] - 1e5 * c).abs() < 1e-18 && d[1] == 0.0);
    eprintln!(
        "Winkler compliance {c:.4e} m/Pa, {:.2} um at 0.1 MPa",
        c * 1e5 * 1e6
    );
}

/// Oracle: the field named in each message; ν ≥ 0.5 points to an effective ν / the FE model.
#[test]
fn bad_material_names_the_field() {
    let ok = nitrile();
    for (m, field) in [
        (
            BushMaterial {
                modulus_pa: 0.0,
                ..ok
            },
            "bush.modulus_pa",
        ),
        (
            BushMaterial {
                thickness_m: -1e-3,
                ..ok
            },
            "bush.thickness_m",
        ),
        (BushMaterial { poisson: 0.5, ..ok }, "bush.poisson"),
        (
            BushMaterial {
                poisson: -1.0,
                ..ok
            },
            "bush.poisson",
        ),
        (
            BushMaterial {
                poisson: f64::NAN,
                ..ok
            },
            "bush.poisson",
        ),
    ] {
        let e = m.validate().unwrap_err().to_string();
        assert!(e.contains(field), "{e}");
    }
    let e = BushMaterial { poisson: 0.5, ..ok }
        .validate()
        .unwrap_err()
        .to_string();
    assert!(e.contains("effective") && e.contains("0.45"), "{e}");
    assert!(AnnulusModel::new(&ok, 0.0, 16, 2).is_err());
    assert!(CirculantCompliance::from_fe(&ok, 0.05, 4, AnnulusMesh::default()).is_err());
    assert!(SurfaceCompliance::new(&ok, 0.05, 0.05, 15, 4).is_err());
}

/// Oracle: the closed-form layer compliance derived independently (symbolic solution of
/// the Navier equations with a bonded base and a shear-free loaded surface, 4 × 4 boundary
/// system solved exactly; values for E = 1, ξ = 1, t = 1 and t = 0.1: 0.7566682731908112
/// and 0.07433798085119347 at ν = 0.3, 0.4850663157886365 at ν = 0.45, t = 1), and its
/// limits: Winkler as ξt → 0 and the half-space 2(1−ν²)/(Eξ) as ξt → ∞. Tolerances:
/// 1e-12 (round-off) for the values, 1e-5 (the O((ξt)²) departure, 4.3e-6 at ξt = 10⁻³ for ν = 0.47) and 1e-12 for the limits.
#[test]
fn layer_compliance_matches_its_derivation_and_limits() {
    let unit = |nu: f64, t: f64| BushMaterial {
        modulus_pa: 1.0,
        poisson: nu,
        thickness_m: t,
    };
    for (nu, t, want) in [
        (0.3, 1.0, 0.7566682731908112),
        (0.3, 0.1, 0.07433798085119347),
        (0.45, 1.0, 0.4850663157886365),
    ] {
        let got = layer_compliance(&unit(nu, t), 1.0);
        assert!(rel(got, want) < 1e-12, "nu {nu} t {t}: {got} vs {want}");
    }
    let m = nitrile();
    let small = layer_compliance(&m, 1e-3 / m.thickness_m);
    assert!(rel(small, m.winkler_compliance()) < 1e-5);
    let xi = 1e4 / m.thickness_m;
    let half = 2.0 * (1.0 - 0.47 * 0.47) / (m.modulus_pa * xi);
    assert!(rel(layer_compliance(&m, xi), half) < 1e-12);
    assert!(layer_compliance(&m, 1e9).is_finite());
}

/// Lamé oracle tolerance: Q4 with the exact circular geometry; the uniform problem is
/// u = Ar + B/r, which bilinear elements interpolate with an O(h_r²) error (h_r = t/6).
const LAME_TOL: f64 = 2e-3;

/// Oracle (a): a uniform pressure on the whole bore of the annulus with a fixed outer
/// surface gives the plane-strain Lamé displacement u(R)/p = (b²−R²)/(R(2(λ+μ) + 2μb²/R²)),
/// both by a uniform nodal pressure on the FE model and as the row sum Σ_l D_kl of the
/// circulant compliance (n = 144, default mesh), for the spec's nitrile bush on R = 50 mm
/// (t/R = 0.2, where Lamé differs from Winkler by 7 %) and a ν = 0.3 bush. Tolerance
/// [`LAME_TOL`].
#[test]
fn uniform_pressure_gives_the_lame_solution() {
    for m in [
        nitrile(),
        BushMaterial {
            poisson: 0.3,
            ..nitrile()
        },
    ] {
        let lame = lame_fixed_outer(&m, 0.05);
        let c = CirculantCompliance::from_fe(&m, 0.05, 144, AnnulusMesh::default()).unwrap();
        let model = AnnulusModel::new(&m, 0.05, 288, 6).unwrap();
        let u = model.solve_nodal_pressure(&vec![1.0; 288]).unwrap();
        let e1 = rel(c.uniform_compliance(), lame);
        let e2 = u.iter().map(|v| rel(*v, lame)).fold(0.0, f64::max);
        eprintln!(
            "nu {}: Lame {lame:.5e}, FE row sum {:.5e} (err {e1:.2e}), nodal {e2:.2e}; Winkler {:.5e}",
            m.poisson,
            c.uniform_compliance(),
            m.winkler_compliance()
        );
        assert!(e1 < LAME_TOL && e2 < LAME_TOL, "{e1:e} {e2:e}");
    }
}

/// Amplitude of the cos(kΘ) response of the annulus FE under p = cos(kΘ) (projection).
fn harmonic_response(m: &BushMaterial, radius: f64, k: usize, n_theta: usize, n_r: usize) -> f64 {
    let model = AnnulusModel::new(m, radius, n_theta, n_r).unwrap();
    let p: Vec<f64> = (0..n_theta)
        .map(|a| (k as f64 * TAU * a as f64 / n_theta as f64).cos())
        .collect();
    let u = model.solve_nodal_pressure(&p).unwrap();
    2.0 * u.iter().zip(&p).map(|(a, b)| a * b).sum::<f64>() / n_theta as f64
}

/// Winkler-limit tolerance: the layer correction at ξt = 0.02 is O((ξt)²) ≈ 4e-4 and the
/// curvature O(t/R) = 1e-2 is halved by the bore-radius choice; 1.5 % covers both.
const WINKLER_LIMIT_TOL: f64 = 0.015;

/// Oracle (b): a thin bush (t/R = 0.01, ν = 0.3 and 0.2) under a slowly varying pressure
/// cos 2Θ (ξt = 0.02) deforms by the Winkler/constrained-column value
/// t(1+ν)(1−2ν)/((1−ν)E)·p. Tolerance [`WINKLER_LIMIT_TOL`].
#[test]
fn thin_layer_slow_pressure_gives_the_winkler_value() {
    for nu in [0.3, 0.2] {
        let m = BushMaterial {
            modulus_pa: 1e8,
            poisson: nu,
            thickness_m: 0.01,
        };
        let got = harmonic_response(&m, 1.0, 2, 96, 4);
        let e = rel(got, m.winkler_compliance());
        eprintln!(
            "Winkler limit nu {nu}: FE {got:.5e} vs {:.5e}, err {e:.2e}",
            m.winkler_compliance()
        );
        assert!(e < WINKLER_LIMIT_TOL, "{e}");
    }
}

/// Layer-solution tolerance: curvature O(t/R) = 0.5 % plus the FE discretisation (16
/// elements per wavelength, 8 through the thickness).
const LAYER_TOL: f64 = 0.02;

/// Oracle (c): for t ≪ R (t/R = 0.005) a harmonic pressure cos kΘ on the annulus deforms
/// by the bonded-layer (Fourier) solution [`layer_compliance`] at ξ = k/R, for ξt = 0.25,
/// 0.5, 1, 2 and ν = 0.3, 0.47 — the regime where the response departs from Winkler by up to
/// a factor of 4. Tolerance [`LAYER_TOL`].
#[test]
fn harmonic_pressure_gives_the_elastic_layer_solution() {
    let r = 1.0;
    for nu in [0.3, 0.47] {
        let m = BushMaterial {
            modulus_pa: 1e7,
            poisson: nu,
            thickness_m: 0.005,
        };
        for xt in [0.25, 0.5, 1.0, 2.0] {
            let k = (xt * r / m.thickness_m).round() as usize;
            let got = harmonic_response(&m, r, k, 16 * k, 8);
            let want = layer_compliance(&m, k as f64 / r);
            let e = rel(got, want);
            eprintln!(
                "layer nu {nu} xi t {xt}: FE {got:.5e}, layer {want:.5e} (Winkler {:.5e}), err {e:.2e}",
                m.winkler_compliance()
            );
            assert!(e < LAYER_TOL, "nu {nu} xt {xt}: {e}");
        }
    }
}

/// Z-mean short-bearing (Ocvirk) pressure profile at ε = 0.6, Pa-scaled to a 0.3 MPa peak:
/// a smooth, realistic load (∝ ε sin Θ/(1 + ε cos Θ)³ on the converging half).
fn ocvirk_profile(n: usize) -> Vec<f64> {
    let eps = 0.6;
    let raw: Vec<f64> = (0..n)
        .map(|i| {
            let t = TAU * i as f64 / n as f64;
            (-eps * t.sin()).max(0.0) / (1.0 - eps * t.cos()).powi(3)
        })
        .collect();
    let pmax = raw.iter().fold(0.0f64, |a, b| a.max(*b));
    raw.iter().map(|p| 3e5 * p / pmax).collect()
}

/// Refinement tolerance of the default mesh on a smooth load: bilinear elements converge as
/// O(h²); the default (2, 6) is accepted within 0.5 % of the finest mesh.
const REFINED_SMOOTH_TOL: f64 = 5e-3;

/// Oracle (d): mesh refinement converges. The column D_{d,0} (n = 144, nitrile, R = 50 mm)
/// on meshes (s, n_r) = (2, 6), (4, 12), (8, 24) (halving both element sizes): the change
/// between successive meshes falls by ≥ 2× (O(h²) expected; the near-field entries carry
/// it), the row sum (uniform load) changes by < 1e-4, and the deformation under a smooth
/// Ocvirk profile on the default mesh is within [`REFINED_SMOOTH_TOL`] of the finest mesh.
#[test]
fn circulant_column_converges_under_refinement() {
    let m = nitrile();
    let n = 144;
    let build = |s, nr| {
        CirculantCompliance::from_fe(
            &m,
            0.05,
            n,
            AnnulusMesh {
                elements_per_cell: s,
                radial_elements: nr,
            },
        )
        .unwrap()
    };
    let (c2, c4, c8) = (build(2, 6), build(4, 12), build(8, 24));
    let dist = |a: &[f64], b: &[f64]| {
        let d: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
        let n: f64 = b.iter().map(|y| y * y).sum();
        (d / n).sqrt()
    };
    let (d24, d48) = (
        dist(c2.column(), c4.column()),
        dist(c4.column(), c8.column()),
    );
    let p = ocvirk_profile(n);
    let deform = |c: &CirculantCompliance| {
        let mut d = vec![0.0; n];
        c.apply(&p, &mut d);
        d
    };
    let (s2, s8) = (deform(&c2), deform(&c8));
    let smooth = dist(&s2, &s8);
    let sum = rel(c2.uniform_compliance(), c8.uniform_compliance());
    eprintln!(
        "refinement: column |c2-c4|/|c4| = {d24:.3e}, |c4-c8|/|c8| = {d48:.3e}; \
         uniform {sum:.2e}; smooth Ocvirk load, default vs finest {smooth:.3e}"
    );
    assert!(d48 < 0.5 * d24, "{d24} {d48}");
    assert!(sum < 1e-4, "{sum}");
    assert!(smooth < REFINED_SMOOTH_TOL, "{smooth}");
}

/// Oracle (e) and the circulant argument: every column of D from its own FE solve (unit
/// pressure on cell l, n = 48) equals the stored column shifted by l, and D_kl = D_lk
/// (Maxwell–Betti, equal cells), both to 1e-10 relative to max |D| (round-off of the sparse
/// Cholesky solves); `apply` equals the dense product to 1e-12.
#[test]
fn influence_matrix_is_circulant_and_symmetric() {
    let m = nitrile();
    let n = 48;
    let mesh = AnnulusMesh::default();
    let c = CirculantCompliance::from_fe(&m, 0.05, n, mesh).unwrap();
    let model =
        AnnulusModel::new(&m, 0.05, n * mesh.elements_per_cell, mesh.radial_elements).unwrap();
    let scale = c.column().iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let mut full = vec![0.0; n * n];
    let (mut e_circ, mut e_sym) = (0.0f64, 0.0f64);
    for l in 0..n {
        let col = model.cell_response(n, l).unwrap();
        for k in 0..n {
            full[k * n + l] = col[k];
            e_circ = e_circ.max((col[k] - c.coefficient(k, l)).abs() / scale);
        }
    }
    for k in 0..n {
        for l in 0..n {
            e_sym = e_sym.max((full[k * n + l] - full[l * n + k]).abs() / scale);
        }
    }
    eprintln!("circulant err {e_circ:.2e}, symmetry err {e_sym:.2e}");
    assert!(e_circ < 1e-10 && e_sym < 1e-10);
    let p: Vec<f64> = (0..n)
        .map(|i| (0.3 * i as f64).sin().max(0.0) * 1e5)
        .collect();
    let mut d = vec![0.0; n];
    c.apply(&p, &mut d);
    for k in 0..n {
        let want: f64 = (0..n).map(|l| full[k * n + l] * p[l]).sum();
        assert!((d[k] - want).abs() < 1e-12 * want.abs().max(1e-9));
    }
}

/// p(Θ, z) = cos kΘ·[cos(qπz/a) + cos((q+1)πz/a)] (zero on the edge z = a) and its exact
/// deformation cos kΘ·[C_q cos(qπz/a) + C_{q+1} cos((q+1)πz/a)] with C from the layer.
fn surface_mode(
    m: &BushMaterial,
    r: f64,
    a: f64,
    k: usize,
    q: usize,
    theta: f64,
    z: f64,
) -> (f64, f64) {
    let (c0, c1) = (
        (q as f64 * PI * z / a).cos(),
        ((q + 1) as f64 * PI * z / a).cos(),
    );
    let xk = k as f64 / r;
    let (l0, l1) = (
        layer_compliance(m, xk.hypot(q as f64 * PI / a)),
        layer_compliance(m, xk.hypot((q + 1) as f64 * PI / a)),
    );
    let ck = (k as f64 * theta).cos();
    (ck * (c0 + c1), ck * (l0 * c0 + l1 * c1))
}

/// Oracle: the Fourier (layer) solution of the surface operator — a pressure made of
/// two cosine modes (vanishing on the edge node, as the finite solver's field does) times
/// cos kΘ deforms by exactly the layer compliance of each mode, on the uniform grid.
/// Tolerance 1e-12 relative to max |δ| (round-off of the FFT and the DCT sums).
#[test]
fn surface_modes_deform_by_the_layer_compliance() {
    let mat = nitrile();
    let (r, a, n, m) = (0.05, 0.05, 24, 6);
    let mut s = SurfaceCompliance::new(&mat, r, a, n, m).unwrap();
    for (k, q) in [(0, 0), (3, 1), (7, 4), (12, 2)] {
        let mut p = vec![0.0; n * m];
        let mut want = vec![0.0; n * m];
        for i in 0..n {
            for j in 0..m {
                let (pp, dd) = surface_mode(
                    &mat,
                    r,
                    a,
                    k,
                    q,
                    TAU * i as f64 / n as f64,
                    j as f64 * a / m as f64,
                );
                p[i * m + j] = pp;
                want[i * m + j] = dd;
            }
        }
        let mut got = vec![0.0; n * m];
        s.apply_uniform(&p, &mut got);
        let scale = want.iter().fold(0.0f64, |x, y| x.max(y.abs()));
        let err = got
            .iter()
            .zip(&want)
            .map(|(g, w)| (g - w).abs())
            .fold(0.0, f64::max)
            / scale;
        assert!(err < 1e-12, "k {k} q {q}: {err:e}");
    }
}

/// Oracle (e) for the surface: Maxwell–Betti, A_k D_kl = A_l D_lk with the cell areas
/// A ∝ ½ on the mid-plane row (half cell at the symmetry plane) and 1 elsewhere, so
/// D_kl = D_lk between equal cells. Tolerance 1e-12 relative to max |D|.
#[test]
fn surface_influence_is_reciprocal() {
    let (n, m) = (16, 5);
    let mut s = SurfaceCompliance::new(&nitrile(), 0.05, 0.04, n, m).unwrap();
    let nn = n * m;
    let mut d = vec![0.0; nn * nn];
    let mut e = vec![0.0; nn];
    let mut out = vec![0.0; nn];
    for l in 0..nn {
        e.fill(0.0);
        e[l] = 1.0;
        s.apply_uniform(&e, &mut out);
        for k in 0..nn {
            d[k * nn + l] = out[k];
        }
    }
    let w = |k: usize| if k.is_multiple_of(m) { 0.5 } else { 1.0 };
    let scale = d.iter().fold(0.0f64, |x, y| x.max(y.abs()));
    let mut err = 0.0f64;
    for k in 0..nn {
        for l in 0..nn {
            err = err.max((w(k) * d[k * nn + l] - w(l) * d[l * nn + k]).abs() / scale);
        }
    }
    eprintln!("surface reciprocity err {err:.2e}");
    assert!(err < 1e-12);
}

/// Interpolation tolerance on the stretched grid: periodic linear interpolation, error
/// ≈ (kΔΘ_max)²/8 ≈ 3.4e-3 on the coarsest fluid interval, ΔΘ_max = (1 + β)·2π/180 at
/// k = 3, β = 0.58 (measured 2.5e-3).
const STRETCHED_TOL: f64 = 5e-3;

/// Oracle: on the finite solver's stretched nodes Θᵢ = Θ₀ + ξᵢ − β sin ξᵢ (β = β(ε = 0.9),
/// Θ₀ = 0.7 rad, 180 × 40 nodes), a two-mode field (k = 3) deforms by its exact layer
/// value; the uniform operator has N = 360 nodes. Tolerance [`STRETCHED_TOL`] relative to
/// max |δ|. Also reports the build and apply times at 180 × 40 (not asserted).
#[test]
fn surface_on_stretched_solver_nodes() {
    let mat = nitrile();
    let (r, a, nf, m) = (0.05, 0.05, 180, 40);
    let t0 = std::time::Instant::now();
    let mut s = SurfaceCompliance::new(&mat, r, a, 2 * nf, m).unwrap();
    let build = t0.elapsed();
    let beta = grid_stretch(0.9);
    let theta: Vec<f64> = (0..nf)
        .map(|i| {
            let xi = TAU * i as f64 / nf as f64;
            0.7 + xi - beta * xi.sin()
        })
        .collect();
    let mut p = vec![0.0; nf * m];
    let mut want = vec![0.0; nf * m];
    for i in 0..nf {
        for j in 0..m {
            let (pp, dd) = surface_mode(&mat, r, a, 3, 1, theta[i], j as f64 * a / m as f64);
            p[i * m + j] = 1e5 * pp;
            want[i * m + j] = 1e5 * dd;
        }
    }
    let mut got = vec![0.0; nf * m];
    let mut op = SurfaceDeformer::new(&mut s, &theta).unwrap();
    let t1 = std::time::Instant::now();
    op.deform(&p, &mut got);
    let apply = t1.elapsed();
    let scale = want.iter().fold(0.0f64, |x, y| x.max(y.abs()));
    let err = got
        .iter()
        .zip(&want)
        .map(|(g, w)| (g - w).abs())
        .fold(0.0, f64::max)
        / scale;
    eprintln!(
        "surface 180 x 40 (uniform 360 x 40): build {build:?}, apply {apply:?}; stretched-grid err {err:.2e}"
    );
    assert!(err < STRETCHED_TOL, "{err:e}");
    let bad = [0.0, 1.0, 0.5, 2.0];
    assert!(SurfaceDeformer::new(&mut s, &bad).is_err());
}

/// The test film: short-bearing (Ocvirk) pressure p = 3μω(L²/4 − z²)(−∂h_r/∂Θ)⁺/h³ with
/// h = h_r + δ evaluated locally (the rigid wedge term, a local fixed point), on nodes
/// (Θ_i, z_j), z_j = (j + ½)Δz on the half length. Returns (A, h_r) per node.
struct OcvirkFilm {
    a: Vec<f64>,
    h: Vec<f64>,
    theta: Vec<f64>,
    dz: f64,
    radius: f64,
}

impl OcvirkFilm {
    fn new(n: usize, m: usize, eps: f64) -> Self {
        let (mu, omega, r, l, c) = (1e-3, 300.0, 0.05, 0.1, 2e-4);
        let dz = 0.5 * l / m as f64;
        let (mut a, mut h, mut theta) = (vec![], vec![], vec![]);
        for i in 0..n {
            let t = TAU * i as f64 / n as f64;
            theta.push(t);
            for j in 0..m {
                let z = (j as f64 + 0.5) * dz;
                a.push(3.0 * mu * omega * (0.25 * l * l - z * z) * (-c * eps * t.sin()).max(0.0));
                h.push(c * (1.0 - eps * t.cos()));
            }
        }
        Self {
            a,
            h,
            theta,
            dz,
            radius: r,
        }
    }

    fn pressure(&self, delta: &[f64], out: &mut [f64]) {
        for ((o, (a, h)), d) in out.iter_mut().zip(self.a.iter().zip(&self.h)).zip(delta) {
            *o = a / (h + d).powi(3);
        }
    }

    /// Load magnitude carried, |∫∫ p (cos, sin) R dΘ dz| over the full length, N.
    fn load(&self, p: &[f64]) -> f64 {
        let m = p.len() / self.theta.len();
        let dt = TAU / self.theta.len() as f64;
        let (mut fx, mut fy) = (0.0, 0.0);
        for (i, t) in self.theta.iter().enumerate() {
            let s: f64 = p[i * m..(i + 1) * m].iter().sum();
            fx += s * t.cos();
            fy += s * t.sin();
        }
        2.0 * self.radius * dt * self.dz * fx.hypot(fy)
    }
}

/// Coupling tolerance: the iteration is run to ‖Δp‖/‖p‖ < 1e-9, so the fixed point is met to
/// ~1e-8 (relaxation 0.2, contraction ≥ 0.2 per step); compared at 1e-6 of p_max.
const COUPLING_TOL: f64 = 1e-6;

/// Oracle: with the local Winkler compliance the coupled short-bearing film is a scalar
/// fixed point per node, p (h_r + c p)³ = A, solved exactly by Newton (monotone in p).
/// [`couple`] (relaxation 0.2, fixed and Aitken) reproduces it within [`COUPLING_TOL`] of
/// p_max at ε = 0.7 on 72 × 10 nodes, where the deformation (~70 µm) is comparable with
/// C = 200 µm; the soft bush spreads the pressure: the peak falls and the load carried at
/// this eccentricity falls.
#[test]
fn winkler_coupling_matches_scalar_newton() {
    let film = OcvirkFilm::new(72, 10, 0.7);
    let mat = BushMaterial {
        poisson: 0.45,
        ..nitrile()
    };
    let mut bush = WinklerCompliance::new(&mat).unwrap();
    let c = bush.compliance_m_per_pa;
    let nn = film.a.len();
    let mut rigid = vec![0.0; nn];
    film.pressure(&vec![0.0; nn], &mut rigid);
    let mut steps = Vec::new();
    for scheme in [RelaxationScheme::Fixed, RelaxationScheme::Aitken] {
        let (mut delta, mut p) = (vec![0.0; nn], vec![0.0; nn]);
        let mut ws = CouplingWorkspace::new(nn);
        let settings = CouplingSettings {
            scheme,
            relaxation: 0.2,
            tolerance: 1e-9,
            max_iterations: 2000,
        };
        let report = couple(
            &mut bush,
            &settings,
            &mut ws,
            &mut delta,
            &mut p,
            |d: &[f64], out: &mut [f64]| {
                film.pressure(d, out);
                Ok::<(), ()>(())
            },
        )
        .unwrap();
        let pmax = p.iter().fold(0.0f64, |a, b| a.max(*b));
        let mut err = 0.0f64;
        for k in 0..nn {
            let (a, h) = (film.a[k], film.h[k]);
            let mut x = 0.0f64;
            for _ in 0..100 {
                let g = x * (h + c * x).powi(3) - a;
                let dg = (h + c * x).powi(3) + 3.0 * c * x * (h + c * x).powi(2);
                x -= g / dg;
            }
            err = err.max((p[k] - x).abs() / pmax);
        }
        let rmax = rigid.iter().fold(0.0f64, |a, b| a.max(*b));
        let (w_el, w_rigid) = (film.load(&p), film.load(&rigid));
        eprintln!(
            "Winkler coupling ({scheme:?}): {} steps, residual {:.2e}, err vs Newton {err:.2e}; \
             max delta {:.1} um; peak {:.3} -> {:.3} MPa, load {:.1} -> {:.1} N",
            report.iterations,
            report.residual,
            report.max_deformation_m * 1e6,
            rmax / 1e6,
            pmax / 1e6,
            w_rigid,
            w_el
        );
        assert!(err < COUPLING_TOL, "{scheme:?}: {err:e}");
        assert!(pmax < 0.8 * rmax && w_el < w_rigid);
        steps.push(report.iterations);
    }
    assert!(steps[1] < steps[0], "{steps:?}");
}

/// The relaxation loop of [`couple`] before the scheme was added (commit 4de674d), kept
/// verbatim as the oracle of [`fixed_scheme_is_the_previous_relaxation_bit_for_bit`]:
/// returns (steps, last ‖Δp‖/‖p‖) at convergence.
fn previous_fixed_relaxation(
    bush: &mut dyn Compliance,
    settings: &CouplingSettings,
    deformation_m: &mut [f64],
    pressure_pa: &mut [f64],
    solve: impl Fn(&[f64], &mut [f64]),
) -> (usize, f64) {
    let n = deformation_m.len();
    let (mut previous, mut target) = (vec![0.0; n], vec![0.0; n]);
    let omega = settings.relaxation;
    solve(deformation_m, pressure_pa);
    for it in 1..=settings.max_iterations {
        bush.deform(pressure_pa, &mut target);
        for (d, t) in deformation_m.iter_mut().zip(&target) {
            *d += omega * (t - *d);
        }
        previous.copy_from_slice(pressure_pa);
        solve(deformation_m, pressure_pa);
        let (mut dp2, mut p2) = (0.0, 0.0);
        for (p, q) in pressure_pa.iter().zip(&previous) {
            dp2 += (p - q) * (p - q);
            p2 += p * p;
        }
        let residual = (dp2 / p2).sqrt();
        if residual < settings.tolerance {
            return (it, residual);
        }
    }
    panic!("the reference relaxation did not converge");
}

/// Oracle: the previous fixed relaxation ([`previous_fixed_relaxation`], the code before the
/// Aitken scheme). [`RelaxationScheme::Fixed`] reproduces its deformation, pressure, step
/// count and residual bit for bit (tolerance 0) on the Winkler short-bearing film at
/// ε = 0.7 for ω = 0.1, 0.2, 0.3 (spec §5.6).
#[test]
fn fixed_scheme_is_the_previous_relaxation_bit_for_bit() {
    let film = OcvirkFilm::new(72, 10, 0.7);
    let mut bush = WinklerCompliance::new(&BushMaterial {
        poisson: 0.45,
        ..nitrile()
    })
    .unwrap();
    let nn = film.a.len();
    for omega in [0.1, 0.2, 0.3] {
        let settings = CouplingSettings {
            scheme: RelaxationScheme::Fixed,
            relaxation: omega,
            tolerance: 1e-6,
            max_iterations: 2000,
        };
        let (mut d0, mut p0) = (vec![0.0; nn], vec![0.0; nn]);
        let (steps, residual) =
            previous_fixed_relaxation(&mut bush, &settings, &mut d0, &mut p0, |d, o| {
                film.pressure(d, o)
            });
        let (mut d1, mut p1) = (vec![0.0; nn], vec![0.0; nn]);
        let mut ws = CouplingWorkspace::new(nn);
        let r = couple(&mut bush, &settings, &mut ws, &mut d1, &mut p1, |d, o| {
            film.pressure(d, o);
            Ok::<(), ()>(())
        })
        .unwrap();
        eprintln!("fixed {omega}: {steps} steps, residual {residual:.3e}");
        assert_eq!((r.iterations, r.residual), (steps, residual));
        assert_eq!(d1, d0);
        assert_eq!(p1, p0);
    }
}

/// Oracle: the Aitken secant on one mode. For a linear map with D·p = δ* − g(δ − δ*) at
/// every node (gain g, a diagonal film), ω₂ = 1/(1 + g) is exact after one step, so the
/// second step lands on the fixed point and the third step sees ‖Δp‖/‖p‖ < 10⁻¹² (round-off;
/// δ = δ* within 10⁻¹² absolute), here with g = 20, where the fixed ω = 0.2 diverges
/// (|1 − 0.2·21| = 3.2 per step: `NotConverged` after 50 steps).
#[test]
fn aitken_is_exact_on_a_single_mode() {
    struct Identity;
    impl Compliance for Identity {
        fn deform(&mut self, p: &[f64], d: &mut [f64]) {
            d.copy_from_slice(p);
        }
    }
    let g = 20.0;
    let star = [1.0, 2.0, 0.5, 3.0, 1.5, 0.25, 2.5, 4.0];
    let solve = |d: &[f64], p: &mut [f64]| {
        for ((p, d), s) in p.iter_mut().zip(d).zip(&star) {
            *p = s - g * (d - s);
        }
        Ok::<(), ()>(())
    };
    for (scheme, converges) in [
        (RelaxationScheme::Aitken, true),
        (RelaxationScheme::Fixed, false),
    ] {
        let settings = CouplingSettings {
            scheme,
            relaxation: 0.2,
            tolerance: 1e-12,
            max_iterations: 50,
        };
        let (mut d, mut p) = ([0.0; 8], [0.0; 8]);
        let mut ws = CouplingWorkspace::new(8);
        let r = couple(&mut Identity, &settings, &mut ws, &mut d, &mut p, solve);
        eprintln!("single mode, {scheme:?}: {r:?}");
        if converges {
            let r = r.unwrap();
            assert!(r.iterations <= 3, "{r:?}");
            for (d, s) in d.iter().zip(&star) {
                assert!((d - s).abs() < 1e-12, "{d} {s}");
            }
        } else {
            assert!(
                matches!(r, Err(CouplingError::NotConverged { .. })),
                "{r:?}"
            );
        }
    }
}

/// Oracle: the 1-D coupling of the dynamics (z-mean pressure ⅔ p_mid into the FE circulant
/// D, n = 144, nitrile on R = 50 mm) converges at the spec's settings (fixed relaxation 0.2,
/// ‖Δp‖/‖p‖ < 1e-4) and at the default (Aitken started at 0.2) to a state whose deformation
/// mismatch ‖D·p − δ‖/‖D·p‖ is < 3e-3 (the relaxation leaves a mismatch of order
/// residual/(ω(1 − ρ)), ρ the contraction; measured 1.4e-3 for the fixed ω), and the peak
/// pressure falls against the rigid bush.
#[test]
fn circulant_coupling_of_the_z_mean_pressure_converges() {
    let film = OcvirkFilm::new(144, 1, 0.7);
    // z-mean of the parabola: (2/3) of the mid-plane value; the single "z node" is at ½Δz,
    // so rescale A to the exact mid-plane value first.
    let amid: Vec<f64> = film
        .a
        .iter()
        .map(|a| a / (1.0 - 0.25 * 0.25) * (2.0 / 3.0))
        .collect();
    let mut bush =
        CirculantCompliance::from_fe(&nitrile(), 0.05, 144, AnnulusMesh::default()).unwrap();
    for scheme in [RelaxationScheme::Fixed, RelaxationScheme::Aitken] {
        let (mut delta, mut p) = (vec![0.0; 144], vec![0.0; 144]);
        let mut ws = CouplingWorkspace::new(144);
        let solve = |d: &[f64], out: &mut [f64]| {
            for k in 0..144 {
                out[k] = amid[k] / (film.h[k] + d[k]).powi(3);
            }
            Ok::<(), ()>(())
        };
        let settings = CouplingSettings {
            scheme,
            ..CouplingSettings::default()
        };
        let report = couple(&mut bush, &settings, &mut ws, &mut delta, &mut p, solve).unwrap();
        let rigid: f64 = (0..144)
            .map(|k| amid[k] / film.h[k].powi(3))
            .fold(0.0, f64::max);
        let pmax = p.iter().fold(0.0f64, |a, b| a.max(*b));
        eprintln!(
            "circulant coupling ({scheme:?}): {} steps, residual {:.2e}, mismatch {:.2e}, \
             max delta {:.1} um, peak {:.3} -> {:.3} MPa",
            report.iterations,
            report.residual,
            report.deformation_mismatch,
            report.max_deformation_m * 1e6,
            rigid / 1e6,
            pmax / 1e6
        );
        assert!(report.residual < 1e-4 && report.deformation_mismatch < 3e-3);
        assert!(pmax < rigid);
    }
}

/// Oracle: the same single mode as [`aitken_is_exact_on_a_single_mode`] (g = 20, exact
/// ω = 1/21) with a film solver that rejects any δ > 2δ* (standing in for a deformation that
/// closes the film). The first step ω = 0.2 gives δ = 4.2δ* and ω = 0.1 gives 2.1δ*, both
/// rejected; ω = 0.05 is accepted, the secant then lands on δ* and the coupling converges in
/// 5 steps (2 rejected + 3, tolerance 10⁻¹²; δ = δ* within 10⁻¹²). `Fixed` returns the film
/// error at the first step.
#[test]
fn aitken_halves_a_step_the_film_rejects() {
    struct Identity;
    impl Compliance for Identity {
        fn deform(&mut self, p: &[f64], d: &mut [f64]) {
            d.copy_from_slice(p);
        }
    }
    let g = 20.0;
    let star = [1.0, 2.0, 0.5, 3.0];
    let solve = |d: &[f64], p: &mut [f64]| {
        if d.iter().zip(&star).any(|(d, s)| *d > 2.0 * s) {
            return Err("film closed");
        }
        for ((p, d), s) in p.iter_mut().zip(d).zip(&star) {
            *p = s - g * (d - s);
        }
        Ok(())
    };
    let mut settings = CouplingSettings {
        scheme: RelaxationScheme::Aitken,
        relaxation: 0.2,
        tolerance: 1e-12,
        max_iterations: 50,
    };
    let (mut d, mut p) = ([0.0; 4], [0.0; 4]);
    let mut ws = CouplingWorkspace::new(4);
    let r = couple(&mut Identity, &settings, &mut ws, &mut d, &mut p, solve).unwrap();
    eprintln!("rejected steps, Aitken: {r:?}");
    assert_eq!(r.iterations, 5, "{r:?}");
    for (d, s) in d.iter().zip(&star) {
        assert!((d - s).abs() < 1e-12, "{d} {s}");
    }
    settings.scheme = RelaxationScheme::Fixed;
    let (mut d, mut p) = ([0.0; 4], [0.0; 4]);
    let e = couple(&mut Identity, &settings, &mut ws, &mut d, &mut p, solve).unwrap_err();
    assert_eq!(e, CouplingError::Film("film closed"));
}

/// Oracle: the error variants — too few steps is `NotConverged` with the residual and the
/// steps done; a failing film solver is `Film`; a relaxation of 0 or mismatched lengths is an
/// input error naming the field.
#[test]
fn coupling_errors_are_reported() {
    let film = OcvirkFilm::new(72, 10, 0.7);
    let nn = film.a.len();
    let mut bush = WinklerCompliance::new(&BushMaterial {
        poisson: 0.45,
        ..nitrile()
    })
    .unwrap();
    let mut ws = CouplingWorkspace::new(nn);
    let (mut d, mut p) = (vec![0.0; nn], vec![0.0; nn]);
    let few = CouplingSettings {
        max_iterations: 2,
        ..CouplingSettings::default()
    };
    let e = couple(
        &mut bush,
        &few,
        &mut ws,
        &mut d,
        &mut p,
        |d: &[f64], o: &mut [f64]| {
            film.pressure(d, o);
            Ok::<(), &str>(())
        },
    )
    .unwrap_err();
    match e {
        CouplingError::NotConverged {
            residual,
            iterations,
            tolerance,
        } => {
            assert!(iterations == 2 && residual > tolerance, "{e}");
        }
        other => panic!("{other:?}"),
    }
    let e = couple(
        &mut bush,
        &CouplingSettings::default(),
        &mut ws,
        &mut d,
        &mut p,
        |_: &[f64], _: &mut [f64]| Err("boom"),
    )
    .unwrap_err();
    assert_eq!(e, CouplingError::Film("boom"));
    let zero = CouplingSettings {
        relaxation: 0.0,
        ..CouplingSettings::default()
    };
    let e = couple(
        &mut bush,
        &zero,
        &mut ws,
        &mut d,
        &mut p,
        |_: &[f64], _: &mut [f64]| Ok::<(), &str>(()),
    )
    .unwrap_err();
    assert!(e.to_string().contains("bush.coupling.relaxation"), "{e}");
    let mut short = vec![0.0; 3];
    let e = couple(
        &mut bush,
        &CouplingSettings::default(),
        &mut ws,
        &mut d,
        &mut short,
        |_: &[f64], _: &mut [f64]| Ok::<(), &str>(()),
    )
    .unwrap_err();
    assert!(e.to_string().contains("lengths"), "{e}");
}

/// Timing of the 1-D FE at n = 144 (default mesh; printed, not asserted): rerun with
/// `cargo test -p gearwhirl --lib model::bearing::bush::tests::timing -- --nocapture`.
#[test]
fn timing_circulant_build_and_apply() {
    let t0 = std::time::Instant::now();
    let c = CirculantCompliance::from_fe(&nitrile(), 0.05, 144, AnnulusMesh::default()).unwrap();
    let build = t0.elapsed();
    let p = ocvirk_profile(144);
    let mut d = vec![0.0; 144];
    let t1 = std::time::Instant::now();
    for _ in 0..1000 {
        c.apply(std::hint::black_box(&p), &mut d);
    }
    let apply = t1.elapsed() / 1000;
    eprintln!("1-D FE n = 144 (288 x 6 elements): build {build:?}, apply {apply:?}");
    assert!(d.iter().all(|v| v.is_finite()));
}
