//! Hyperplane Poincaré sections of a flow with the adaptive Dormand–Prince integrator.
//!
//! The stroboscopic section (once per forcing period) of [`super::response`] is exact on the
//! fixed RK4 grid. A *hyperplane* section — the states at which a coordinate crosses a level in
//! a given direction, e.g. the journal crossing its mean horizontal position moving right — needs
//! the crossing times, which DOPRI5 locates on its dense output (Brent's method, bracket
//! ≤ 1e-14·max(1, |t|); [`crate::integrate::events`]).

use crate::integrate::dopri::{integrate, integrate_dense, DopriConfig, DopriReport};
use crate::integrate::events::{Direction, HyperplaneSection, SectionPoint};
use crate::integrate::observers::{DivergenceGuard, ModelGuard};
use crate::system::DynamicalSystem;

/// What a hyperplane-section run produced.
#[derive(Debug, Clone)]
pub struct HyperplaneResponse<const N: usize> {
    /// The transient run's report (its end state starts the recorded run).
    pub transient: DopriReport<N>,
    /// The recorded run's report (status `Stopped` when `max_points` were collected).
    pub report: DopriReport<N>,
    /// The section points (time and full state at each crossing).
    pub points: Vec<SectionPoint<N>>,
}

impl<const N: usize> HyperplaneResponse<N> {
    /// `true` when both runs ended normally (completed or stopped with enough points).
    pub fn is_ok(&self) -> bool {
        self.transient.status.is_ok() && self.report.status.is_ok()
    }
}

/// Integrates `sys` from `(0, x0)` over `transient` time units without recording, then for up
/// to `record` time units records the crossings of `x[index] = value` in `direction`, stopping
/// early at `max_points` crossings. Both phases run with the divergence guards
/// (`divergence_bound` and the model's `check_state`).
pub fn hyperplane_section<S: DynamicalSystem<N>, const N: usize>(
    sys: &S,
    x0: [f64; N],
    transient: f64,
    record: f64,
    (index, value, direction): (usize, f64, Direction),
    max_points: usize,
    cfg: &DopriConfig,
    divergence_bound: f64,
) -> HyperplaneResponse<N> {
    let mut guard = (
        DivergenceGuard {
            bound: divergence_bound,
        },
        ModelGuard { system: sys },
    );
    let first = integrate(sys, 0.0, x0, transient, cfg, &mut guard);
    let mut section = HyperplaneSection::coordinate(index, value, direction)
        .with_capacity(max_points)
        .with_max_points(max_points);
    let report = if first.status.is_ok() {
        integrate_dense(
            sys,
            first.t,
            first.x,
            first.t + record,
            cfg,
            &mut guard,
            &mut section,
        )
    } else {
        first.clone()
    };
    HyperplaneResponse {
        transient: first,
        report,
        points: section.into_section().points,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::water_gear_rotor::{index, Options, Parameters, WaterGearRotor};
    use std::f64::consts::TAU;

    /// Oracle: at s = 1.0 the default rotor is period-1 (stroboscopic test against the C
    /// yardstick), so the journal crosses a level of its orbit once per revolution at the same
    /// state: successive section points agree to 1e-6 (DOPRI5 at rtol 1e-10, atol 1e-12; the
    /// residual transient after 300 revolutions is below that), every point lies on the plane
    /// to 1e-9, and consecutive crossings are one revolution (2π) apart to 1e-6.
    #[test]
    fn period_one_rotor_has_a_fixed_hyperplane_section() {
        const FIXED_POINT: f64 = 1e-6;
        const ON_PLANE: f64 = 1e-9;
        let m = WaterGearRotor::new(&Parameters::default(), &Options::default(), 1.0).unwrap();
        let cfg = DopriConfig {
            rtol: 1e-10,
            atol: 1e-12,
            ..DopriConfig::default()
        };
        // The level: the journal's horizontal position at the end of a long transient
        // (crossed rising once per revolution on the period-1 orbit).
        let probe = integrate(
            &m,
            0.0,
            m.default_initial_state(),
            300.0 * TAU,
            &cfg,
            &mut (),
        );
        let level = probe.x[index::X_J];
        let r = hyperplane_section(
            &m,
            m.default_initial_state(),
            300.0 * TAU,
            20.0 * TAU,
            (index::X_J, level, Direction::Rising),
            10,
            &cfg,
            1e3,
        );
        assert!(r.is_ok(), "{:?}", r.report.status);
        assert_eq!(r.points.len(), 10);
        for w in r.points.windows(2) {
            assert!(
                ((w[1].t - w[0].t) - TAU).abs() < FIXED_POINT,
                "return time {}",
                w[1].t - w[0].t
            );
            for i in 0..18 {
                assert!((w[1].x[i] - w[0].x[i]).abs() < FIXED_POINT, "state {i}");
            }
        }
        for p in &r.points {
            assert!((p.x[index::X_J] - level).abs() < ON_PLANE);
        }
    }
}
