//! Turbulence multipliers for the bearing force laws (bulk-flow linearisation, spec §5.4).
//!
//! The turbulent Reynolds equation is
//! (1/R²)∂_Θ(G_x h³/μ ∂_Θ p) + ∂_z(G_z h³/μ ∂_z p) = (ω/2)∂_Θ h + ∂_t h with G = 1/k and
//! k = 12 for laminar flow. Pressures, and so forces, scale with k/12 ≥ 1: the short bearing
//! (circumferential flow neglected) with T = k_z/12, the long bearing (axial flow neglected)
//! with k_x/12. Turbulence therefore raises load capacity and stiffness. The multipliers are
//! dimensionless and frame-free: they multiply the force vector of `short`/`long` unchanged.
//!
//! The argument `re` is the Reynolds number ρωRC/μ (mean, level 0) or the local
//! Re_h = Re·H (level 1), as a magnitude: pass |ω| for a reversed journal. It must be ≥ 0.
//!
//! # Sources (spec §5.4; the coefficients are the spec's, tagged as there)
//! - Ng & Pan (1965), the Taylor–Dowson fit \[MEM\]:
//!   k_x = 12 + 0.0136 Re^0.90, k_z = 12 + 0.0043 Re^0.96.
//! - Constantinescu \[MEM\]: with k = 0.125 Re^0.07,
//!   k_x = 12 + 0.53 (k² Re)^0.725, k_z = 12 + 0.296 (k² Re)^0.65.
//! - Hirs (1973) bulk flow with the friction law f = n₀ Re^{m₀},
//!   n₀ = 0.066, m₀ = −0.25 \[S13\]/\[STD\]; linearised \[DER\]:
//!   k_x = max(12, n₀(2+m₀)2^{−(1+m₀)} Re^{1+m₀}) = max(12, 0.0687 Re^0.75),
//!   k_z = max(12, n₀ 2^{−(1+m₀)} Re^{1+m₀}) = max(12, 0.0392 Re^0.75).
//! - Transition (Taylor 1923) \[STD\]: Taylor vortices set in at Re_c ≈ 41.3 √(R/C).

/// Laminar value of the flow factors k_x = k_z = 12 (Poiseuille flow between plates).
pub const LAMINAR_K: f64 = 12.0;

/// Hirs friction-law coefficient n₀ (spec §5.4).
pub const HIRS_N0: f64 = 0.066;

/// Hirs friction-law exponent m₀ (spec §5.4).
pub const HIRS_M0: f64 = -0.25;

/// 2^{−(1 + m₀)} = 2^{−0.75} for the Hirs coefficients (checked against `powf` in a test).
const TWO_POW_MINUS_THREE_QUARTERS: f64 = 0.594_603_557_501_360_5;

/// Hirs k_x coefficient n₀(2 + m₀)2^{−(1+m₀)} ≈ 0.0687.
const HIRS_KX_COEF: f64 = HIRS_N0 * (2.0 + HIRS_M0) * TWO_POW_MINUS_THREE_QUARTERS;

/// Hirs k_z coefficient n₀ 2^{−(1+m₀)} ≈ 0.0392.
const HIRS_KZ_COEF: f64 = HIRS_N0 * TWO_POW_MINUS_THREE_QUARTERS;

/// Hirs exponent 1 + m₀ = 0.75.
const HIRS_EXPONENT: f64 = 1.0 + HIRS_M0;

/// A turbulence (flow-factor) model of spec §5.4.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TurbulenceModel {
    /// Laminar flow at every Reynolds number: k_x = k_z = 12.
    Laminar,
    /// Ng–Pan (Taylor–Dowson fit); tends to 12 at low Re. The spec's default.
    #[default]
    NgPan,
    /// Constantinescu's mixing-length coefficients.
    Constantinescu,
    /// Hirs bulk flow (n₀ = 0.066, m₀ = −0.25), linearised, floored at 12.
    Hirs,
}

impl TurbulenceModel {
    /// Circumferential flow factor k_x at Reynolds number `re` (≥ 0).
    #[inline]
    pub fn kx(&self, re: f64) -> f64 {
        match self {
            TurbulenceModel::Laminar => LAMINAR_K,
            TurbulenceModel::NgPan => LAMINAR_K + 0.0136 * re.powf(0.90),
            TurbulenceModel::Constantinescu => {
                LAMINAR_K + 0.53 * constantinescu_k2_re(re).powf(0.725)
            }
            TurbulenceModel::Hirs => (HIRS_KX_COEF * re.powf(HIRS_EXPONENT)).max(LAMINAR_K),
        }
    }

    /// Axial flow factor k_z at Reynolds number `re` (≥ 0).
    #[inline]
    pub fn kz(&self, re: f64) -> f64 {
        match self {
            TurbulenceModel::Laminar => LAMINAR_K,
            TurbulenceModel::NgPan => LAMINAR_K + 0.0043 * re.powf(0.96),
            TurbulenceModel::Constantinescu => {
                LAMINAR_K + 0.296 * constantinescu_k2_re(re).powf(0.65)
            }
            TurbulenceModel::Hirs => (HIRS_KZ_COEF * re.powf(HIRS_EXPONENT)).max(LAMINAR_K),
        }
    }

    /// Short-bearing force multiplier T = k_z/12 (≥ 1).
    #[inline]
    pub fn short_factor(&self, re: f64) -> f64 {
        self.kz(re) / LAMINAR_K
    }

    /// Long-bearing force multiplier k_x/12 (≥ 1).
    #[inline]
    pub fn long_factor(&self, re: f64) -> f64 {
        self.kx(re) / LAMINAR_K
    }
}

/// Constantinescu's k²Re with the mixing-length constant k = 0.125 Re^0.07.
#[inline]
fn constantinescu_k2_re(re: f64) -> f64 {
    let k = 0.125 * re.powf(0.07);
    k * k * re
}

/// Taylor-vortex onset Reynolds number Re_c ≈ 41.3 √(R/C) (≈ 924 for R/C = 500), spec §5.4.
#[inline]
pub fn taylor_transition_reynolds(radius_over_clearance: f64) -> f64 {
    41.3 * radius_over_clearance.sqrt()
}

/// A turbulence model with an optional laminar regime below a transition Reynolds number.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Turbulence {
    /// The flow-factor model used at and above the transition (everywhere if `None`).
    pub model: TurbulenceModel,
    /// `Some(re_c)`: flow is laminar (factors 1, k = 12) for `re < re_c`, e.g.
    /// [`taylor_transition_reynolds`]; `None`: the model applies at every Re (the spec's
    /// default with Ng–Pan, which tends to 12 at low Re anyway).
    pub laminar_below_transition: Option<f64>,
}

impl Turbulence {
    /// `model` at every Reynolds number.
    pub fn new(model: TurbulenceModel) -> Self {
        Self {
            model,
            laminar_below_transition: None,
        }
    }

    /// `model` above `re_c`, laminar below.
    pub fn with_transition(model: TurbulenceModel, re_c: f64) -> Self {
        Self {
            model,
            laminar_below_transition: Some(re_c),
        }
    }

    /// The model in force at `re` (laminar below the transition, if one is set).
    #[inline]
    pub fn effective_model(&self, re: f64) -> TurbulenceModel {
        match self.laminar_below_transition {
            Some(re_c) if re < re_c => TurbulenceModel::Laminar,
            _ => self.model,
        }
    }

    /// k_x at `re`, honouring the transition.
    #[inline]
    pub fn kx(&self, re: f64) -> f64 {
        self.effective_model(re).kx(re)
    }

    /// k_z at `re`, honouring the transition.
    #[inline]
    pub fn kz(&self, re: f64) -> f64 {
        self.effective_model(re).kz(re)
    }

    /// Short-bearing multiplier k_z/12 at `re`, honouring the transition.
    #[inline]
    pub fn short_factor(&self, re: f64) -> f64 {
        self.effective_model(re).short_factor(re)
    }

    /// Long-bearing multiplier k_x/12 at `re`, honouring the transition.
    #[inline]
    pub fn long_factor(&self, re: f64) -> f64 {
        self.effective_model(re).long_factor(re)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Same formula, different but equivalent arithmetic (powers regrouped): round-off of a
    /// few `powf` calls, ~1e-15 relative; 1e-13 leaves margin.
    const FORMULA_REL_TOL: f64 = 1e-13;

    /// The Reynolds numbers at which spec §5.4 asks for a table.
    const TABLE_RE: [f64; 3] = [1e3, 3e3, 1e4];

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    /// Oracle: the spec §5.4 formulas written out independently (Constantinescu regrouped as
    /// 0.53·0.125^{1.45}·Re^{1.14·0.725}; Hirs from the spec's rounded coefficients
    /// 0.0687/0.0392). Tolerance [`FORMULA_REL_TOL`] for Ng–Pan and Constantinescu; for Hirs
    /// 1e-3 (k_x) and 2e-3 (k_z), the rounding of the printed coefficients (the code uses
    /// n₀(2+m₀)2^{−(1+m₀)} = 0.068677 and n₀2^{−(1+m₀)} = 0.039244).
    #[test]
    fn flow_factors_match_formulas() {
        for &re in &TABLE_RE {
            let ng = TurbulenceModel::NgPan;
            assert!(rel(ng.kx(re), 12.0 + 0.0136 * re.powf(0.9)) < FORMULA_REL_TOL);
            assert!(rel(ng.kz(re), 12.0 + 0.0043 * re.powf(0.96)) < FORMULA_REL_TOL);
            let co = TurbulenceModel::Constantinescu;
            let kx = 12.0 + 0.53 * 0.125f64.powf(2.0 * 0.725) * re.powf(1.14 * 0.725);
            let kz = 12.0 + 0.296 * 0.125f64.powf(2.0 * 0.65) * re.powf(1.14 * 0.65);
            assert!(
                rel(co.kx(re), kx) < FORMULA_REL_TOL,
                "{} vs {kx}",
                co.kx(re)
            );
            assert!(
                rel(co.kz(re), kz) < FORMULA_REL_TOL,
                "{} vs {kz}",
                co.kz(re)
            );
            let hi = TurbulenceModel::Hirs;
            assert!(rel(hi.kx(re), (0.0687 * re.powf(0.75)).max(12.0)) < 1e-3);
            assert!(rel(hi.kz(re), (0.0392 * re.powf(0.75)).max(12.0)) < 2e-3);
            let la = TurbulenceModel::Laminar;
            assert_eq!((la.kx(re), la.kz(re)), (12.0, 12.0));
            assert_eq!((la.short_factor(re), la.long_factor(re)), (1.0, 1.0));
            for m in [ng, co, hi] {
                assert_eq!(m.short_factor(re), m.kz(re) / 12.0);
                assert_eq!(m.long_factor(re), m.kx(re) / 12.0);
            }
        }
        assert!(rel(TWO_POW_MINUS_THREE_QUARTERS, 2f64.powf(-0.75)) < 1e-16);
    }

    /// The qualitative statements of spec §5.4 ([DER] there), over its table Re = 1e3, 3e3, 1e4
    /// (printed with `--nocapture`), each read at the precision the spec states it: "within
    /// about 5 %" is one significant figure, so the Constantinescu–Ng–Pan k_x difference must
    /// round to at most 5 % (< 5.5 %); "falls increasingly below … by roughly a quarter at 1e4"
    /// → the k_z ratio decreases with Re and 1 − ratio is a quarter at one significant
    /// figure, [0.2, 0.3]; "Hirs well below both near 1e3" → below both by more than the 5.5 %
    /// the spec calls "within about"; "comparable at 1e4" → within that band of the range the
    /// other two span. Every factor ≥ 1 (turbulence raises load capacity).
    #[test]
    fn qualitative_statements_of_the_spec() {
        /// "About 5 %" at one significant figure.
        const ABOUT_FIVE_PERCENT: f64 = 0.055;
        let (ng, co, hi) = (
            TurbulenceModel::NgPan,
            TurbulenceModel::Constantinescu,
            TurbulenceModel::Hirs,
        );
        eprintln!("Re      | kx NgPan  Const    Hirs   | kz NgPan  Const    Hirs");
        let mut prev_ratio = f64::INFINITY;
        for &re in &TABLE_RE {
            eprintln!(
                "{re:7.0} | {:7.3} {:7.3} {:7.3} | {:7.3} {:7.3} {:7.3}",
                ng.kx(re),
                co.kx(re),
                hi.kx(re),
                ng.kz(re),
                co.kz(re),
                hi.kz(re)
            );
            assert!(rel(co.kx(re), ng.kx(re)) < ABOUT_FIVE_PERCENT, "kx at {re}");
            let ratio = co.kz(re) / ng.kz(re);
            assert!(ratio < prev_ratio, "kz ratio should fall: {ratio} at {re}");
            prev_ratio = ratio;
            for m in [ng, co, hi] {
                assert!(m.short_factor(re) >= 1.0 && m.long_factor(re) >= 1.0);
            }
        }
        assert!(
            (0.2..=0.3).contains(&(1.0 - prev_ratio)),
            "kz ratio at 1e4: {prev_ratio}"
        );
        let below = 1.0 - ABOUT_FIVE_PERCENT;
        for k in [TurbulenceModel::kx, TurbulenceModel::kz] {
            assert!(k(&hi, 1e3) < below * k(&ng, 1e3).min(k(&co, 1e3)));
            let (lo, up) = (k(&ng, 1e4).min(k(&co, 1e4)), k(&ng, 1e4).max(k(&co, 1e4)));
            let h = k(&hi, 1e4);
            assert!(
                h > lo * below && h < up * (1.0 + ABOUT_FIVE_PERCENT),
                "Hirs {h} not comparable to [{lo}, {up}] at 1e4"
            );
        }
    }

    /// Oracle: the Hirs branch meets 12 where n·Re^0.75 = 12, Re* = (12/n)^{4/3}; spec: "k_x
    /// reaches 12 near Re ≈ 1000 and k_z near 2060". Asserts Re* within 5 % of 1000 and 1 %
    /// of 2060, that the factor is exactly 12 just below Re* and above 12 just above.
    #[test]
    fn hirs_branch_points() {
        let hi = TurbulenceModel::Hirs;
        let rx = (12.0 / HIRS_KX_COEF).powf(1.0 / 0.75);
        let rz = (12.0 / HIRS_KZ_COEF).powf(1.0 / 0.75);
        eprintln!("Hirs: k_x = 12 at Re = {rx:.1}, k_z = 12 at Re = {rz:.1}");
        assert!(rel(rx, 1000.0) < 0.05 && rel(rz, 2060.0) < 0.01);
        assert_eq!(hi.kx(0.999 * rx), 12.0);
        assert!(hi.kx(1.001 * rx) > 12.0);
        assert_eq!(hi.kz(0.999 * rz), 12.0);
        assert!(hi.kz(1.001 * rz) > 12.0);
    }

    /// Transition: Re_c = 41.3√(R/C) ≈ 924 at R/C = 500 (spec, to the quoted 3 digits:
    /// tolerance 0.1 %); with `laminar_below_transition` the factors are exactly 1 below
    /// Re_c and the model's at and above it; without it Ng–Pan applies everywhere and tends
    /// to 12 at low Re (k − 12 < 0.02 at Re = 1). Oracle: the formulas.
    #[test]
    fn transition_switches_to_laminar() {
        let re_c = taylor_transition_reynolds(500.0);
        assert!(rel(re_c, 924.0) < 1e-3, "{re_c}");
        let t = Turbulence::with_transition(TurbulenceModel::NgPan, re_c);
        assert_eq!(t.short_factor(0.99 * re_c), 1.0);
        assert_eq!(t.long_factor(0.99 * re_c), 1.0);
        assert_eq!((t.kx(0.5 * re_c), t.kz(0.5 * re_c)), (12.0, 12.0));
        let ng = TurbulenceModel::NgPan;
        assert_eq!(t.short_factor(re_c), ng.short_factor(re_c));
        assert_eq!(t.long_factor(3e3), ng.long_factor(3e3));
        let free = Turbulence::new(ng);
        assert_eq!(free.short_factor(0.5 * re_c), ng.short_factor(0.5 * re_c));
        assert!(free.short_factor(0.5 * re_c) > 1.0);
        assert!(ng.kx(1.0) - 12.0 < 0.02 && ng.kz(1.0) - 12.0 < 0.02);
        assert_eq!(Turbulence::default().model, TurbulenceModel::NgPan);
    }
}
