//! Aircraft data: typed, validated parameters deserialized from TOML.
//!
//! The built-in Beaver data is `data/beaver.toml`, embedded at compile time
//! ([`AircraftData::beaver_fdc`]); any other file with the same structure can be loaded with
//! [`AircraftData::load`]. Validation (positive mass and areas, positive-definite inertia
//! tensor, complete coefficient tables, ordered limits) runs once at load time.

use crate::{FileError, ModelError};
use nalgebra::Matrix3;
use serde::Deserialize;

/// Number of aerodynamic regressors of FDC's polynomial model.
pub const AERO_REGRESSORS: usize = 19;
/// Number of propulsion regressors of FDC's engine model.
pub const PROP_REGRESSORS: usize = 4;

/// The regressor names of the aerodynamic model, in the order of the coefficient rows.
pub const AERO_REGRESSOR_NAMES: [&str; AERO_REGRESSORS] = [
    "1",
    "alpha",
    "alpha^2",
    "alpha^3",
    "beta",
    "beta^2",
    "beta^3",
    "pb/2V",
    "qc/V",
    "rb/2V",
    "de",
    "df",
    "da",
    "dr",
    "alpha*df",
    "alpha*dr",
    "alpha*da",
    "de*beta^2",
    "betadot*b/2V",
];
/// The regressor names of the propulsion model.
pub const PROP_REGRESSOR_NAMES: [&str; PROP_REGRESSORS] =
    ["dpt", "dpt^3", "alpha*dpt^2", "alpha^2*dpt"];

/// Complete aircraft description.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AircraftData {
    /// Human-readable name.
    pub name: String,
    /// Where the numbers come from.
    pub source: String,
    /// Reference geometry.
    pub geometry: Geometry,
    /// Mass and inertia.
    pub mass: MassProperties,
    /// Aerodynamic coefficient tables.
    pub aerodynamics: AeroCoefficients,
    /// Engine and propeller model.
    pub propulsion: Propulsion,
    /// Control and engine limits.
    pub limits: Limits,
}

/// Reference geometry.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Geometry {
    /// Mean aerodynamic chord c [m].
    pub chord_m: f64,
    /// Wing span b [m].
    pub span_m: f64,
    /// Wing area S [m^2].
    pub wing_area_m2: f64,
}

/// Mass and inertia tensor entries (body axes; products of inertia J = integral xy dm etc.,
/// entering the tensor with a minus sign, NASA TP 2768 convention as in FDC).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassProperties {
    /// Mass [kg].
    pub mass_kg: f64,
    /// Moment of inertia about x [kg m^2].
    pub ix_kgm2: f64,
    /// Moment of inertia about y [kg m^2].
    pub iy_kgm2: f64,
    /// Moment of inertia about z [kg m^2].
    pub iz_kgm2: f64,
    /// Product of inertia Jxy [kg m^2].
    pub jxy_kgm2: f64,
    /// Product of inertia Jxz [kg m^2].
    pub jxz_kgm2: f64,
    /// Product of inertia Jyz [kg m^2].
    pub jyz_kgm2: f64,
}

impl MassProperties {
    /// The inertia tensor [[Ix, -Jxy, -Jxz], [-Jxy, Iy, -Jyz], [-Jxz, -Jyz, Iz]] [kg m^2].
    pub fn inertia_tensor_kgm2(&self) -> Matrix3<f64> {
        Matrix3::new(
            self.ix_kgm2,
            -self.jxy_kgm2,
            -self.jxz_kgm2, //
            -self.jxy_kgm2,
            self.iy_kgm2,
            -self.jyz_kgm2, //
            -self.jxz_kgm2,
            -self.jyz_kgm2,
            self.iz_kgm2,
        )
    }
}

/// The kind of aerodynamic model the coefficient tables belong to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AeroModelKind {
    /// FDC's 19-regressor polynomial (Tjee & Mulder 1988).
    FdcPolynomial,
}

/// Aerodynamic coefficient tables: one row of 19 per coefficient.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AeroCoefficients {
    /// Model structure.
    pub model: AeroModelKind,
    /// Where the flight-test-derived model holds (`[aerodynamics.validity]`).
    pub validity: ValidityRanges,
    /// The 6x19 matrix AM over [`AERO_REGRESSOR_NAMES`] (`[aerodynamics.coefficients]`).
    pub coefficients: CoefficientRows,
}

/// The ranges of true airspeed, angle of attack and sideslip inside which the aerodynamic
/// model is valid, each `[lowest, highest]`; a flight that leaves them stops with an error.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValidityRanges {
    /// True airspeed [m/s].
    pub airspeed_mps: [f64; 2],
    /// Angle of attack [deg].
    pub alpha_deg: [f64; 2],
    /// Sideslip angle [deg].
    pub beta_deg: [f64; 2],
}

/// A coefficient matrix stored by rows: the regressor names, then one row per coefficient,
/// `C = row . r` over the regressors r. The rows are the body-axis force coefficients `cx`,
/// `cy`, `cz` and the moment coefficients `cl`, `cm`, `cn` (rolling, pitching, yawing), each
/// with one entry per regressor. The aerodynamic (AM) and propulsive (EM) matrices share it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct CoefficientRows {
    /// Regressor names; must equal the model's ([`AERO_REGRESSOR_NAMES`] or
    /// [`PROP_REGRESSOR_NAMES`]).
    pub regressors: Vec<String>,
    pub cx: Vec<f64>,
    pub cy: Vec<f64>,
    pub cz: Vec<f64>,
    pub cl: Vec<f64>,
    pub cm: Vec<f64>,
    pub cn: Vec<f64>,
}

impl CoefficientRows {
    /// The rows with their keys, in the order CX, CY, CZ, Cl, Cm, Cn.
    pub fn rows(&self) -> [(&'static str, &[f64]); 6] {
        [
            ("cx", &self.cx),
            ("cy", &self.cy),
            ("cz", &self.cz),
            ("cl", &self.cl),
            ("cm", &self.cm),
            ("cn", &self.cn),
        ]
    }

    /// Checks the names against the model's and that every row is complete and finite;
    /// `table` is the dotted key of the table for the messages.
    fn check(
        &self,
        table: &str,
        names: &[&str],
        bad: &impl Fn(&str, String) -> ModelError,
    ) -> Result<(), ModelError> {
        let names_match = self.regressors.len() == names.len()
            && self.regressors.iter().zip(names).all(|(a, b)| a == b);
        if !names_match {
            return Err(bad(
                &format!("{table}.regressors"),
                format!("must be exactly {names:?}"),
            ));
        }
        for (key, row) in self.rows() {
            let field = format!("{table}.{key}");
            if row.len() != names.len() {
                let n = names.len();
                let message = format!(
                    "has {} entries, expected {n} (one per regressor)",
                    row.len()
                );
                return Err(bad(&field, message));
            }
            if let Some(v) = row.iter().find(|v| !v.is_finite()) {
                return Err(bad(&field, format!("holds a non-finite value {v}")));
            }
        }
        Ok(())
    }
}

impl AeroCoefficients {
    /// The model's validity ranges in the model's units: (state index, lowest, highest) for
    /// airspeed [m/s], alpha and beta [rad].
    pub fn validity_ranges(&self) -> [(usize, f64, f64); 3] {
        let v = &self.validity;
        let r = f64::to_radians;
        [
            (crate::idx::AIRSPEED, v.airspeed_mps[0], v.airspeed_mps[1]),
            (crate::idx::ALPHA, r(v.alpha_deg[0]), r(v.alpha_deg[1])),
            (crate::idx::BETA, r(v.beta_deg[0]), r(v.beta_deg[1])),
        ]
    }
}

/// Engine power and propeller slipstream model (FDC `Power (Beaver)`, `Engmod (Beaver)`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Propulsion {
    /// Conversion of the power bracket (metric hp) to kW.
    pub kw_per_hp: f64,
    /// Constant power term [hp].
    pub p0_hp: f64,
    /// Coefficient of (pz + pz_offset)(n + n_offset) [hp/(inHg rpm)].
    pub k_pn: f64,
    /// Manifold-pressure offset [inHg].
    pub pz_offset_inhg: f64,
    /// Engine-speed offset [rpm].
    pub n_offset_rpm: f64,
    /// Altitude (density) term constant [hp].
    pub k_rho_hp: f64,
    /// Altitude (density) term engine-speed factor [hp/rpm].
    pub k_rho_n: f64,
    /// Reference density of the altitude term [kg/m^3].
    pub rho_ref_kgpm3: f64,
    /// Constant of the total-pressure increase dpt.
    pub dpt0: f64,
    /// Factor of P/(rho V^3/2) in dpt, with P in kW.
    pub dpt_k: f64,
    /// The 6x4 matrix EM over [`PROP_REGRESSOR_NAMES`] (`[propulsion.coefficients]`).
    pub coefficients: CoefficientRows,
}

/// Control-surface and engine limits, in the file's units (deg, rpm, inHg).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Limits {
    pub elevator_min_deg: f64,
    pub elevator_max_deg: f64,
    pub aileron_min_deg: f64,
    pub aileron_max_deg: f64,
    pub rudder_min_deg: f64,
    pub rudder_max_deg: f64,
    pub flaps_min_deg: f64,
    pub flaps_max_deg: f64,
    pub engine_speed_min_rpm: f64,
    pub engine_speed_max_rpm: f64,
    pub manifold_pressure_min_inhg: f64,
    pub manifold_pressure_max_inhg: f64,
}

impl Limits {
    /// Lower and upper bound of each control input in the model's units
    /// (rad for the surfaces, rpm, inHg), in the order of [`crate::CONTROL_KEYS`].
    pub fn control_bounds(&self) -> [(f64, f64); 6] {
        let r = f64::to_radians;
        [
            (r(self.elevator_min_deg), r(self.elevator_max_deg)),
            (r(self.aileron_min_deg), r(self.aileron_max_deg)),
            (r(self.rudder_min_deg), r(self.rudder_max_deg)),
            (r(self.flaps_min_deg), r(self.flaps_max_deg)),
            (self.engine_speed_min_rpm, self.engine_speed_max_rpm),
            (
                self.manifold_pressure_min_inhg,
                self.manifold_pressure_max_inhg,
            ),
        ]
    }
}

const EMBEDDED_BEAVER: &str = include_str!("../data/beaver.toml");

impl AircraftData {
    /// FDC 1.3.3's DHC-2 Beaver, from the embedded `data/beaver.toml`, parsed and validated
    /// once per process and cloned after that (a trim from Python or `studies trim` builds
    /// its aircraft per call; parsing the file cost more than the trim itself).
    pub fn beaver_fdc() -> Self {
        static BEAVER: std::sync::OnceLock<AircraftData> = std::sync::OnceLock::new();
        BEAVER
            .get_or_init(|| {
                Self::from_toml_str(EMBEDDED_BEAVER, "<embedded beaver.toml>")
                    .expect("the embedded Beaver data is valid (tested)")
            })
            .clone()
    }

    /// Loads and validates aircraft data from a TOML file.
    pub fn load(path: &std::path::Path) -> Result<Self, ModelError> {
        let text = FileError::read(path, "aircraft data")?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses and validates aircraft data; `file` names the source in error messages.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self, ModelError> {
        let data: AircraftData =
            toml::from_str(text).map_err(|e| FileError::parse(file, text, &e))?;
        data.validate(file)?;
        Ok(data)
    }

    fn validate(&self, file: &str) -> Result<(), ModelError> {
        let bad = |field: &str, message: String| ModelError::InvalidField {
            file: file.to_string(),
            field: field.to_string(),
            message,
        };
        let positive = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(bad(field, format!("must be a positive number, got {v}")))
            }
        };
        positive("geometry.chord_m", self.geometry.chord_m)?;
        positive("geometry.span_m", self.geometry.span_m)?;
        positive("geometry.wing_area_m2", self.geometry.wing_area_m2)?;
        positive("mass.mass_kg", self.mass.mass_kg)?;
        let inertia = self.mass.inertia_tensor_kgm2();
        if inertia.iter().any(|v| !v.is_finite()) || inertia.cholesky().is_none() {
            return Err(bad(
                "mass",
                "the inertia tensor [[Ix,-Jxy,-Jxz],[-Jxy,Iy,-Jyz],[-Jxz,-Jyz,Iz]] is not positive definite"
                    .into(),
            ));
        }
        let a = &self.aerodynamics;
        a.coefficients
            .check("aerodynamics.coefficients", &AERO_REGRESSOR_NAMES, &bad)?;
        let v = &a.validity;
        let [lo, hi] = v.airspeed_mps;
        if !(lo > 0.0 && hi > lo && hi.is_finite()) {
            return Err(bad(
                "aerodynamics.validity.airspeed_mps",
                format!("the validity range must satisfy 0 < min < max, got {lo} .. {hi}"),
            ));
        }
        for (name, [lo, hi]) in [("alpha", v.alpha_deg), ("beta", v.beta_deg)] {
            if !(lo.is_finite() && hi.is_finite() && -90.0 < lo && lo < hi && hi < 90.0) {
                return Err(bad(
                    &format!("aerodynamics.validity.{name}_deg"),
                    format!(
                        "the validity range must satisfy -90 < min < max < 90, got {lo} .. {hi}"
                    ),
                ));
            }
        }
        let p = &self.propulsion;
        p.coefficients
            .check("propulsion.coefficients", &PROP_REGRESSOR_NAMES, &bad)?;
        positive("propulsion.rho_ref_kgpm3", p.rho_ref_kgpm3)?;
        positive("propulsion.kw_per_hp", p.kw_per_hp)?;
        let l = &self.limits;
        for (name, lo, hi) in [
            ("elevator", l.elevator_min_deg, l.elevator_max_deg),
            ("aileron", l.aileron_min_deg, l.aileron_max_deg),
            ("rudder", l.rudder_min_deg, l.rudder_max_deg),
            ("flaps", l.flaps_min_deg, l.flaps_max_deg),
            (
                "engine_speed",
                l.engine_speed_min_rpm,
                l.engine_speed_max_rpm,
            ),
            (
                "manifold_pressure",
                l.manifold_pressure_min_inhg,
                l.manifold_pressure_max_inhg,
            ),
        ] {
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(bad(
                    &format!("limits.{name}"),
                    format!("minimum {lo} must be below maximum {hi}"),
                ));
            }
        }
        Ok(())
    }
}
