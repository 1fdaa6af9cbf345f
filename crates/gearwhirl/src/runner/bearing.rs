//! `gearwhirl bearing` (preset `journal-bearing`): a static study of one finite-length journal
//! bearing with the Reynolds solver ([`crate::model::bearing::finite`]): the operating point
//! (from an eccentricity or a load), the eight stiffness and damping coefficients, and
//! optionally design curves over eccentricity and mid-plane pressure profiles for several L/D.
//! With a rough film and asperity contact (`[film]`), the load balance is film + contact, and
//! the profile, map and L/D sheet show the asperity contact pressure p_c next to the film
//! pressure p̄ (the seed paper's Fig. 1 analogue). Design curves are always the smooth
//! laminar Raimondi–Boyd-style table.

use super::output::OutDir;
use super::{Request, RunError};
use crate::model::bearing::finite::study::{BearingStudy, BushCoefficients, PRESET};
use crate::model::bearing::finite::{
    compliant_coefficients, design_point, dynamic_coefficients, solve_elastic_equilibrium,
    solve_equilibrium, BearingCoefficients, BushModel, Cavitation, DesignPoint, ElasticReport,
    ElasticSolver, EquilibriumSettings, FilmModel, JournalBearing, JournalState, PerturbationSteps,
    ReynoldsError, ReynoldsWorkspace, StaticSolution,
};
use gearwhirl_plot::{Figure, Panel, Series, Style};
use serde_json::{json, Value};
use std::f64::consts::PI;
use std::time::Instant;

/// Loads the study (file or preset defaults) with its `--set`s, validated.
pub fn load(args: &Request) -> Result<(BearingStudy, String), RunError> {
    super::load_study(args, BearingStudy::load)
}

fn solver_error(e: ReynoldsError) -> RunError {
    match e {
        ReynoldsError::Input(i) => RunError::Input(i.to_string()),
        other => RunError::Compute(other.to_string()),
    }
}

/// The operating point: the solution at the study's eccentricity, or at the equilibrium under
/// its load; with the journal state it was found at and the equilibrium residual (if solved).
/// With an elastic bush (`elastic`), the coupled solve and its report; the load balance of
/// the elastic Newton is 10× the coupling tolerance (the force noise of the coupling, see
/// `solve_elastic_equilibrium`), at least 10⁻⁶.
fn operating_point(
    ws: &mut ReynoldsWorkspace,
    study: &BearingStudy,
    bearing: &JournalBearing,
    cavitation: Cavitation,
    elastic: Option<&mut ElasticSolver>,
) -> Result<
    (
        StaticSolution,
        JournalState,
        Option<f64>,
        Option<ElasticReport>,
    ),
    ReynoldsError,
> {
    let b = &study.bearing;
    let omega = study.omega_rad_s();
    if b.load_n > 0.0 {
        let a = b.load_angle_deg.to_radians();
        let load = [b.load_n * a.cos(), b.load_n * a.sin()];
        if let Some(es) = elastic {
            let settings = EquilibriumSettings {
                tolerance: (10.0 * study.bush.tolerance).max(1e-6),
                ..EquilibriumSettings::default()
            };
            let (eq, sol, rep) =
                solve_elastic_equilibrium(ws, es, bearing, load, omega, cavitation, &settings)?;
            let state = JournalState::at_rest(eq.position[0], eq.position[1], omega);
            return Ok((sol, state, Some(eq.residual), Some(rep)));
        }
        ws.clear_deformation();
        let (eq, sol) = solve_equilibrium(
            ws,
            bearing,
            load,
            omega,
            cavitation,
            &EquilibriumSettings::default(),
        )?;
        let state = JournalState::at_rest(eq.position[0], eq.position[1], omega);
        Ok((sol, state, Some(eq.residual), None))
    } else {
        let state = JournalState::from_polar(
            b.eccentricity_ratio,
            b.displacement_angle_deg.to_radians(),
            omega,
        );
        if let Some(es) = elastic {
            let (sol, rep) = es.solve(ws, bearing, &state, cavitation)?;
            return Ok((sol, state, None, Some(rep)));
        }
        ws.clear_deformation();
        Ok((ws.solve(bearing, &state, cavitation)?, state, None, None))
    }
}

fn matrix(m: [[f64; 2]; 2]) -> Value {
    json!([[m[0][0], m[0][1]], [m[1][0], m[1][1]]])
}

fn solution_json(s: &StaticSolution, c: &BearingCoefficients, residual: Option<f64>) -> Value {
    json!({
        "eccentricity": s.eccentricity,
        "attitude_deg": s.attitude_rad.to_degrees(),
        "sommerfeld": s.sommerfeld,
        "load_n": s.load_n,
        "load_angle_deg": s.load_angle_rad.to_degrees(),
        "force_n": s.force_n,
        "film_load_n": s.film_load_n,
        "film_force_n": s.film_force_n,
        "contact_load_n": s.contact_load_n,
        "contact_force_n": s.contact_force_n,
        "max_contact_pressure_pa": s.max_contact_pressure_pa,
        "load_balance": "force_n = film_force_n + contact_force_n (film + asperity contact); load_n and sommerfeld use it",
        "min_film_m": s.min_film_m,
        "min_film_angle_deg": s.min_film_angle_rad.to_degrees(),
        "max_pressure_pa": s.max_pressure_pa,
        "max_pressure_angle_deg": s.max_pressure_angle_rad.to_degrees(),
        "max_pressure_from_hmax_deg": s.max_pressure_from_hmax_rad.to_degrees(),
        "friction_coefficient": s.friction_coefficient,
        "friction_variable": s.friction_variable,
        "friction_torque_n_m": s.friction_torque_n_m,
        "flow_m3_per_s": s.inlet_flow_m3_s,
        "side_flow_m3_per_s": s.side_flow_m3_s,
        "flow_variable": s.flow_variable,
        "side_flow_ratio": s.side_flow_ratio,
        "load_over_max_pressure": s.load_over_max_pressure,
        "stiffness": matrix(c.stiffness_n_per_m),
        "damping": matrix(c.damping_n_s_per_m),
        "stiffness_unit": "N/m, bearing frame, k_ij = -dF_i/dq_j, rows/columns x then y",
        "damping_unit": "N s/m, bearing frame",
        "stiffness_load_frame": matrix(c.stiffness_load_frame_n_per_m),
        "damping_load_frame": matrix(c.damping_load_frame_n_s_per_m),
        "stiffness_load_frame_dimensionless": matrix(c.stiffness_dimensionless_load_frame),
        "damping_load_frame_dimensionless": matrix(c.damping_dimensionless_load_frame),
        "load_frame": "x along the load, y perpendicular in the rotation sense; K = kC/W, B = cC|omega|/W",
        "solver_iterations": s.iterations,
        "solver_residual": s.residual,
        "equilibrium_residual": residual,
    })
}

fn write_fig(
    out: &mut OutDir,
    stem: &str,
    fig: &Figure,
    study: &BearingStudy,
) -> Result<(), RunError> {
    super::figures::write_into(out, stem, fig, &study.formats()?, &Style::default())
}

/// The bearing-frame angle Θ \[rad\] measured from the line of maximum film in the
/// rotation sense, in degrees in [0, 360).
fn angle_from_hmax(state: &JournalState) -> impl Fn(f64) -> f64 {
    let (x, y) = (state.position[0], state.position[1]);
    let hmax = if x == 0.0 && y == 0.0 {
        0.0
    } else {
        y.atan2(x) + PI
    };
    let sense = if state.omega_rad_s >= 0.0 { 1.0 } else { -1.0 };
    move |th| (sense * (th - hmax)).rem_euclid(2.0 * PI).to_degrees()
}

/// The mid-plane pressure of the workspace's last solve over the angle from h_max in the
/// rotation sense: (angle \[deg\] in [0, 360), pressure \[Pa\]), sorted by angle.
fn midplane_profile(ws: &ReynoldsWorkspace, state: &JournalState) -> Vec<(f64, f64)> {
    midplane_of(ws, state, |i| ws.pressure_pa(i, 0))
}

/// The mid-plane asperity contact pressure of the last solve, as [`midplane_profile`].
fn midplane_contact(ws: &ReynoldsWorkspace, state: &JournalState) -> Vec<(f64, f64)> {
    midplane_of(ws, state, |i| ws.contact_pressure_pa(i, 0))
}

fn midplane_of(
    ws: &ReynoldsWorkspace,
    state: &JournalState,
    value: impl Fn(usize) -> f64,
) -> Vec<(f64, f64)> {
    let angle = angle_from_hmax(state);
    let mut pts: Vec<(f64, f64)> = ws
        .theta()
        .iter()
        .enumerate()
        .map(|(i, th)| (angle(*th), value(i)))
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts
}

/// `gearwhirl bearing [STUDY] [--set …] [--json] [--out DIR]`.
pub fn bearing(args: &Request) -> Result<(), RunError> {
    let (study, text) = load(args)?;
    let clock = Instant::now();
    let bearing = study.bearing()?;
    let cavitation = study.bearing.cavitation.model();
    let mut ws = ReynoldsWorkspace::new(study.grid(), study.settings())?;
    let film = study.film_model()?;
    ws.set_film(film)?;
    let contact = film.asperity.is_some();
    let bush = study.elastic_bush()?;
    let elastic_on = bush.model != BushModel::Rigid;
    // The rigid mid-plane profile at the same load (or ε), for the rigid-vs-elastic figure.
    let rigid_profile = if elastic_on {
        let (_, rigid_state, _, _) =
            operating_point(&mut ws, &study, &bearing, cavitation, None).map_err(solver_error)?;
        Some(midplane_profile(&ws, &rigid_state))
    } else {
        None
    };
    let mut elastic = if elastic_on {
        Some(ElasticSolver::new(&bush, &bearing, study.grid())?)
    } else {
        None
    };
    let (sol, state, residual, report) =
        operating_point(&mut ws, &study, &bearing, cavitation, elastic.as_mut())
            .map_err(solver_error)?;
    let profile = midplane_profile(&ws, &state);
    let deformation_profile = midplane_of(&ws, &state, |i| {
        ws.deformation().map_or(0.0, |d| d[i * study.grid.n_axial])
    });
    let contact_profile = midplane_contact(&ws, &state);
    let pressure: Vec<Vec<f64>> = (0..ws.theta().len())
        .flat_map(|i| {
            let ws = &ws;
            (0..study.grid.n_axial).map(move |j| {
                let mut row = vec![
                    ws.theta()[i].to_degrees(),
                    ws.zeta(j) * study.bearing.radius_m,
                    ws.pressure_pa(i, j),
                    ws.contact_pressure_pa(i, j),
                ];
                if elastic_on {
                    row.push(
                        ws.deformation()
                            .map_or(0.0, |d| d[i * study.grid.n_axial + j]),
                    );
                }
                row
            })
        })
        .collect();
    let map = pressure_map(
        &ws,
        &state,
        study.bearing.radius_m,
        study.bearing.length_to_diameter,
        |i, j| ws.pressure_pa(i, j),
    );
    let contact_map = pressure_map(
        &ws,
        &state,
        study.bearing.radius_m,
        study.bearing.length_to_diameter,
        |i, j| ws.contact_pressure_pa(i, j),
    );
    let coefficients = match elastic.as_mut() {
        Some(solver) if study.bush.coefficients == BushCoefficients::Compliant => {
            compliant_coefficients(
                &mut ws,
                solver,
                &bearing,
                &state,
                cavitation,
                PerturbationSteps::default(),
            )
        }
        _ => dynamic_coefficients(
            &mut ws,
            &bearing,
            &state,
            cavitation,
            PerturbationSteps::default(),
        ),
    }
    .map_err(solver_error)?;
    let mut v = solution_json(&sol, &coefficients, residual);
    v["preset"] = json!(PRESET);
    v["cavitation"] = json!(study.bearing.cavitation.name());
    v["length_to_diameter"] = json!(study.bearing.length_to_diameter);
    v["speed_rpm"] = json!(study.bearing.speed_rpm);
    v["viscosity_pa_s"] = json!(study.viscosity_pa_s());
    v["film"] = json!({
        "roughness_m": study.film.roughness_m,
        "peklenik": study.film.peklenik,
        "rough_surface": study.film.rough_surface,
        "contact_factor": study.film.contact_factor,
        "turbulence": study.film.turbulence,
        "transition_reynolds": study.film.transition_reynolds,
        "asperity": study.film.asperity,
        "density_kg_per_m3": study.lubricant.density_kg_per_m3,
    });
    v["position"] = json!(state.position);
    if let Some(r) = report {
        v["bush"] = json!({
            "model": study.bush.model.name(),
            "modulus_pa": study.bush.modulus_pa,
            "poisson": study.bush.poisson,
            "thickness_m": study.bush.thickness_m,
            "relaxation": study.bush.relaxation,
            "tolerance": study.bush.tolerance,
            "winkler_compliance_m_per_pa": bush.material.winkler_compliance(),
            "coefficients": study.bush.coefficients.name(),
        });
        v["max_deformation_m"] = json!(r.max_deformation_m);
        v["bush_iterations"] = json!(r.iterations);
        v["bush_residual"] = json!(r.residual);
        v["bush_deformation_mismatch"] = json!(r.deformation_mismatch);
        v["min_film_deformed_m"] = json!(r.min_film_m);
    }
    v["grid"] = json!({
        "n_circumferential": study.grid.n_circumferential,
        "n_axial_half_length": study.grid.n_axial,
        "adapt_to_eccentricity": study.grid.adapt_to_eccentricity,
        "stretch": ws.stretch(),
    });
    let design = if study.design.eccentricities.is_empty() {
        Vec::new()
    } else {
        // The design table is the smooth laminar film (its bearing is a nominal one).
        ws.set_film(FilmModel::smooth())?;
        let d = design_curves(&mut ws, &study, cavitation)?;
        ws.set_film(film)?;
        d
    };
    if !design.is_empty() {
        v["design"] = json!(design
            .iter()
            .map(|d| json!({
                "length_to_diameter": d.length_over_diameter,
                "eccentricity": d.eccentricity,
                "sommerfeld": d.sommerfeld,
                "attitude_deg": d.attitude_deg,
                "friction_variable": d.friction_variable,
                "flow_variable": d.flow_variable,
                "side_flow_ratio": d.side_flow_ratio,
            }))
            .collect::<Vec<_>>());
    }
    let mut profiles = Vec::new();
    for &ld in &study.profiles.length_to_diameter {
        let b = study.bearing_with(ld);
        // The compliance depends on L: one elastic solver per L/D.
        let mut es = if elastic_on {
            Some(ElasticSolver::new(&bush, &b, study.grid())?)
        } else {
            None
        };
        let (s, st, _, rep) =
            operating_point(&mut ws, &study, &b, cavitation, es.as_mut()).map_err(solver_error)?;
        profiles.push((
            ld,
            s,
            midplane_profile(&ws, &st),
            midplane_contact(&ws, &st),
            rep.map_or(0.0, |r| r.max_deformation_m),
        ));
    }
    if !profiles.is_empty() {
        v["profiles"] = json!(profiles
            .iter()
            .map(|(ld, s, _, _, dmax)| json!({
                "length_to_diameter": ld,
                "eccentricity": s.eccentricity,
                "attitude_deg": s.attitude_rad.to_degrees(),
                "max_pressure_pa": s.max_pressure_pa,
                "film_load_n": s.film_load_n,
                "contact_load_n": s.contact_load_n,
                "max_contact_pressure_pa": s.max_contact_pressure_pa,
                "max_deformation_m": dmax,
            }))
            .collect::<Vec<_>>());
    }
    let wall = clock.elapsed().as_secs_f64();
    v["wall_seconds"] = json!(wall);
    if let Some(dir) = &args.out {
        let mut out = OutDir::create(dir)?;
        let mut head = vec!["theta_deg", "z_m", "pressure_pa", "contact_pressure_pa"];
        if elastic_on {
            head.push("deformation_m");
        }
        out.csv("bearing-pressure.csv", &head, &pressure)?;
        let rows: Vec<Vec<f64>> = profile
            .iter()
            .zip(&contact_profile)
            .zip(&deformation_profile)
            .map(|((&(a, p), &(_, pc)), &(_, d))| {
                let mut r = vec![a, p, pc];
                if elastic_on {
                    r.push(d);
                }
                r
            })
            .collect();
        let mut head = vec!["angle_from_hmax_deg", "pressure_pa", "contact_pressure_pa"];
        if elastic_on {
            head.push("deformation_m");
        }
        out.csv("bearing-midplane.csv", &head, &rows)?;
        let title = format!(
            "Mid-plane film pressure: L/D = {}, ε = {:.3}, {} ({})",
            study.bearing.length_to_diameter,
            sol.eccentricity,
            study.bearing.cavitation.name(),
            if study.bearing.load_n > 0.0 {
                format!("W = {} N", study.bearing.load_n)
            } else {
                "given ε".into()
            }
        );
        let film_label = if elastic_on {
            format!("film p(θ, z = 0), {} bush", study.bush.model.name())
        } else {
            "film p(θ, z = 0)".to_string()
        };
        let mut panel = Panel::new(title, "angle from h_max / deg", "pressure / Pa")
            .with_series(Series::line(film_label, profile.clone()).with_color(0));
        if let Some(rp) = &rigid_profile {
            panel = panel.with_series(
                Series::line("film p(θ, z = 0), rigid bush", rp.clone()).with_color(2),
            );
        }
        if contact {
            panel = panel.with_series(
                Series::line("asperity contact p_c(θ, z = 0)", contact_profile.clone())
                    .with_color(1),
            );
        }
        write_fig(
            &mut out,
            "bearing-midplane",
            &Figure::new(vec![panel], 1),
            &study,
        )?;
        write_map(
            &mut out,
            &study,
            &map,
            contact.then_some(&contact_map[..]),
            &sol,
        )?;
        if !design.is_empty() {
            write_design(&mut out, &study, &design)?;
        }
        if !profiles.is_empty() {
            write_profiles(&mut out, &study, &profiles)?;
        }
        out.manifest("bearing", &text, v.clone(), wall)?;
    }
    if args.json {
        emit!("{}", serde_json::to_string(&v).expect("serialisable"));
    } else {
        emit!(
            "ε = {:.4}, attitude {:.2}°, S = {:.4}, h_min = {:.3e} m, p_max = {:.4e} Pa, f = {:.4e}, Q = {:.4e} m³/s ({})",
            sol.eccentricity,
            sol.attitude_rad.to_degrees(),
            sol.sommerfeld,
            sol.min_film_m,
            sol.max_pressure_pa,
            sol.friction_coefficient,
            sol.inlet_flow_m3_s,
            study.bearing.cavitation.name()
        );
    }
    Ok(())
}

/// The pressure field of the workspace's last solve over (angle from h_max \[deg\], z/L),
/// mirrored about the mid-plane: (angle, z/L, pressure \[Pa\]).
fn pressure_map(
    ws: &ReynoldsWorkspace,
    state: &JournalState,
    radius_m: f64,
    length_to_diameter: f64,
    value: impl Fn(usize, usize) -> f64,
) -> Vec<(f64, f64, f64)> {
    let angle = angle_from_hmax(state);
    let length = 2.0 * radius_m * length_to_diameter;
    let n_axial = ws.grid().n_axial;
    let mut out = Vec::with_capacity(ws.theta().len() * n_axial * 2);
    for (i, th) in ws.theta().iter().enumerate() {
        let a = angle(*th);
        for j in 0..n_axial {
            let z = ws.zeta(j) * radius_m / length;
            let p = value(i, j);
            out.push((a, z, p));
            if j > 0 {
                out.push((a, -z, p));
            }
        }
    }
    out
}

/// Pressure bands of the map, as fractions of the peak pressure, and their palette colours.
const MAP_BANDS: [(f64, usize); 6] = [(0.02, 7), (0.1, 4), (0.3, 5), (0.5, 2), (0.7, 3), (0.9, 1)];

/// The film pressure over angle × axial position, drawn in bands of p/p_max (nodes below 2 %
/// of the peak left blank); with asperity contact, a second panel shows p_c the same way.
fn write_map(
    out: &mut OutDir,
    study: &BearingStudy,
    map: &[(f64, f64, f64)],
    contact: Option<&[(f64, f64, f64)]>,
    sol: &StaticSolution,
) -> Result<(), RunError> {
    let Some(film) = map_panel(
        map,
        format!("film p: p_max = {:.4e} Pa", sol.max_pressure_pa),
        "p/p_max",
    ) else {
        return Ok(());
    };
    let mut panels = vec![film];
    if let Some(c) = contact {
        if let Some(p) = map_panel(
            c,
            format!(
                "asperity contact p_c: max = {:.4e} Pa",
                sol.max_contact_pressure_pa
            ),
            "p_c/p_c,max",
        ) {
            panels.push(p);
        }
    }
    let columns = panels.len();
    let mut fig = Figure::new(panels, columns);
    fig.title = Some(format!(
        "Pressure over the bearing surface: L/D = {}, ε = {:.3} ({})",
        study.bearing.length_to_diameter,
        sol.eccentricity,
        study.bearing.cavitation.name()
    ));
    write_fig(out, "bearing-map", &fig, study)
}

/// One banded map panel (None when the field is 0 everywhere).
fn map_panel(map: &[(f64, f64, f64)], title: String, what: &str) -> Option<Panel> {
    use gearwhirl_plot::Marker;
    let peak = map.iter().map(|m| m.2).fold(0.0, f64::max);
    if peak <= 0.0 {
        return None;
    }
    let mut panel = Panel::new(title, "angle from h_max / deg", "axial position z / L");
    for (k, &(lo, color)) in MAP_BANDS.iter().enumerate() {
        let hi = MAP_BANDS.get(k + 1).map(|b| b.0).unwrap_or(f64::INFINITY);
        let pts: Vec<(f64, f64)> = map
            .iter()
            .filter(|m| {
                let r = m.2 / peak;
                r >= lo && r < hi
            })
            .map(|m| (m.0, m.1))
            .collect();
        panel = panel.with_series(
            Series::points(format!("{what} ≥ {lo}"), pts)
                .with_color(color)
                .with_marker(Marker::Square(4)),
        );
    }
    panel.x_range = Some((0.0, 360.0));
    Some(panel)
}

/// The design table over the study's eccentricities × L/D.
fn design_curves(
    ws: &mut ReynoldsWorkspace,
    study: &BearingStudy,
    cavitation: Cavitation,
) -> Result<Vec<DesignPoint>, RunError> {
    let mut out = Vec::new();
    for &ld in &study.design.length_to_diameter {
        for &e in &study.design.eccentricities {
            out.push(design_point(ws, ld, e, cavitation).map_err(solver_error)?);
        }
    }
    Ok(out)
}

fn write_design(
    out: &mut OutDir,
    study: &BearingStudy,
    design: &[DesignPoint],
) -> Result<(), RunError> {
    let rows: Vec<Vec<f64>> = design
        .iter()
        .map(|d| {
            vec![
                d.length_over_diameter,
                d.eccentricity,
                d.sommerfeld,
                d.attitude_deg,
                d.friction_variable,
                d.flow_variable,
                d.side_flow_ratio,
            ]
        })
        .collect();
    out.csv(
        "bearing-design.csv",
        &[
            "length_to_diameter",
            "eccentricity",
            "sommerfeld",
            "attitude_deg",
            "friction_variable",
            "flow_variable",
            "side_flow_ratio",
        ],
        &rows,
    )?;
    type Quantity = (&'static str, fn(&DesignPoint) -> f64, bool);
    let quantities: [Quantity; 4] = [
        ("Sommerfeld number S", |d| d.sommerfeld, true),
        ("attitude angle / deg", |d| d.attitude_deg, false),
        ("friction variable (R/C) f", |d| d.friction_variable, true),
        ("flow variable Q/(R C N L)", |d| d.flow_variable, false),
    ];
    let panels = quantities
        .iter()
        .map(|(label, q, log)| {
            let mut p = Panel::new("", "eccentricity ratio ε", *label);
            p.log_y = *log;
            for (k, &ld) in study.design.length_to_diameter.iter().enumerate() {
                let pts: Vec<(f64, f64)> = design
                    .iter()
                    .filter(|d| d.length_over_diameter == ld)
                    .map(|d| (d.eccentricity, q(d)))
                    .collect();
                p = p.with_series(Series::line(format!("L/D = {ld}"), pts).with_color(k));
            }
            p
        })
        .collect();
    let mut fig = Figure::new(panels, 2);
    fig.title = Some(format!(
        "Design curves of the finite journal bearing ({})",
        study.bearing.cavitation.name()
    ));
    write_fig(out, "bearing-design", &fig, study)
}

/// One pressure profile: L/D, its solution, (angle from h_max \[deg\], film pressure \[Pa\])
/// and (angle, asperity contact pressure \[Pa\]),
/// and the largest bush deformation \[m\] (0 for a rigid bush).
type Profile = (f64, StaticSolution, Vec<(f64, f64)>, Vec<(f64, f64)>, f64);

fn write_profiles(
    out: &mut OutDir,
    study: &BearingStudy,
    profiles: &[Profile],
) -> Result<(), RunError> {
    let mut rows = Vec::new();
    let contact = profiles.iter().any(|p| p.1.contact_load_n > 0.0);
    let mut panel = Panel::new(
        "",
        "angle from h_max / deg",
        "mid-plane film pressure p / Pa",
    );
    let mut cpanel = Panel::new(
        "",
        "angle from h_max / deg",
        "mid-plane asperity contact pressure p_c / Pa",
    );
    for (k, (ld, s, pts, cpts, _)) in profiles.iter().enumerate() {
        for (&(a, p), &(_, pc)) in pts.iter().zip(cpts) {
            rows.push(vec![*ld, a, p, pc]);
        }
        let label = format!("L/D = {ld} (ε = {:.3})", s.eccentricity);
        panel = panel.with_series(Series::line(label.clone(), pts.clone()).with_color(k));
        cpanel = cpanel.with_series(Series::line(label, cpts.clone()).with_color(k));
    }
    out.csv(
        "bearing-profiles.csv",
        &[
            "length_to_diameter",
            "angle_from_hmax_deg",
            "pressure_pa",
            "contact_pressure_pa",
        ],
        &rows,
    )?;
    let mut fig = if contact {
        Figure::new(vec![panel, cpanel], 1)
    } else {
        Figure::new(vec![panel], 1)
    };
    let what = if contact {
        "Film and asperity contact pressure"
    } else {
        "Film pressure"
    };
    fig.title = Some(if study.bearing.load_n > 0.0 {
        format!(
            "{what} for several L/D at W = {} N, {} rpm ({})",
            study.bearing.load_n,
            study.bearing.speed_rpm,
            study.bearing.cavitation.name()
        )
    } else {
        format!(
            "{what} for several L/D at ε = {} ({})",
            study.bearing.eccentricity_ratio,
            study.bearing.cavitation.name()
        )
    });
    write_fig(out, "bearing-profiles", &fig, study)
}

/// `gearwhirl keys --preset journal-bearing`.
pub fn keys() -> Result<(), RunError> {
    emit!("# Every key of a journal-bearing study file, with its default value (SI units in the key names).");
    emit!("# Optional: lubricant.temperature_c (water, Vogel law) replaces viscosity_pa_s; [[bearing.grooves]] center_deg, width_deg, length_fraction, supply_pressure_pa; film.transition_reynolds (laminar below this local Re_h).");
    emit!("# [film]: rough_surface = bush | journal | both; contact_factor = wu-zheng | mean-gap; turbulence = laminar | ng-pan | constantinescu | hirs.");
    emit!("# [bush]: model = none | winkler | influence; relaxation_scheme = aitken | fixed; coefficients = compliant (the bush follows each perturbation) | frozen.");
    emit!("{}", BearingStudy::keys().trim_end_matches('\n'));
    Ok(())
}
