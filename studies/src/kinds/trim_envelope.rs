//! `trim-envelope`: the trimmed angle of attack, elevator, manifold pressure, aileron and
//! rudder over airspeed x altitude (level flight) and over turn rate x climb rate (at the
//! design airspeed and altitude), as curves and heat maps. Conditions that cannot be trimmed
//! within the aircraft's limits are left blank (grey) and counted.

use crate::StudyError;
use crate::base::{Call, StudyOutput};
use crate::batch::{Batch, execute};
use crate::figure::{Figure, HeatMap, Panel, Series};
use crate::output::Table;
use crate::trim_options::TrimOptions;
use beaver_model::{cidx, idx};
use trim_lin::TrimError;

crate::study_params! {
    /// Parameters of a `trim-envelope` study.
    pub struct Params {
        /// The design condition.
        pub trim: TrimOptions,
        /// Airspeeds [m/s].
        pub airspeeds_mps: Vec<f64>,
        /// Altitudes [m].
        pub altitudes_m: Vec<f64>,
        /// Turn rates [deg/s].
        pub turn_rates_degps: Vec<f64>,
        /// Climb rates [m/s].
        pub climb_rates_mps: Vec<f64>
    }
}

/// The five trimmed quantities: key, label, and how to read them from a trim.
const QUANTITIES: [(&str, &str); 5] = [
    ("alpha_deg", "angle of attack α [deg]"),
    ("elevator_deg", "elevator δe [deg]"),
    ("manifold_pressure_inhg", "manifold pressure pz [inHg]"),
    ("aileron_deg", "aileron δa [deg]"),
    ("rudder_deg", "rudder δr [deg]"),
];

/// The five quantities, or None where the condition cannot be trimmed within the limits (a
/// grey cell). A condition outside the model's domain (an altitude beyond the atmosphere, an
/// airspeed <= 0) is an error, not a cell: it names the grid key that holds the value (`grid`:
/// the trim's field and the grid key of each of the grid's two axes).
fn quantities(
    o: &TrimOptions,
    grid: [(&str, &'static str); 2],
) -> Result<Option<[f64; 5]>, StudyError> {
    match o.trim() {
        Ok((_, t)) => Ok(Some([
            t.state[idx::ALPHA].to_degrees(),
            t.controls[cidx::ELEVATOR].to_degrees(),
            t.controls[cidx::MANIFOLD_PRESSURE],
            t.controls[cidx::AILERON].to_degrees(),
            t.controls[cidx::RUDDER].to_degrees(),
        ])),
        Err(StudyError::Trim(TrimError::InvalidSpec { field, message })) => {
            let key = grid
                .iter()
                .find(|(f, _)| *f == field)
                .map_or(field, |g| g.1);
            Err(StudyError::Trim(TrimError::InvalidSpec {
                field: key,
                message: format!("holds a value the trim refuses: {field} {message}"),
            }))
        }
        Err(_) => Ok(None),
    }
}

/// Reshapes run results (one per grid point, x fastest) into values[quantity][iy][ix].
fn grid(runs: &[Option<[f64; 5]>], nx: usize, ny: usize) -> Vec<Vec<Vec<f64>>> {
    let at = |ix: usize, iy: usize, q: usize| runs[iy * nx + ix].map_or(f64::NAN, |r| r[q]);
    (0..5)
        .map(|q| {
            (0..ny)
                .map(|iy| (0..nx).map(|ix| at(ix, iy, q)).collect())
                .collect()
        })
        .collect()
}

/// Every grid point is one run: the airspeed x altitude grid first, then turn x climb.
impl Batch for Params {
    type Run = Option<[f64; 5]>;

    fn count(&self) -> usize {
        self.airspeeds_mps.len() * self.altitudes_m.len()
            + self.turn_rates_degps.len() * self.climb_rates_mps.len()
    }

    fn run(&self, index: usize) -> Result<Option<[f64; 5]>, StudyError> {
        let first = self.airspeeds_mps.len() * self.altitudes_m.len();
        let (options, grid) = if index < first {
            let (ix, iy) = (
                index % self.airspeeds_mps.len(),
                index / self.airspeeds_mps.len(),
            );
            let o = TrimOptions {
                airspeed_mps: self.airspeeds_mps[ix],
                altitude_m: self.altitudes_m[iy],
                ..self.trim
            };
            (
                o,
                [
                    ("airspeed_mps", "airspeeds_mps"),
                    ("altitude_m", "altitudes_m"),
                ],
            )
        } else {
            let k = index - first;
            let (ix, iy) = (
                k % self.turn_rates_degps.len(),
                k / self.turn_rates_degps.len(),
            );
            let o = TrimOptions {
                turn_rate_degps: self.turn_rates_degps[ix],
                climb_rate_mps: Some(self.climb_rates_mps[iy]),
                flight_path_angle_deg: None,
                ..self.trim
            };
            let grid = [
                ("turn_rate", "turn_rates_degps"),
                ("flight_path_angle", "climb_rates_mps"),
            ];
            (o, grid)
        };
        quantities(&options, grid)
    }

    fn finish(&self, runs: Vec<Option<[f64; 5]>>) -> Result<StudyOutput, StudyError> {
        finish(self, &runs)
    }
}

/// Runs the study (a batch: shardable, see [`crate::batch`]).
pub fn run(p: &Params, call: &Call) -> Result<StudyOutput, StudyError> {
    let ctx = call.ctx;
    p.trim.trim()?; // the design point itself must trim
    execute(&p.name, p, ctx)
}

fn finish(p: &Params, runs: &[Option<[f64; 5]>]) -> Result<StudyOutput, StudyError> {
    let mut out = StudyOutput::default();
    let first = p.airspeeds_mps.len() * p.altitudes_m.len();
    let vh = grid(&runs[..first], p.airspeeds_mps.len(), p.altitudes_m.len());
    let tc = grid(
        &runs[first..],
        p.turn_rates_degps.len(),
        p.climb_rates_mps.len(),
    );
    for (label, xs, ys, xlab, ylab, series_lab, values, stem) in [
        (
            "airspeed x altitude (level flight)",
            &p.airspeeds_mps,
            &p.altitudes_m,
            "airspeed [m/s]",
            "altitude [m]",
            "H = {} m",
            &vh,
            "airspeed-altitude",
        ),
        (
            "turn rate x climb rate",
            &p.turn_rates_degps,
            &p.climb_rates_mps,
            "turn rate [deg/s]",
            "climb rate [m/s]",
            "climb {} m/s",
            &tc,
            "turn-climb",
        ),
    ] {
        let mut header = vec![
            xlab.split(' ').next().unwrap_or("x").to_string() + "_x",
            ylab.split(' ').next().unwrap_or("y").to_string() + "_y",
        ];
        header.extend(QUANTITIES.iter().map(|(k, _)| k.to_string()));
        let mut table = Table::new(&header);
        for (iy, &y) in ys.iter().enumerate() {
            for (ix, &x) in xs.iter().enumerate() {
                let mut row = vec![x, y];
                row.extend((0..5).map(|q| values[q][iy][ix]));
                table.push(row);
            }
        }
        let infeasible = values[0].iter().flatten().filter(|v| v.is_nan()).count();
        out.metric(
            format!("{}_untrimmable_points", stem.replace('-', "_")),
            infeasible as f64,
        );
        let panels: Vec<Panel> = QUANTITIES
            .iter()
            .enumerate()
            .map(|(q, (_, qlab))| {
                let mut panel = Panel::new(qlab.split(" [").next().unwrap_or(""), xlab, *qlab);
                for (iy, &y) in ys.iter().enumerate() {
                    panel.series.push(
                        Series::line(
                            series_lab.replace("{}", &y.to_string()),
                            xs.clone(),
                            values[q][iy].clone(),
                        )
                        .with_color(iy),
                    );
                }
                panel
            })
            .collect();
        out.plot(
            &format!("curves-{stem}"),
            &format!("Trimmed quantities over {label}."),
            Figure::new(format!("Trim over {label}"), panels),
            table.clone(),
        );
        for (q, (key, qlab)) in QUANTITIES.iter().enumerate() {
            let map = HeatMap {
                title: format!(
                    "Trimmed {} over {label}",
                    qlab.split(" [").next().unwrap_or("")
                ),
                x_label: xlab.into(),
                y_label: ylab.into(),
                colorbar_label: (*qlab).into(),
                x: xs.clone(),
                y: ys.clone(),
                values: values[q].clone(),
                ..HeatMap::default()
            };
            let mut data = Table::new(&[header[0].clone(), header[1].clone(), key.to_string()]);
            for row in &table.rows {
                data.push(vec![row[0], row[1], row[2 + q]]);
            }
            out.heat(
                &format!("map-{stem}-{}", key.replace('_', "-")),
                &format!("Trimmed {qlab} over {label} (grey: not trimmable within the limits)."),
                map,
                data,
            );
        }
    }
    // Design-point values.
    for (q, (key, _)) in QUANTITIES.iter().enumerate() {
        out.metric(
            format!("design_{key}"),
            // The design point trims (checked before the grid).
            (quantities(&p.trim, [("", ""); 2]).ok().flatten()).map_or(f64::NAN, |v| v[q]),
        );
    }
    out.headline = Some("design_manifold_pressure_inhg".into());
    Ok(out)
}
