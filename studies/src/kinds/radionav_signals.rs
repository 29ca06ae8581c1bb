//! `radionav-signals`: the ILS and VOR signal models mapped over the approach area - the
//! localizer current in the horizontal plane and the glideslope current in the vertical plane
//! of the centreline (grey outside the ICAO Annex 10 coverage), the glideslope current
//! against height at a fixed distance, a VOR course-deviation map with the cone of silence,
//! and beam-noise records with their statistics.

use crate::StudyError;
use crate::base::{Call, StudyOutput};
use crate::figure::{Figure, HeatMap, Panel, Series};
use crate::output::Table;
use radionav::{
    EarthPosition, EarthVelocity, Ils, IlsNoise, IlsNoiseSample, Runway, RunwayFramePosition, Vor,
    VorStation,
};

crate::study_params! {
    /// Parameters of a `radionav-signals` study.
    pub struct Params {
        /// Approach speed for the beam noise [m/s].
        pub approach_speed_mps: f64,
        /// Length of the noise records [s].
        pub noise_duration_s: f64,
        /// Sample period of the noise records [s].
        pub noise_step_s: f64,
        /// Altitude of the VOR map [m].
        pub vor_map_altitude_m: f64
    }
}

const STILL: EarthVelocity = EarthVelocity {
    xe_dot_mps: 0.0,
    ye_dot_mps: 0.0,
    altitude_dot_mps: 0.0,
};

fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| a + (b - a) * k as f64 / (n - 1) as f64)
        .collect()
}

/// Runs the study.
pub fn run(p: &Params, _call: &Call) -> Result<StudyOutput, StudyError> {
    let runway = Runway::default();
    let ils = Ils::new(&runway)?;
    let at = |xf: f64, yf: f64, hf: f64| {
        ils.earth_from_runway(RunwayFramePosition {
            xf_m: xf,
            yf_m: yf,
            hf_m: hf,
        })
    };
    let mut out = StudyOutput::default();
    // The beam currents mapped over a plane: the localizer in the horizontal plane 300 m
    // above the runway, the glideslope in the vertical plane through the centreline.
    let maps = [
        BeamMap {
            name: "localizer-map",
            caption: "Localizer current over the approach area at 300 m, saturating at 150 uA; grey outside the Annex 10 coverage (25 NM within 10 deg, 17 NM to 35 deg).",
            grid: [
                linspace(-50_000.0, 1_000.0, 103),
                linspace(-15_000.0, 15_000.0, 61),
            ],
            header: ["xf_m", "yf_m", "localizer_current_ua", "localizer_valid"],
            labels: MapLabels {
                title: "Localizer current (positive: right of the centreline, fly left)",
                x: "distance along the runway axis from the threshold xf [m]",
                y: "lateral position yf [m]",
                colorbar: "localizer current [uA]",
            },
            place: |x, y| (x, y, 300.0),
            beam: |s| &s.localizer,
        },
        BeamMap {
            name: "glideslope-map",
            caption: "Glideslope current in the vertical plane of the centreline; grey outside the coverage (10 NM, 0.45 to 1.75 of the glide-path angle).",
            grid: [linspace(-20_000.0, 0.0, 101), linspace(0.0, 2_000.0, 81)],
            header: ["xf_m", "hf_m", "glideslope_current_ua", "glideslope_valid"],
            labels: MapLabels {
                title: "Glideslope current on the centreline (positive: above the path, fly down)",
                x: "distance along the runway axis from the threshold xf [m]",
                y: "height above the runway [m]",
                colorbar: "glideslope current [uA]",
            },
            place: |x, h| (x, 0.0, h),
            beam: |s| &s.glideslope,
        },
    ];
    for BeamMap {
        name,
        caption,
        grid: [us, vs],
        header,
        labels,
        place,
        beam,
    } in maps
    {
        let (map, table) = signal_map(us, vs, &header, &labels, |u, v| {
            let (xf, yf, hf) = place(u, v);
            let s = ils.signals(at(xf, yf, hf), STILL, IlsNoiseSample::default());
            (beam(&s).current_ua, beam(&s).valid)
        });
        out.heat(name, caption, map, table);
    }
    // Glideslope current against height, 5 km from the glideslope antenna.
    let gamma = ils.glide_path_angle_rad();
    let x_gs = runway.glideslope_distance_past_threshold_m;
    let distance = 5_000.0;
    let heights = linspace(0.0, 700.0, 351);
    let mut table = Table::new(&[
        "height_m",
        "glideslope_current_ua",
        "glideslope_unsaturated_ua",
        "glideslope_valid",
    ]);
    let (mut cur, mut raw) = (Vec::new(), Vec::new());
    for &h in &heights {
        let s = ils.signals(
            at(x_gs - distance, runway.glideslope_lateral_offset_m, h),
            STILL,
            IlsNoiseSample::default(),
        );
        cur.push(if s.glideslope.valid {
            s.glideslope.current_ua
        } else {
            f64::NAN
        });
        raw.push(s.glideslope.unsaturated_current_ua);
        table.push(vec![
            h,
            s.glideslope.current_ua,
            s.glideslope.unsaturated_current_ua,
            f64::from(u8::from(s.glideslope.valid)),
        ]);
    }
    let mut panel = Panel::new(
        format!("{} km from the glideslope antenna", distance / 1000.0),
        "height above the runway [m]",
        "glideslope current [uA]",
    );
    panel.series.push(Series::line(
        "current (valid, saturated)",
        heights.clone(),
        cur,
    ));
    panel.series.push(
        Series::line("unsaturated current", heights.clone(), raw)
            .with_style(crate::figure::LineStyle::Dashed),
    );
    let h_of = |frac: f64| distance * (frac * gamma).tan();
    panel.vlines = vec![
        (h_of(1.0), "on path".into()),
        (h_of(0.88), "0.88 θ".into()),
        (h_of(1.12), "1.12 θ".into()),
        (h_of(0.45), "0.45 θ".into()),
        (h_of(1.75), "1.75 θ".into()),
    ];
    panel.hlines = vec![(75.0, "75 uA".into()), (-75.0, "-75 uA".into())];
    panel.y_range = Some((-300.0, 300.0));
    out.plot("glideslope-profile", "Glideslope current against height at 5 km: linear through the path (75 uA at 0.12 of the glide-path angle), saturating at 150 uA, flagged outside 0.45 to 1.75 of the angle.", Figure::new("Glideslope current against height", vec![panel]), table);
    // VOR course deviation around the station (course 0 deg), cone of silence.
    let vor = Vor::new(&VorStation::default())?;
    let grid = linspace(-20_000.0, 20_000.0, 81);
    let mut dev = vec![vec![f64::NAN; grid.len()]; grid.len()];
    let mut table = Table::new(&["xe_m", "ye_m", "course_deviation_deg", "valid"]);
    for (iy, &x) in grid.iter().enumerate() {
        for (ix, &y) in grid.iter().enumerate() {
            let s = vor.signal(
                EarthPosition {
                    xe_m: x,
                    ye_m: y,
                    altitude_m: p.vor_map_altitude_m,
                },
                STILL,
            );
            if s.valid {
                dev[iy][ix] = s.course_deviation_rad.to_degrees().clamp(-10.0, 10.0);
            }
            table.push(vec![
                x,
                y,
                s.course_deviation_rad.to_degrees(),
                f64::from(u8::from(s.valid)),
            ]);
        }
    }
    let map = HeatMap {
        title: format!(
            "VOR course deviation from the 0 deg course at {} m (CDI range +-10 deg)",
            p.vor_map_altitude_m
        ),
        x_label: "east ye [m]".into(),
        y_label: "north xe [m]".into(),
        colorbar_label: "course deviation [deg]".into(),
        x: grid.clone(),
        y: grid,
        values: dev,
        ..HeatMap::default()
    };
    out.heat("vor-map", "VOR course deviation around the station, clipped to the +-10 deg of a course-deviation indicator; the grey disc is the cone of silence (above 40 deg elevation).", map, table);
    // Beam noise records.
    let mut noise = IlsNoise::agard(p.approach_speed_mps, p.seed.unwrap_or(1))?;
    let n = (p.noise_duration_s / p.noise_step_s).round() as usize;
    let mut table = Table::new(&["time_s", "localizer_noise_ua", "glideslope_noise_ua"]);
    let (mut t, mut l, mut g) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for k in 0..n {
        let s = noise.step(p.noise_step_s);
        let time = (k + 1) as f64 * p.noise_step_s;
        t.push(time);
        l.push(s.localizer_ua);
        g.push(s.glideslope_ua);
        table.push(vec![time, s.localizer_ua, s.glideslope_ua]);
    }
    let sigma = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    out.metric("localizer_noise_sigma_ua", sigma(&l));
    out.metric("glideslope_noise_sigma_ua", sigma(&g));
    let show = n.min((120.0 / p.noise_step_s) as usize);
    let mut pl = Panel::new(
        "localizer beam noise (L = 130 m)",
        "time [s]",
        "current [uA]",
    );
    pl.series.push(Series::line(
        "localizer",
        t[..show].to_vec(),
        l[..show].to_vec(),
    ));
    let mut pg = Panel::new(
        "glideslope beam noise (L = 85 m)",
        "time [s]",
        "current [uA]",
    );
    pg.series
        .push(Series::line("glideslope", t[..show].to_vec(), g[..show].to_vec()).with_color(1));
    let fig = Figure {
        columns: 1,
        ..Figure::new(
            format!(
                "ILS beam noise at {} m/s (first 120 s)",
                p.approach_speed_mps
            ),
            vec![pl, pg],
        )
    };
    out.plot("beam-noise", "AGARD R-632-type beam noise: first-order filtered white noise, sigma 15 uA, correlation time L/V.", fig, table);
    // Checks against the analytic geometry.
    let off = ils
        .signals(at(0.0, 150.0 / 1.4, 0.0), STILL, IlsNoiseSample::default())
        .localizer
        .unsaturated_current_ua;
    out.metric("localizer_current_107m_off_at_threshold_ua", off);
    let point = at(
        x_gs - distance,
        runway.glideslope_lateral_offset_m,
        distance * ((1.0 + 0.12) * gamma).tan(),
    );
    let c75 = ils
        .signals(point, STILL, IlsNoiseSample::default())
        .glideslope
        .current_ua;
    out.metric("glideslope_current_at_0p12_ua", c75);
    let ok = (off - 150.0).abs() < 0.5
        && (c75 - 75.0).abs() < 0.5
        && (sigma(&l) / 15.0 - 1.0).abs() < 0.15
        && (sigma(&g) / 15.0 - 1.0).abs() < 0.15;
    out.flag("criteria_met", ok);
    out.headline = Some("localizer_current_107m_off_at_threshold_ua".into());
    Ok(out)
}

/// A signal over a grid: the map (NaN where the signal is invalid, rows along `ys`) and the
/// table of every point (x, y, current, valid).
fn signal_map(
    xs: Vec<f64>,
    ys: Vec<f64>,
    header: &[&str; 4],
    labels: &MapLabels,
    signal: impl Fn(f64, f64) -> (f64, bool),
) -> (HeatMap, Table) {
    let mut values = vec![vec![f64::NAN; xs.len()]; ys.len()];
    let mut table = Table::new(header);
    for (iy, &y) in ys.iter().enumerate() {
        for (ix, &x) in xs.iter().enumerate() {
            let (current, valid) = signal(x, y);
            if valid {
                values[iy][ix] = current;
            }
            table.push(vec![x, y, current, f64::from(u8::from(valid))]);
        }
    }
    let map = HeatMap {
        title: labels.title.into(),
        x_label: labels.x.into(),
        y_label: labels.y.into(),
        colorbar_label: labels.colorbar.into(),
        x: xs,
        y: ys,
        values,
        ..HeatMap::default()
    };
    (map, table)
}

/// One beam-current map: its file stem and caption, the grid (u, v) and the CSV header, the
/// labels, the runway-frame point (xf, yf, hf) at a grid node and the beam it shows.
struct BeamMap {
    name: &'static str,
    caption: &'static str,
    grid: [Vec<f64>; 2],
    header: [&'static str; 4],
    labels: MapLabels,
    place: fn(f64, f64) -> (f64, f64, f64),
    beam: fn(&radionav::IlsSignals) -> &radionav::BeamSignal,
}

/// The title and axis labels of a signal map.
struct MapLabels {
    title: &'static str,
    x: &'static str,
    y: &'static str,
    colorbar: &'static str,
}
