//! The additional outputs Rauw lists for the Beaver model (FDC `Airdata`, `Uvw`, `Flpath`,
//! `Accel`, `Hdot` blocks): airdata, body velocities, flight path, specific forces and load
//! factors, Euler-angle rates, rate of climb.

use crate::aero::ForceMomentModel;
use crate::eom::{Aircraft, Evaluation};
use crate::{Controls, ModelError, State, WindInput, idx};
use atmosphere_turbulence::Airdata;

/// Column keys of [`Outputs::to_array`], each with its unit.
pub const OUTPUT_KEYS: [&str; 26] = [
    "dynamic_pressure_pa",
    "mach",
    "impact_pressure_pa",
    "calibrated_airspeed_mps",
    "equivalent_airspeed_mps",
    "reynolds_per_m",
    "temperature_k",
    "pressure_pa",
    "density_kgpm3",
    "u_mps",
    "v_mps",
    "w_mps",
    "flight_path_angle_rad",
    "track_angle_rad",
    "ground_speed_mps",
    "specific_force_x_mps2",
    "specific_force_y_mps2",
    "specific_force_z_mps2",
    "load_factor_x",
    "load_factor_y",
    "load_factor_z",
    "psi_dot_radps",
    "theta_dot_radps",
    "phi_dot_radps",
    "rate_of_climb_mps",
    "engine_power_kw",
];

/// Additional outputs at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs {
    /// Airdata group.
    pub airdata: Airdata,
    /// Static temperature [K].
    pub temperature_k: f64,
    /// Static pressure [Pa].
    pub pressure_pa: f64,
    /// Density [kg/m^3].
    pub density_kgpm3: f64,
    /// Body-axis airspeed components u, v, w [m/s] (air-relative).
    pub u_mps: f64,
    /// See `u_mps`.
    pub v_mps: f64,
    /// See `u_mps`.
    pub w_mps: f64,
    /// Flight-path angle of the ground velocity, positive climbing [rad].
    pub flight_path_angle_rad: f64,
    /// Track angle of the ground velocity, from north towards east [rad].
    pub track_angle_rad: f64,
    /// Ground speed (3-D) [m/s].
    pub ground_speed_mps: f64,
    /// Specific force (aerodynamic + propulsive force / mass) in body axes [m/s^2]:
    /// what an accelerometer at the c.g. reads.
    pub specific_force_body_mps2: [f64; 3],
    /// Load factors: the specific force over g0, z sign flipped so level flight reads n_z = 1.
    pub load_factor: [f64; 3],
    /// Euler-angle rates psi_dot, theta_dot, phi_dot [rad/s].
    pub euler_rates_radps: [f64; 3],
    /// Rate of climb H_dot [m/s].
    pub rate_of_climb_mps: f64,
    /// Engine power [kW].
    pub engine_power_kw: f64,
}

impl Outputs {
    /// From one evaluation of the equations of motion.
    pub fn from_evaluation<M: ForceMomentModel>(
        aircraft: &Aircraft<M>,
        x: &State,
        e: &Evaluation,
    ) -> Self {
        let v = x[idx::AIRSPEED];
        let (sa, ca) = x[idx::ALPHA].sin_cos();
        let (sb, cb) = x[idx::BETA].sin_cos();
        let xd = &e.state_dot;
        let horizontal = xd[idx::XE].hypot(xd[idx::YE]);
        let m = aircraft.data().mass.mass_kg;
        let sf = e.forces.total().force_body_n / m;
        let g0 = atmosphere_turbulence::STANDARD_GRAVITY_MPS2;
        Outputs {
            airdata: Airdata::new(&e.air, v),
            temperature_k: e.air.temperature_k,
            pressure_pa: e.air.pressure_pa,
            density_kgpm3: e.air.density_kgpm3,
            u_mps: v * ca * cb,
            v_mps: v * sb,
            w_mps: v * sa * cb,
            flight_path_angle_rad: xd[idx::ALTITUDE].atan2(horizontal),
            track_angle_rad: xd[idx::YE]
                .atan2(xd[idx::XE])
                .rem_euclid(std::f64::consts::TAU),
            ground_speed_mps: horizontal.hypot(xd[idx::ALTITUDE]),
            specific_force_body_mps2: [sf.x, sf.y, sf.z],
            load_factor: [sf.x / g0, sf.y / g0, -sf.z / g0],
            euler_rates_radps: [xd[idx::PSI], xd[idx::THETA], xd[idx::PHI]],
            rate_of_climb_mps: xd[idx::ALTITUDE],
            engine_power_kw: e.forces.engine_power_kw,
        }
    }

    /// The outputs in the order of [`OUTPUT_KEYS`].
    pub fn to_array(&self) -> [f64; 26] {
        let a = &self.airdata;
        [
            a.dynamic_pressure_pa,
            a.mach,
            a.impact_pressure_pa,
            a.calibrated_airspeed_mps,
            a.equivalent_airspeed_mps,
            a.reynolds_per_m,
            self.temperature_k,
            self.pressure_pa,
            self.density_kgpm3,
            self.u_mps,
            self.v_mps,
            self.w_mps,
            self.flight_path_angle_rad,
            self.track_angle_rad,
            self.ground_speed_mps,
            self.specific_force_body_mps2[0],
            self.specific_force_body_mps2[1],
            self.specific_force_body_mps2[2],
            self.load_factor[0],
            self.load_factor[1],
            self.load_factor[2],
            self.euler_rates_radps[0],
            self.euler_rates_radps[1],
            self.euler_rates_radps[2],
            self.rate_of_climb_mps,
            self.engine_power_kw,
        ]
    }
}

impl<M: ForceMomentModel> Aircraft<M> {
    /// The additional outputs at (x, u, wind).
    pub fn outputs(
        &self,
        x: &State,
        u: &Controls,
        wind: &WindInput,
    ) -> Result<Outputs, ModelError> {
        let e = self.evaluate(x, u, wind)?;
        Ok(Outputs::from_evaluation(self, x, &e))
    }
}
