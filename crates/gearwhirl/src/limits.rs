//! Plausibility bounds of study inputs: the upper (and, where zero is meaningless, lower)
//! limits beyond which a value is refused at the edge, before any computation, instead of
//! letting a run start and fail (or exhaust memory) later.
//!
//! The bounds are deliberately generous: they are orders of magnitude beyond any geared
//! rotor or journal bearing (a 1 000 t rotor, a 10 cm clearance, a speed 100 times the
//! natural frequency) and only catch typing slips (`1e308`, a missing `e-6`) and values that
//! make the integration meaningless. They never exclude a bundled example or a published
//! case. The table in `docs/validation.md` ("Input checks") lists them with the keys they
//! apply to; change both together.

/// Largest mass of any body \[kg\] (1 000 t).
pub const MAX_MASS_KG: f64 = 1e6;
/// Largest polar moment of inertia \[kg·m²\].
pub const MAX_INERTIA_KG_M2: f64 = 1e6;
/// Largest radius, length or face width \[m\].
pub const MAX_LENGTH_M: f64 = 10.0;
/// Radial clearances must stay below this \[m\] (10 cm; bearings have 10⁻⁵–10⁻³ m).
pub const MAX_CLEARANCE_M: f64 = 0.1;
/// Largest small geometric offset: backlash, transmission error, unbalance, bearing shifts
/// \[m\].
pub const MAX_OFFSET_M: f64 = 0.1;
/// Largest gear module \[m\] (10 cm; industrial gears have 1–50 mm).
pub const MAX_MODULE_M: f64 = 0.1;
/// Largest linear stiffness \[N/m\] (steel mesh stiffnesses are 10⁸–10⁹ N/m).
pub const MAX_STIFFNESS_N_PER_M: f64 = 1e12;
/// Largest cubic stiffness \[N/m³\] (the rotor default is 2.5·10¹⁴).
pub const MAX_CUBIC_STIFFNESS_N_PER_M3: f64 = 1e20;
/// Largest torsional stiffness \[N·m/rad\].
pub const MAX_TORSIONAL_STIFFNESS_NM_PER_RAD: f64 = 1e12;
/// Largest linear (or torsional) viscous damping coefficient \[N·s/m, N·m·s/rad\].
pub const MAX_DAMPING_NS_PER_M: f64 = 1e9;
/// Largest quadratic damping coefficient \[N·s²/m²\].
pub const MAX_QUADRATIC_DAMPING_NS2_PER_M2: f64 = 1e12;
/// Largest damping ratio (10: twenty times critical, far beyond any structure).
pub const MAX_DAMPING_RATIO: f64 = 10.0;
/// Largest speed ratio s = ω/ω_n.
pub const MAX_SPEED_RATIO: f64 = 100.0;
/// Largest force (static mesh preload) \[N\].
pub const MAX_FORCE_N: f64 = 1e9;
/// Largest input torque magnitude \[N·m\].
pub const MAX_TORQUE_NM: f64 = 1e7;
/// Largest shaft speed \[rpm\].
pub const MAX_SPEED_RPM: f64 = 1e6;
/// Largest lubricant dynamic viscosity \[Pa·s\] (heavy oils are below 1).
pub const MAX_VISCOSITY_PA_S: f64 = 10.0;
/// Largest density \[kg/m³\] (osmium is 2.26·10⁴).
pub const MAX_DENSITY_KG_PER_M3: f64 = 1e5;
/// Largest gravitational acceleration \[m/s²\] (about 100 g).
pub const MAX_GRAVITY_M_PER_S2: f64 = 1e3;
/// Largest number of teeth of a gear.
pub const MAX_TEETH: u32 = 1000;
/// Largest output steps per revolution (seed 000; the paper uses 600).
pub const MAX_STEPS_PER_REVOLUTION: u32 = 100_000;
/// Largest number of revolutions of any kind (transient, recorded, Lyapunov) of seed 000.
pub const MAX_REVOLUTIONS: u32 = 1_000_000;
/// Largest recorded output steps of one run, `steps_per_revolution × recorded_revolutions`
/// (seed 000): 10⁷ steps keep a recorded signal below 80 MB (the paper records 6·10⁴).
pub const MAX_RECORDED_STEPS: u64 = 10_000_000;
/// Largest number of sub-steps per output step (seed 000; default 4096).
pub const MAX_SUBSTEPS: u32 = 1 << 20;
/// Largest divergence bound \[units of C\].
pub const MAX_DIVERGENCE_BOUND: f64 = 1e9;
/// Largest number of values of one sweep axis.
pub const MAX_SWEEP_STEPS: usize = 100_000;
/// Largest number of cells of a two-parameter map.
pub const MAX_MAP_CELLS: usize = 1_000_000;
/// Largest Newmark steps per mesh period (seed 001; the spec uses 100).
pub const MAX_STEPS_PER_MESH_PERIOD: u32 = 100_000;
/// Largest simulated duration of one seed-001 run \[s\] (the spec uses 0.03 s).
pub const MAX_DURATION_S: f64 = 100.0;
