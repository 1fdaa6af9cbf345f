//! Event location on the dense output of an adaptive integrator.
//!
//! An *event* is a zero of a scalar function `g(t, x)` ([`EventFunction`]) crossed in a
//! chosen [`Direction`]. Detection and refinement work on each accepted step's
//! [`DenseStep`]:
//!
//! 1. **Detection.** `g` is evaluated at the end of every accepted step (and, with
//!    [`EventDetector::with_subdivisions`], at `k − 1` equally spaced interior points of the
//!    interpolant). A crossing is a strict sign change between consecutive samples, or a
//!    sample landing exactly on zero from a non-zero value. A sample exactly on zero is not
//!    the start of a new crossing, so a trajectory starting on the surface does not report
//!    it, and a crossing through an exact zero is reported once. Two roots between samples
//!    cancel and are missed: subdivide when the surface can be grazed within one step.
//! 2. **Refinement.** The bracket is refined on the interpolant by Brent's method (`zeroin`,
//!    Brent 1973 / Forsythe, Malcolm & Moler 1977: inverse quadratic interpolation with
//!    guaranteed bisection), until the bracket is narrower than
//!    `time_tolerance · max(1, |t|)` (default [`DEFAULT_EVENT_TIME_TOLERANCE`] = 1e-14, far
//!    below the 1e-12 asked of event times; superlinear convergence makes the extra digits
//!    cost one or two evaluations of the interpolant).
//! 3. **Reported point.** The event time is the end of the final bracket on the *far* side of
//!    the crossing (where `g` already has its new sign), and the state is the interpolant
//!    there. So the recorded state satisfies `|g| ≤ |ġ|·bracket`, and a run restarted from a
//!    stopping event does not see the same crossing again.
//!
//! The accuracy of the event *state* is that of the dense output (about the integration
//! tolerance); the root finder adds nothing measurable.
//!
//! [`EventDetector`] records events of any function and can stop the run
//! ([`EventAction`]); [`HyperplaneSection`] is the Poincaré-section special case `n·x = c`,
//! whose result is a [`Section`]: the list of section points with their times, i.e. an
//! orbit of the Poincaré return map.

use super::dopri::{DenseStep, StepObserver, StepStop};
use super::StopReason;
use std::ops::ControlFlow;

/// Default width of the final root bracket, relative to `max(1, |t|)`.
pub const DEFAULT_EVENT_TIME_TOLERANCE: f64 = 1e-14;

/// Iteration cap of the root finder (Brent needs ~50 even when every step bisects; this
/// only guards against a non-finite event function).
const MAX_ROOT_ITERATIONS: u32 = 200;

/// The crossing directions an event detector reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Direction {
    /// `g` goes from negative to non-negative.
    Rising,
    /// `g` goes from positive to non-positive.
    Falling,
    /// Both.
    #[default]
    Either,
}

impl Direction {
    /// Whether a crossing of kind `crossing` is reported.
    #[inline]
    pub fn accepts(self, crossing: Crossing) -> bool {
        match self {
            Direction::Either => true,
            Direction::Rising => crossing == Crossing::Rising,
            Direction::Falling => crossing == Crossing::Falling,
        }
    }
}

/// The direction of one located crossing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Crossing {
    /// `g` increased through zero.
    Rising,
    /// `g` decreased through zero.
    Falling,
}

/// What a detector does when it locates an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EventAction {
    /// Record it and continue.
    #[default]
    Record,
    /// Record it and stop the run there ([`super::RunStatus::Stopped`] at the event time).
    Stop,
    /// Record it, and stop the run at the event that brings the count to this number.
    StopAfter(u64),
}

/// A scalar event function `g(t, x)`; events are its zeros.
///
/// Implemented for closures `Fn(f64, &[f64; N]) -> f64` and for [`Hyperplane`].
pub trait EventFunction<const N: usize> {
    /// The value `g(t, x)`.
    fn value(&self, t: f64, x: &[f64; N]) -> f64;
}

impl<const N: usize, F: Fn(f64, &[f64; N]) -> f64> EventFunction<N> for F {
    #[inline]
    fn value(&self, t: f64, x: &[f64; N]) -> f64 {
        self(t, x)
    }
}

/// One located event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventRecord<const N: usize> {
    /// The event time.
    pub t: f64,
    /// The interpolated state at [`Self::t`].
    pub x: [f64; N],
    /// How `g` crossed zero.
    pub crossing: Crossing,
}

/// The result of [`locate_root`]: the final bracket, oriented by the crossing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootBracket {
    /// The bracket end on the side `g` had before the crossing.
    pub before: f64,
    /// `g` at [`Self::before`].
    pub g_before: f64,
    /// The bracket end on the side `g` has after the crossing (or the exact root); the
    /// reported event time.
    pub after: f64,
    /// `g` at [`Self::after`] (zero or of the post-crossing sign).
    pub g_after: f64,
    /// Evaluations of `g` made by the refinement.
    pub evaluations: u32,
}

/// Refines a root of `g` bracketed by `a` (value `ga`) and `b` (value `gb`), with
/// `ga·gb < 0` or `gb == 0`, by Brent's method, until the bracket is narrower than
/// `abs_tolerance` (plus a few ulps of `|t|`).
///
/// The pre-crossing side is that of `a`. The search may run in either time direction
/// (`b < a` is fine).
pub fn locate_root<G: FnMut(f64) -> f64>(
    mut g: G,
    a: f64,
    ga: f64,
    b: f64,
    gb: f64,
    abs_tolerance: f64,
) -> RootBracket {
    if gb == 0.0 {
        return RootBracket {
            before: a,
            g_before: ga,
            after: b,
            g_after: gb,
            evaluations: 0,
        };
    }
    let post_positive = gb > 0.0;
    // zeroin (Forsythe, Malcolm & Moler 1977), with b the best estimate and c the other end.
    let (mut a, mut fa, mut b, mut fb) = (a, ga, b, gb);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    let mut evaluations = 0;
    // After an update in which fb and fc have the same sign, restart the bracket at a.
    let mut reset = true;
    loop {
        if reset {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * abs_tolerance;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 || evaluations >= MAX_ROOT_ITERATIONS {
            break;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                // Secant.
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                // Inverse quadratic interpolation.
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            if 2.0 * p < 3.0 * xm * q - (tol1 * q).abs() && p < (0.5 * e * q).abs() {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = g(b);
        evaluations += 1;
        if !fb.is_finite() {
            break;
        }
        reset = (fb > 0.0) == (fc > 0.0) && fb != 0.0 && fc != 0.0;
    }
    let b_is_post = fb == 0.0 || (fb > 0.0) == post_positive;
    if b_is_post {
        RootBracket {
            before: c,
            g_before: fc,
            after: b,
            g_after: fb,
            evaluations,
        }
    } else {
        RootBracket {
            before: b,
            g_before: fb,
            after: c,
            g_after: fc,
            evaluations,
        }
    }
}

/// The crossing between consecutive samples `ga → gb`, if any.
#[inline]
fn classify(ga: f64, gb: f64) -> Option<Crossing> {
    if ga < 0.0 && gb >= 0.0 {
        Some(Crossing::Rising)
    } else if ga > 0.0 && gb <= 0.0 {
        Some(Crossing::Falling)
    } else {
        None
    }
}

/// Detection state shared by [`EventDetector`] and [`HyperplaneSection`].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Scanner {
    direction: Direction,
    subdivisions: u32,
    time_tolerance: f64,
    /// `(t, g)` at the last sample, reused when the next step starts there.
    last: Option<(f64, f64)>,
}

impl Scanner {
    fn new(direction: Direction) -> Self {
        Scanner {
            direction,
            subdivisions: 1,
            time_tolerance: DEFAULT_EVENT_TIME_TOLERANCE,
            last: None,
        }
    }

    /// Scans one step; `on_event(t, x, crossing)` returns `true` to stop the run there.
    fn scan<G: EventFunction<N>, const N: usize>(
        &mut self,
        g: &G,
        step: &DenseStep<N>,
        mut on_event: impl FnMut(f64, &[f64; N], Crossing) -> bool,
    ) -> ControlFlow<StepStop> {
        let t0 = step.t0();
        let t1 = step.t1();
        let (mut ta, mut ga) = match self.last {
            Some((t, gv)) if t == t0 => (t, gv),
            _ => (t0, g.value(t0, step.x0())),
        };
        let k = self.subdivisions.max(1);
        for j in 1..=k {
            let (tb, gb) = if j == k {
                (t1, g.value(t1, step.x1()))
            } else {
                let tb = t0 + (t1 - t0) * (j as f64 / k as f64);
                (tb, g.value(tb, &step.eval(tb)))
            };
            if let Some(crossing) = classify(ga, gb) {
                if self.direction.accepts(crossing) {
                    let tolerance = self.time_tolerance * ta.abs().max(tb.abs()).max(1.0);
                    let root =
                        locate_root(|t| g.value(t, &step.eval(t)), ta, ga, tb, gb, tolerance);
                    let x = step.eval(root.after);
                    if on_event(root.after, &x, crossing) {
                        self.last = Some((root.after, root.g_after));
                        return ControlFlow::Break(StepStop {
                            t: root.after,
                            reason: StopReason::Done,
                        });
                    }
                }
            }
            ta = tb;
            ga = gb;
        }
        self.last = Some((ta, ga));
        ControlFlow::Continue(())
    }
}

/// Locates and records the zeros of an [`EventFunction`] along a dense-output run
/// ([`super::dopri::integrate_dense`]), in a given [`Direction`], and optionally stops the
/// run ([`EventAction`]).
///
/// Records are kept in a `Vec` that grows only when an event is recorded; reserve it with
/// [`Self::with_capacity`].
#[derive(Debug, Clone)]
pub struct EventDetector<G, const N: usize> {
    g: G,
    action: EventAction,
    scanner: Scanner,
    events: Vec<EventRecord<N>>,
}

impl<G: EventFunction<N>, const N: usize> EventDetector<G, N> {
    /// A detector of the zeros of `g` crossed in `direction`, doing `action` at each.
    pub fn new(g: G, direction: Direction, action: EventAction) -> Self {
        EventDetector {
            g,
            action,
            scanner: Scanner::new(direction),
            events: Vec::new(),
        }
    }

    /// Reserves room for `capacity` events.
    pub fn with_capacity(mut self, capacity: usize) -> Self {
        self.events.reserve(capacity);
        self
    }

    /// Samples `g` at `k` equal sub-intervals of every step (default 1: step ends only), to
    /// catch pairs of crossings within one step. `k = 0` is treated as 1.
    pub fn with_subdivisions(mut self, k: u32) -> Self {
        self.scanner.subdivisions = k.max(1);
        self
    }

    /// Width of the final root bracket relative to `max(1, |t|)` (default
    /// [`DEFAULT_EVENT_TIME_TOLERANCE`]).
    pub fn with_time_tolerance(mut self, relative: f64) -> Self {
        self.scanner.time_tolerance = relative;
        self
    }

    /// The events located so far, in time order.
    pub fn events(&self) -> &[EventRecord<N>] {
        &self.events
    }

    /// The located events.
    pub fn into_events(self) -> Vec<EventRecord<N>> {
        self.events
    }

    /// The event function.
    pub fn function(&self) -> &G {
        &self.g
    }

    /// Forgets the recorded events and the last sample (to reuse the detector on a new run).
    pub fn clear(&mut self) {
        self.events.clear();
        self.scanner.last = None;
    }
}

impl<G: EventFunction<N>, const N: usize> StepObserver<N> for EventDetector<G, N> {
    fn start(&mut self, t0: f64, x0: &[f64; N]) {
        // Restarting from a stopping event gives back exactly the post-crossing value the
        // detector saw (same interpolant evaluation), so the event is not found again.
        self.scanner.last = Some((t0, self.g.value(t0, x0)));
    }

    fn step(&mut self, _n: u64, step: &DenseStep<N>) -> ControlFlow<StepStop> {
        let events = &mut self.events;
        let action = self.action;
        self.scanner.scan(&self.g, step, |t, x, crossing| {
            events.push(EventRecord { t, x: *x, crossing });
            match action {
                EventAction::Record => false,
                EventAction::Stop => true,
                EventAction::StopAfter(m) => events.len() as u64 >= m,
            }
        })
    }
}

/// The hyperplane `normal · x = offset`; as an event function, `g(x) = normal·x − offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hyperplane<const N: usize> {
    /// Normal vector (need not be unit length; `g` scales with it).
    pub normal: [f64; N],
    /// Offset `c` in `normal·x = c`.
    pub offset: f64,
}

impl<const N: usize> Hyperplane<N> {
    /// The coordinate plane `x[index] = value`.
    ///
    /// # Panics
    ///
    /// When `index >= N`.
    pub fn coordinate(index: usize, value: f64) -> Self {
        assert!(
            index < N,
            "coordinate index {index} out of range for N = {N}"
        );
        let mut normal = [0.0; N];
        normal[index] = 1.0;
        Hyperplane {
            normal,
            offset: value,
        }
    }

    /// `normal·x − offset`: signed distance times `|normal|`.
    #[inline]
    pub fn signed_value(&self, x: &[f64; N]) -> f64 {
        let mut s = -self.offset;
        for i in 0..N {
            s += self.normal[i] * x[i];
        }
        s
    }
}

impl<const N: usize> EventFunction<N> for Hyperplane<N> {
    #[inline]
    fn value(&self, _t: f64, x: &[f64; N]) -> f64 {
        self.signed_value(x)
    }
}

/// One point of a Poincaré section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionPoint<const N: usize> {
    /// Crossing time.
    pub t: f64,
    /// Interpolated state at the crossing (on the plane to the root-finder's accuracy).
    pub x: [f64; N],
    /// Crossing direction (useful with [`Direction::Either`]).
    pub crossing: Crossing,
}

/// A Poincaré section: the successive crossings of a hyperplane by one trajectory, i.e. an
/// orbit `P⁰(x), P¹(x), …` of the return map, with the times of return.
#[derive(Debug, Clone, PartialEq)]
pub struct Section<const N: usize> {
    /// The section plane.
    pub plane: Hyperplane<N>,
    /// The crossing direction recorded.
    pub direction: Direction,
    /// The points in time order.
    pub points: Vec<SectionPoint<N>>,
}

impl<const N: usize> Section<N> {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// `true` when there are no points.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The states in order (the orbit of the return map).
    pub fn states(&self) -> impl Iterator<Item = &[f64; N]> + '_ {
        self.points.iter().map(|p| &p.x)
    }

    /// Consecutive pairs `(x_k, x_{k+1})`: samples of the return map `P`.
    pub fn return_pairs(&self) -> impl Iterator<Item = (&[f64; N], &[f64; N])> + '_ {
        self.points.windows(2).map(|w| (&w[0].x, &w[1].x))
    }

    /// Return times `t_{k+1} − t_k`.
    pub fn return_times(&self) -> impl Iterator<Item = f64> + '_ {
        self.points.windows(2).map(|w| w[1].t - w[0].t)
    }
}

/// A Poincaré-section recorder: records the interpolated state at each crossing of the
/// hyperplane `normal·x = offset` in a [`Direction`], as a [`StepObserver`] for
/// [`super::dopri::integrate_dense`].
///
/// Allocation happens only when a point is recorded; reserve with [`Self::with_capacity`].
/// With [`Self::with_max_points`] the run stops at the last wanted point.
#[derive(Debug, Clone)]
pub struct HyperplaneSection<const N: usize> {
    plane: Hyperplane<N>,
    scanner: Scanner,
    max_points: Option<usize>,
    points: Vec<SectionPoint<N>>,
}

impl<const N: usize> HyperplaneSection<N> {
    /// The section `normal·x = offset` crossed in `direction`.
    pub fn new(normal: [f64; N], offset: f64, direction: Direction) -> Self {
        Self::from_plane(Hyperplane { normal, offset }, direction)
    }

    /// The section on a given plane.
    pub fn from_plane(plane: Hyperplane<N>, direction: Direction) -> Self {
        HyperplaneSection {
            plane,
            scanner: Scanner::new(direction),
            max_points: None,
            points: Vec::new(),
        }
    }

    /// The coordinate section `x[index] = value`.
    ///
    /// # Panics
    ///
    /// When `index >= N`.
    pub fn coordinate(index: usize, value: f64, direction: Direction) -> Self {
        Self::from_plane(Hyperplane::coordinate(index, value), direction)
    }

    /// Reserves room for `capacity` points.
    pub fn with_capacity(mut self, capacity: usize) -> Self {
        self.points.reserve(capacity);
        self
    }

    /// Stops the run when `max_points` points have been recorded.
    pub fn with_max_points(mut self, max_points: usize) -> Self {
        self.max_points = Some(max_points);
        self
    }

    /// See [`EventDetector::with_subdivisions`].
    pub fn with_subdivisions(mut self, k: u32) -> Self {
        self.scanner.subdivisions = k.max(1);
        self
    }

    /// See [`EventDetector::with_time_tolerance`].
    pub fn with_time_tolerance(mut self, relative: f64) -> Self {
        self.scanner.time_tolerance = relative;
        self
    }

    /// The plane.
    pub fn plane(&self) -> &Hyperplane<N> {
        &self.plane
    }

    /// The points recorded so far.
    pub fn points(&self) -> &[SectionPoint<N>] {
        &self.points
    }

    /// Number of points recorded so far.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// `true` when no point has been recorded.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The recorded section.
    pub fn into_section(self) -> Section<N> {
        Section {
            plane: self.plane,
            direction: self.scanner.direction,
            points: self.points,
        }
    }
}

impl<const N: usize> StepObserver<N> for HyperplaneSection<N> {
    fn start(&mut self, t0: f64, x0: &[f64; N]) {
        self.scanner.last = Some((t0, self.plane.signed_value(x0)));
    }

    fn step(&mut self, _n: u64, step: &DenseStep<N>) -> ControlFlow<StepStop> {
        if self.max_points.is_some_and(|m| self.points.len() >= m) {
            return ControlFlow::Break(StepStop {
                t: step.t0(),
                reason: StopReason::Done,
            });
        }
        let points = &mut self.points;
        let max_points = self.max_points;
        self.scanner.scan(&self.plane, step, |t, x, crossing| {
            points.push(SectionPoint { t, x: *x, crossing });
            max_points.is_some_and(|m| points.len() >= m)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::dopri::{integrate, integrate_dense, DopriConfig};
    use crate::integrate::RunStatus;
    use crate::reference::{ForcedLinearOscillator, Lorenz};
    use crate::system::DynamicalSystem;
    use std::f64::consts::{FRAC_PI_2, PI};

    /// Event times asked for by the brief (|t − exact| < 1e-10). With the integration
    /// tolerance below, the dense output's error (not the root finder) sets the achieved
    /// accuracy.
    const EVENT_TIME_TOLERANCE: f64 = 1e-10;

    /// Integration tolerance for the event-time test: the crossing time error is the state
    /// error divided by |ẋ| = 1, and DOPRI5's global error over a few periods stays within
    /// a few tol, so 1e-13 leaves a margin of ~100 below `EVENT_TIME_TOLERANCE`.
    const TIGHT: f64 = 1e-13;

    /// Lorenz section points must lie on z = 27 to this accuracy: the root bracket is
    /// ~1e-14·max(1,t) wide and |ż| ≲ 300 on the attractor, so |z − 27| ≲ 1e-10.
    const ON_PLANE_TOLERANCE: f64 = 1e-9;

    /// Section point vs. an independent integration to the crossing time at tolerance 1e-13.
    /// Both runs carry errors ~1e-12 amplified by the Lorenz flow's divergence (λ₁ ≈ 0.9
    /// over t ≤ 8 gives ≈ e^7 ≈ 10³); 1e-7 (attractor scale ~20) leaves margin.
    const REINTEGRATION_TOLERANCE: f64 = 1e-7;

    fn harmonic() -> ForcedLinearOscillator {
        ForcedLinearOscillator {
            damping_ratio: 0.0,
            natural_frequency: 1.0,
            force_amplitude: 0.0,
            forcing_frequency: 1.0,
        }
    }

    fn position(_t: f64, x: &[f64; 2]) -> f64 {
        x[0]
    }

    /// Oracle: `x(t) = cos t` for `x'' = −x` from (1, 0); falling zeros of x are at
    /// `π/2 + 2kπ`, rising ones at `3π/2 + 2kπ`. Asserted to `EVENT_TIME_TOLERANCE`.
    #[test]
    fn harmonic_oscillator_crossings() {
        let cfg = DopriConfig::with_tolerances(TIGHT, TIGHT);
        let t_end = 8.0 * PI + 1.0;
        for (direction, first, spacing) in [
            (Direction::Falling, FRAC_PI_2, 2.0 * PI),
            (Direction::Rising, 3.0 * FRAC_PI_2, 2.0 * PI),
            (Direction::Either, FRAC_PI_2, PI),
        ] {
            let mut det = EventDetector::new(position, direction, EventAction::Record);
            let r = integrate_dense(&harmonic(), 0.0, [1.0, 0.0], t_end, &cfg, &mut (), &mut det);
            assert_eq!(r.status, RunStatus::Completed);
            let expected = ((t_end - first) / spacing).floor() as usize + 1;
            assert_eq!(det.events().len(), expected, "{direction:?}");
            let mut worst: f64 = 0.0;
            for (k, e) in det.events().iter().enumerate() {
                let exact = first + k as f64 * spacing;
                worst = worst.max((e.t - exact).abs());
                assert!(direction.accepts(e.crossing));
                assert!((e.x[0]).abs() < EVENT_TIME_TOLERANCE);
            }
            eprintln!("harmonic {direction:?}: worst |t - exact| = {worst:.3e}");
            assert!(worst < EVENT_TIME_TOLERANCE, "{direction:?}: {worst:e}");
        }
    }

    /// Oracle: `EventAction::Stop` ends the run at the first falling zero `π/2` with state
    /// `(0, −1)`; `StopAfter(3)` at the third, `π/2 + 4π`. Restarting from the stop does not
    /// report the same crossing again.
    #[test]
    fn stop_actions_end_the_run_at_the_event() {
        let cfg = DopriConfig::with_tolerances(TIGHT, TIGHT);
        let mut det = EventDetector::new(position, Direction::Falling, EventAction::Stop);
        let r = integrate_dense(&harmonic(), 0.0, [1.0, 0.0], 100.0, &cfg, &mut (), &mut det);
        assert!(matches!(r.status, RunStatus::Stopped { .. }));
        assert!((r.t - FRAC_PI_2).abs() < EVENT_TIME_TOLERANCE);
        assert!(r.x[0].abs() < EVENT_TIME_TOLERANCE && (r.x[1] + 1.0).abs() < 1e-10);
        assert_eq!(det.events().len(), 1);
        assert_eq!(det.events()[0].t, r.t);
        // The reported point is on the far side of the crossing.
        assert!(r.x[0] <= 0.0);

        let (t1, x1) = (r.t, r.x);
        let r = integrate_dense(&harmonic(), t1, x1, 100.0, &cfg, &mut (), &mut det);
        assert_eq!(det.events().len(), 2);
        assert!((r.t - (FRAC_PI_2 + 2.0 * PI)).abs() < EVENT_TIME_TOLERANCE);

        let mut det = EventDetector::new(position, Direction::Falling, EventAction::StopAfter(3));
        let r = integrate_dense(&harmonic(), 0.0, [1.0, 0.0], 100.0, &cfg, &mut (), &mut det);
        assert_eq!(det.events().len(), 3);
        assert!((r.t - (FRAC_PI_2 + 4.0 * PI)).abs() < EVENT_TIME_TOLERANCE);
    }

    /// Oracle: a start exactly on the surface (x(0) = 0 for the sine solution) is not an
    /// event; the first falling crossing of x = sin t is at π.
    #[test]
    fn start_on_the_surface_is_not_an_event() {
        let cfg = DopriConfig::with_tolerances(TIGHT, TIGHT);
        let mut det = EventDetector::new(position, Direction::Either, EventAction::Record);
        integrate_dense(&harmonic(), 0.0, [0.0, 1.0], 4.0, &cfg, &mut (), &mut det);
        assert_eq!(det.events().len(), 1);
        assert!((det.events()[0].t - PI).abs() < EVENT_TIME_TOLERANCE);
        assert_eq!(det.events()[0].crossing, Crossing::Falling);
    }

    /// Oracle: `x = cos t` exceeds 0.9999 only on `|t − 2kπ| < acos 0.9999 ≈ 0.0141`, a
    /// window narrower than the steps (~0.08 at tol 1e-8), so both crossings around a
    /// maximum usually fall into one step. Sampling each step at 16 points finds all of them,
    /// at the exact times.
    #[test]
    fn subdivisions_find_close_pairs() {
        let cfg = DopriConfig::with_tolerances(1e-8, 1e-8);
        let level = 0.9999f64;
        let g = move |_t: f64, x: &[f64; 2]| x[0] - level;
        let mut det = EventDetector::new(g, Direction::Either, EventAction::Record)
            .with_subdivisions(16)
            .with_capacity(8);
        // Start at the first maximum (t = 0, inside the window): only its down-crossing,
        // then pairs around 2π and 4π.
        integrate_dense(
            &harmonic(),
            0.0,
            [1.0, 0.0],
            4.5 * PI,
            &cfg,
            &mut (),
            &mut det,
        );
        let a = level.acos();
        let exact = [a, 2.0 * PI - a, 2.0 * PI + a, 4.0 * PI - a, 4.0 * PI + a];
        assert_eq!(det.events().len(), exact.len());
        // Time error = state error / |ẋ|; at tol 1e-8 the state error after two periods is a
        // few 1e-8 and |ẋ| = sin(acos 0.9999) = 0.014 at the crossings: ~3e-6; 1e-4 is ample.
        const LOOSE_EVENT_TIME_TOLERANCE: f64 = 1e-4;
        let mut worst: f64 = 0.0;
        for (e, t) in det.events().iter().zip(exact) {
            worst = worst.max((e.t - t).abs());
        }
        // Without subdivisions, steps that straddle both crossings of a pair miss it.
        let mut coarse = EventDetector::new(g, Direction::Either, EventAction::Record);
        integrate_dense(
            &harmonic(),
            0.0,
            [1.0, 0.0],
            4.5 * PI,
            &cfg,
            &mut (),
            &mut coarse,
        );
        eprintln!(
            "close pairs: {} events with 16 subdivisions (worst time error {worst:.3e}), {} without",
            det.events().len(),
            coarse.events().len()
        );
        assert!(worst < LOOSE_EVENT_TIME_TOLERANCE);
        assert!(coarse.events().len() <= det.events().len());
    }

    /// Oracle: Brent's method on `cos t` around its root π/2 and on `t³ − 2` (root 2^{1/3})
    /// reaches a bracket no wider than 1e-12·max(1,|t|) with the post-crossing end reported.
    #[test]
    fn root_finder_meets_its_tolerance() {
        let tol = 1e-12;
        let r = locate_root(f64::cos, 1.0, 1.0f64.cos(), 2.0, 2.0f64.cos(), tol);
        assert!((r.after - r.before).abs() <= tol);
        assert!(r.g_after <= 0.0);
        assert!((r.after - FRAC_PI_2).abs() <= tol);
        let f = |t: f64| t * t * t - 2.0;
        let root = 2.0f64.cbrt();
        // Reversed orientation: searching from 3 down to 0 (falling in that direction).
        let r = locate_root(f, 3.0, f(3.0), 0.0, f(0.0), tol);
        assert!((r.after - root).abs() <= tol);
        assert!(r.g_after <= 0.0 && r.g_before > 0.0);
        eprintln!("cbrt: {} evaluations", r.evaluations);
        // Large |t|: the relative tolerance.
        let t_big = 1e4 + 0.123;
        let r = locate_root(|t| t - t_big, 1e4, -0.123, 1e4 + 1.0, 0.877, tol * 1e4);
        assert!((r.after - t_big).abs() <= tol * 1e4);
    }

    /// Oracles: (1) the plane itself: every section point has z = 27 to
    /// `ON_PLANE_TOLERANCE` and ż > 0 there (rising); (2) an independent run: integrating
    /// from the initial state to each crossing time at tolerance 1e-13 lands on the same
    /// state to `REINTEGRATION_TOLERANCE`.
    #[test]
    fn lorenz_section_points_lie_on_the_plane() {
        let sys = Lorenz::default();
        let x0 = [1.0, 1.0, 20.0];
        let cfg = DopriConfig::with_tolerances(1e-12, 1e-12);
        let mut section =
            HyperplaneSection::coordinate(2, 27.0, Direction::Rising).with_capacity(64);
        let r = integrate_dense(&sys, 0.0, x0, 8.0, &cfg, &mut (), &mut section);
        assert_eq!(r.status, RunStatus::Completed);
        let section = section.into_section();
        assert!(section.len() >= 5, "only {} points", section.len());
        let tight = DopriConfig::with_tolerances(1e-13, 1e-13);
        let mut worst_plane: f64 = 0.0;
        let mut worst_reint: f64 = 0.0;
        for p in &section.points {
            worst_plane = worst_plane.max((p.x[2] - 27.0).abs());
            let mut dx = [0.0; 3];
            sys.rhs(p.t, &p.x, &mut dx);
            assert!(dx[2] > 0.0);
            assert_eq!(p.crossing, Crossing::Rising);
            let re = integrate(&sys, 0.0, x0, p.t, &tight, &mut ());
            for i in 0..3 {
                worst_reint = worst_reint.max((re.x[i] - p.x[i]).abs());
            }
        }
        eprintln!(
            "lorenz section: {} points, worst |z-27| = {worst_plane:.3e}, worst re-integration diff = {worst_reint:.3e}",
            section.len()
        );
        assert!(worst_plane < ON_PLANE_TOLERANCE);
        assert!(worst_reint < REINTEGRATION_TOLERANCE);
        assert!(section.return_times().all(|dt| dt > 0.0));
        assert_eq!(section.return_pairs().count(), section.len() - 1);
    }

    /// Oracle: the max-points protocol: a section limited to 3 points stops the run at the
    /// third crossing (`Stopped` at its time).
    #[test]
    fn section_with_max_points_stops() {
        let sys = Lorenz::default();
        let cfg = DopriConfig::with_tolerances(1e-9, 1e-9);
        let mut section =
            HyperplaneSection::new([0.0, 0.0, 1.0], 27.0, Direction::Rising).with_max_points(3);
        let r = integrate_dense(
            &sys,
            0.0,
            [1.0, 1.0, 20.0],
            100.0,
            &cfg,
            &mut (),
            &mut section,
        );
        assert_eq!(section.len(), 3);
        assert_eq!(
            r.status,
            RunStatus::Stopped {
                t: section.points()[2].t
            }
        );
        assert_eq!(r.x, section.points()[2].x);
    }
}
