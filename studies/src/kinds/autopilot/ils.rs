//! `ils-approach`: LOC and GS armed in HH/ALH, coupled by FDC's criteria and tracked down to
//! the stop height, in calm air or through the shared disturbed-approach setup (crosswind,
//! turbulence, ILS errors and noise, [`super::approach`]). Criteria: the GS and LOC deviations
//! over the evaluated segment (largest or 95th percentile).

use super::approach::{self, Approach, Disturbances};
use super::prelude::*;
use super::{abs_quantile, beam_deviation_ua};
use atmosphere_turbulence::TurbulenceConfig;
use radionav::Category;
use serde::Deserialize;

/// Which statistic of the deviations the criteria use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Statistic {
    /// The largest |deviation|.
    Max,
    /// The 95th percentile of |deviation|.
    P95,
}

crate::study_params! {
    /// Parameters of an `ils-approach` study.
    pub struct Params {
        /// Gain set.
        #[serde(default = "super::default_gains")]
        pub gains: String,
        /// Where the approach starts.
        pub approach: Approach,
        /// The flight ends below this height above the runway [m].
        pub stop_height_m: f64,
        /// The evaluated segment starts below this height [m].
        pub segment_top_m: f64,
        /// Statistic of the criteria.
        pub statistic: Statistic,
        /// Limit on the glideslope deviation [uA].
        pub gs_limit_ua: f64,
        /// Limit on the localizer deviation [uA].
        pub loc_limit_ua: f64,
        /// Steady crosswind from the right of the approach [m/s].
        #[serde(default)]
        pub crosswind_mps: f64,
        /// Turbulence (none if absent).
        pub turbulence: Option<TurbulenceConfig>,
        /// ILS steady-state errors drawn within the category's ICAO tolerances.
        pub ils_errors: Option<Category>,
        /// AGARD beam noise on both ILS signals.
        #[serde(default)]
        pub ils_noise: bool
    }
}

/// Runs an `ils-approach` study.
pub fn run(p: &Params, call: &Call) -> Result<StudyOutput, StudyError> {
    let Call { file, ctx, .. } = *call;
    let gains = load_gains(file, &p.gains, ctx)?;
    let seed = p.seed_in(ctx);
    let mut out = StudyOutput::default();
    let disturbances = Disturbances {
        crosswind_mps: p.crosswind_mps,
        turbulence: p.turbulence.as_ref().map(|c| (c, seed)),
        ils_errors: p.ils_errors.map(|c| (c, seed)),
        ils_noise: p.ils_noise.then_some(seed),
    };
    let flown = approach::fly(
        &p.approach,
        p.stop_height_m,
        gains.clone(),
        &disturbances,
        file,
    )?;
    let s = flown.scenario;
    if let (Some(cat), Some(e)) = (p.ils_errors, flown.ils_errors) {
        out.notes.push(format!(
            "ILS steady-state errors (Cat {cat:?}, seed {seed}): localizer alignment {:.2} m, localizer sensitivity {:+.1}%, glide-path angle {:+.1}% of theta, glideslope sensitivity {:+.1}%.",
            e.localizer_alignment_m,
            100.0 * e.localizer_sensitivity_error_fraction,
            100.0 * e.glideslope_angle_error_fraction,
            100.0 * e.glideslope_sensitivity_error_fraction
        ));
    }
    let rec = Record::new(flown.result);
    let (r, t) = (&rec.result, &rec.t);
    let ils = |x: &::autopilot::Sample| x.nav.ils.unwrap_or_default();
    let height = rec.map(|x| ils(x).geometry.runway_frame.hf_m);
    let gs = rec.map(|x| ils(x).glideslope.current_ua);
    let loc = rec.map(|x| ils(x).localizer.current_ua);
    let gs_time = rec.entered(SymmetricMode::GsCoupled);
    let loc_time = rec.entered(AsymmetricMode::LocCoupled);
    let (Some(gs_time), Some(loc_time)) = (gs_time, loc_time) else {
        return Err(StudyError::Failed(format!(
            "{file}: the approach did not couple (GS at {gs_time:?} s, LOC at {loc_time:?} s)"
        )));
    };
    let seg: Vec<usize> = (0..t.len())
        .filter(|&k| {
            t[k] > gs_time
                && t[k] > loc_time
                && height[k] <= p.segment_top_m
                && height[k] >= p.stop_height_m
        })
        .collect();
    if seg.is_empty() {
        return Err(StudyError::Failed(format!(
            "{file}: no coupled samples between {} and {} m height",
            p.segment_top_m, p.stop_height_m
        )));
    }
    // Three views of the deviation: the indicated current (with the beam noise), the
    // aircraft's deviation from the beam it flies (the same without the noise: where the
    // aircraft is, which the criteria use), and the deviation from the nominal error-free
    // beam (in uA of the nominal sensitivity).
    let (s_gs, s_loc) = s.nav.ils.map_or((1.0, 1.0), |i| {
        (
            i.glideslope_sensitivity_ua_per_rad(),
            i.localizer_sensitivity_ua_per_rad(),
        )
    });
    let beam = |k: usize| beam_deviation_ua(&r.samples[k]);
    let pick = |f: &dyn Fn(usize) -> f64| -> Vec<f64> { seg.iter().map(|&k| f(k)).collect() };
    let seg_gs = pick(&|k| beam(k).0);
    let seg_loc = pick(&|k| beam(k).1);
    let seg_gs_ind = pick(&|k| gs[k]);
    let seg_loc_ind = pick(&|k| loc[k]);
    let seg_gs_nom = pick(&|k| s_gs * ils(&r.samples[k]).geometry.glideslope_error_rad);
    let seg_loc_nom = pick(&|k| s_loc * ils(&r.samples[k]).geometry.localizer_angle_rad);
    let gs_max = abs_quantile(&seg_gs, 1.0);
    let loc_max = abs_quantile(&seg_loc, 1.0);
    let gs_p95 = abs_quantile(&seg_gs, 0.95);
    let loc_p95 = abs_quantile(&seg_loc, 0.95);
    out.metric("gs_indicated_max_ua", abs_quantile(&seg_gs_ind, 1.0));
    out.metric("gs_indicated_p95_ua", abs_quantile(&seg_gs_ind, 0.95));
    out.metric("loc_indicated_max_ua", abs_quantile(&seg_loc_ind, 1.0));
    out.metric("loc_indicated_p95_ua", abs_quantile(&seg_loc_ind, 0.95));
    out.metric("gs_nominal_beam_p95_ua", abs_quantile(&seg_gs_nom, 0.95));
    out.metric("loc_nominal_beam_p95_ua", abs_quantile(&seg_loc_nom, 0.95));
    // The true deviations from the nominal (error-free) beams, metres.
    let seg_vert: Vec<f64> = seg
        .iter()
        .map(|&k| ils(&r.samples[k]).geometry.glide_path_distance_m)
        .collect();
    let seg_lat: Vec<f64> = seg
        .iter()
        .map(|&k| ils(&r.samples[k]).geometry.runway_frame.yf_m)
        .collect();
    out.metric("gs_capture_time_s", gs_time);
    out.metric("loc_capture_time_s", loc_time);
    out.metric("gs_deviation_max_ua", gs_max);
    out.metric("loc_deviation_max_ua", loc_max);
    out.metric("gs_deviation_p95_ua", gs_p95);
    out.metric("loc_deviation_p95_ua", loc_p95);
    out.metric("glide_path_deviation_max_m", abs_quantile(&seg_vert, 1.0));
    out.metric("centreline_deviation_max_m", abs_quantile(&seg_lat, 1.0));
    out.metric("segment_duration_s", t[seg[seg.len() - 1]] - t[seg[0]]);
    out.metric("flight_time_s", r.end_time_s);
    out.metric(
        "bank_max_in_segment_deg",
        seg.iter()
            .map(|&k| deg(r.samples[k].state[idx::PHI]).abs())
            .fold(0.0, f64::max),
    );
    let (gs_val, loc_val, stat) = match p.statistic {
        Statistic::Max => (gs_max, loc_max, "largest"),
        Statistic::P95 => (gs_p95, loc_p95, "95th percentile"),
    };
    out.headline = Some(match p.statistic {
        Statistic::Max => "gs_deviation_max_ua".into(),
        Statistic::P95 => "gs_deviation_p95_ua".into(),
    });
    let mut criteria = Criteria::default();
    let (top, stop) = (p.segment_top_m, p.stop_height_m);
    let label = format!("{stat} |GS| from {top} m to {stop} m height [uA]");
    criteria.at_most(&mut out, "gs_deviation_ok", label, gs_val, p.gs_limit_ua);
    let label = format!("{stat} |LOC| over the same segment [uA]");
    criteria.at_most(&mut out, "loc_deviation_ok", label, loc_val, p.loc_limit_ua);
    let note = criteria.finish(&mut out, &gains.name)
        + "\n|GS| and |LOC| are the aircraft's deviations from the beams it flies (the receiver currents with the steady-state errors, without the beam noise, which is not where the aircraft is); the indicated currents with the noise are `*_indicated_*` in metrics.json, the deviations from the nominal error-free beams `*_nominal_beam_*`.";
    out.notes.insert(0, note);
    out.notes.push(transitions(&rec));
    let marks = rec.marks();
    let t_top = t[seg[0]];
    let mut seg_marks = marks.clone();
    seg_marks.push((t_top, format!("{} m", p.segment_top_m)));
    // Vertical and lateral profiles against the distance to the threshold.
    let dist_km = rec.map(|x| -ils(x).geometry.runway_frame.xf_m / 1000.0);
    let theta_gs = s
        .nav
        .ils
        .map_or(3f64.to_radians(), |i| i.glide_path_angle_rad());
    let (xgs, ygs) = s.nav.ils.map_or((300.0, -100.0), |i| {
        (
            i.runway().glideslope_distance_past_threshold_m,
            i.runway().glideslope_lateral_offset_m,
        )
    });
    let nominal: Vec<f64> = r
        .samples
        .iter()
        .map(|x| {
            let g = ils(x).geometry;
            let rgs = (g.runway_frame.xf_m - xgs).hypot(g.runway_frame.yf_m - ygs);
            rgs * theta_gs.tan()
        })
        .collect();
    let mut vert = Panel::new(
        "vertical profile",
        "distance to threshold [km]",
        "height above runway [m]",
    );
    vert.series
        .push(Series::line("aircraft", dist_km.clone(), height.clone()));
    vert.series.push(
        Series::line("nominal glide path", dist_km.clone(), nominal)
            .with_style(DASHED)
            .with_color(7),
    );
    let mut lat = Panel::new(
        "lateral track",
        "distance to threshold [km]",
        "right of centreline YF [m]",
    );
    lat.series.push(Series::line(
        "aircraft",
        dist_km.clone(),
        rec.map(|x| ils(x).geometry.runway_frame.yf_m),
    ));
    lat.series.push(
        Series::line("centreline", vec![dist_km[0], 0.0], vec![0.0, 0.0])
            .with_style(DASHED)
            .with_color(7),
    );
    let gsp = rec.beam_deviation(Beam::Glideslope, p.ils_noise, p.gs_limit_ua, &seg_marks);
    let locp = rec.beam_deviation(Beam::Localizer, p.ils_noise, p.loc_limit_ua, &seg_marks);
    let att = panel(
        "attitude",
        "[deg]",
        t,
        vec![
            ("θ", rec.col("theta_deg"), SOLID),
            ("φ", rec.col("phi_deg"), SOLID),
            (
                "ψ",
                rec.map(|x| deg(::autopilot::wrap_pi(x.state[idx::PSI]))),
                SOLID,
            ),
        ],
        &marks,
    );
    let spd = rec.panel(
        "airspeed, climb rate, manifold pressure",
        "V [m/s] / Ḣ [m/s] / p_z [inHg]",
        &[
            ("V", "airspeed_mps", SOLID),
            ("Ḣ", "climb_rate_mps", SOLID),
            ("p_z", "manifold_pressure_inhg", SOLID),
        ],
        &marks,
    );
    let title = format!(
        "ILS approach{} at {} m/s (gain set {})",
        if p.turbulence.is_some() || p.ils_noise || p.crosswind_mps != 0.0 {
            ", disturbed"
        } else {
            ", calm air"
        },
        p.approach.airspeed_mps,
        gains.name
    );
    let caption = format!(
        "LOC and GS armed in HH/ALH, coupled by FDC's criteria, tracked down to {} m; the criteria cover {} m to {} m height. Indicated currents (with the ILS errors and noise when present).",
        p.stop_height_m, p.segment_top_m, p.stop_height_m
    );
    out.plot(
        "approach",
        &caption,
        Figure::new(title, vec![vert, lat, gsp, locp, att, spd]),
        rec.table.clone(),
    );
    Ok(out)
}
