//! Trajectory plots: three stacked panels (position, velocity, acceleration against time), one
//! line per joint, via points marked, velocity and acceleration limits as dashed lines.
//!
//! Fill a [`TrajPlot`] (e.g. with [`TrajPlot::push_sample`] while sampling a trajectory) and call
//! [`render_traj`]. Charts are drawn with plotters for both SVG and PNG.

use std::ops::Range;

use plotters::backend::{BitMapBackend, DrawingBackend, SVGBackend};
use plotters::chart::ChartBuilder;
use plotters::coord::Shift;
use plotters::drawing::{DrawingArea, IntoDrawingArea};
use plotters::element::{Circle, DashedPathElement, PathElement, Text};
use plotters::series::LineSeries;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, IntoFont, ShapeStyle, TextStyle};

use super::canvas::text_size;
use super::glyphs::GoodText;
use super::{
    FONT_FAMILY, Format, RenderError, Rgba, check_size, encode_png, ensure_font, fmt_num, palette,
};

/// The samples of one joint.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct JointSeries {
    /// Legend name, e.g. `joint 1`.
    pub name: String,
    /// Positions, one per time sample.
    pub q: Vec<f64>,
    /// Velocities, one per time sample (empty: not plotted).
    pub qd: Vec<f64>,
    /// Accelerations, one per time sample (empty: not plotted).
    pub qdd: Vec<f64>,
}

/// Everything a trajectory plot shows.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajPlot {
    /// Title above the panels (empty: none).
    pub title: String,
    /// Sample times in s, non-decreasing.
    pub t: Vec<f64>,
    /// One series per joint.
    pub joints: Vec<JointSeries>,
    /// Times of the via points (marked on every panel; dots on the position curves).
    pub via_times: Vec<f64>,
    /// Velocity limits: one value shared by all joints, or one per joint (drawn at ±v).
    pub vmax: Option<Vec<f64>>,
    /// Acceleration limits: one value shared by all joints, or one per joint (drawn at ±a).
    pub amax: Option<Vec<f64>>,
    /// Position unit, e.g. `rad` (default) or `m`; velocity and acceleration units follow.
    pub unit: String,
}

impl Default for TrajPlot {
    fn default() -> Self {
        TrajPlot {
            title: String::new(),
            t: Vec::new(),
            joints: Vec::new(),
            via_times: Vec::new(),
            vmax: None,
            amax: None,
            unit: "rad".into(),
        }
    }
}

impl TrajPlot {
    /// An empty plot with unit `rad`.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends one time sample of every joint; joints are created on first use and named
    /// `joint 1`, `joint 2`, …. Missing velocities or accelerations may be passed as empty
    /// slices for every sample.
    pub fn push_sample(&mut self, t: f64, q: &[f64], qd: &[f64], qdd: &[f64]) {
        let n = q.len().max(qd.len()).max(qdd.len());
        while self.joints.len() < n {
            let i = self.joints.len();
            self.joints.push(JointSeries {
                name: format!("joint {}", i + 1),
                ..Default::default()
            });
        }
        for (i, j) in self.joints.iter_mut().enumerate() {
            if let Some(&v) = q.get(i) {
                j.q.push(v);
            }
            if let Some(&v) = qd.get(i) {
                j.qd.push(v);
            }
            if let Some(&v) = qdd.get(i) {
                j.qdd.push(v);
            }
        }
        self.t.push(t);
    }

    fn unit(&self) -> &str {
        if self.unit.is_empty() {
            "rad"
        } else {
            &self.unit
        }
    }

    pub(crate) fn validate(&self) -> Result<(), RenderError> {
        let n = self.t.len();
        let mut previous = f64::NEG_INFINITY;
        for (i, &t) in self.t.iter().enumerate() {
            if !t.is_finite() {
                return Err(RenderError::InvalidValue {
                    what: format!("trajectory time {i}"),
                    requirement: "finite",
                    value: t,
                });
            }
            if t < previous {
                return Err(RenderError::TimeNotIncreasing {
                    what: "trajectory",
                    index: i,
                    value: t,
                    previous,
                });
            }
            previous = t;
        }
        for j in &self.joints {
            for (field, v, optional) in [
                ("q", &j.q, false),
                ("qd", &j.qd, true),
                ("qdd", &j.qdd, true),
            ] {
                if v.len() != n && !(optional && v.is_empty()) {
                    return Err(RenderError::LengthMismatch {
                        what: format!("{} of `{}`", field, j.name),
                        expected: n,
                        found: v.len(),
                    });
                }
            }
        }
        for (name, lim) in [("velocity", &self.vmax), ("acceleration", &self.amax)] {
            let Some(lim) = lim else { continue };
            if lim.len() != 1 && lim.len() != self.joints.len() {
                return Err(RenderError::LengthMismatch {
                    what: format!("{name} limit list"),
                    expected: self.joints.len(),
                    found: lim.len(),
                });
            }
            for (i, &v) in lim.iter().enumerate() {
                if !v.is_finite() || v <= 0.0 {
                    return Err(RenderError::InvalidValue {
                        what: format!("{name} limit {i}"),
                        requirement: "finite and positive",
                        value: v,
                    });
                }
            }
        }
        Ok(())
    }
}

/// Where the plot areas ended up, in pixels: used by the HTML page to draw a time cursor.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TrajLayout {
    /// Time at the left edge of the plot areas.
    pub t0: f64,
    /// Time at the right edge.
    pub t1: f64,
    /// Each panel's plot area `[x0, y0, x1, y1]`.
    pub panels: Vec<[f64; 4]>,
}

/// Draws a trajectory plot.
///
/// # Arguments
/// - `plot`: what to draw;
/// - `format`: SVG or PNG;
/// - `size`: picture size in pixels ([`DEFAULT_TRAJ_SIZE`] is a good default).
///
/// # Returns
/// The file contents (UTF-8 SVG text or PNG bytes).
///
/// # Errors
/// [`RenderError`] for a size out of range, non-finite or decreasing times, series of the
/// wrong length, limits that are not positive, or a back-end failure. Non-finite samples are
/// skipped (the line is broken there).
pub fn render_traj(
    plot: &TrajPlot,
    format: Format,
    size: (u32, u32),
) -> Result<Vec<u8>, RenderError> {
    match format {
        Format::Svg => render_traj_svg(plot, size).map(|(s, _)| s.into_bytes()),
        Format::Png => {
            check_size(size)?;
            ensure_font()?;
            plot.validate()?;
            let mut buf = vec![0u8; size.0 as usize * size.1 as usize * 3];
            {
                let root =
                    GoodText::new(BitMapBackend::with_buffer(&mut buf, size)).into_drawing_area();
                draw_traj(&root, plot, size)?;
                root.present().map_err(RenderError::backend)?;
            }
            encode_png(&buf, size)
        }
    }
}

/// The SVG text and the layout of its panels.
pub(crate) fn render_traj_svg(
    plot: &TrajPlot,
    size: (u32, u32),
) -> Result<(String, TrajLayout), RenderError> {
    check_size(size)?;
    ensure_font()?;
    plot.validate()?;
    let mut out = String::new();
    let layout = {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        let layout = draw_traj(&root, plot, size)?;
        root.present().map_err(RenderError::backend)?;
        layout
    };
    Ok((out, layout))
}

/// Value range over finite values of `series` plus the ± limits, padded so it never has zero
/// height.
fn value_range<'a>(series: impl Iterator<Item = &'a f64>, limits: &[f64]) -> Range<f64> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for &v in series {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    for &l in limits {
        if l.is_finite() {
            lo = lo.min(-l);
            hi = hi.max(l);
        }
    }
    padded(lo, hi)
}

/// `lo..hi` with 6 % margins, or a small range around a constant, or `-1..1` if empty.
pub(crate) fn padded(lo: f64, hi: f64) -> Range<f64> {
    if !(lo.is_finite() && hi.is_finite()) {
        return -1.0..1.0;
    }
    let span = hi - lo;
    let scale = lo.abs().max(hi.abs());
    if span <= 1e-12 * scale.max(1e-300) || span <= f64::MIN_POSITIVE {
        let pad = if scale > 0.0 { scale * 0.1 } else { 1.0 };
        return (lo - pad)..(hi + pad);
    }
    let m = span * 0.06;
    let r = (lo - m)..(hi + m);
    if r.start.is_finite() && r.end.is_finite() {
        r
    } else {
        lo..hi
    }
}

/// Runs of consecutive finite samples as `(t, v)` points.
fn finite_runs(t: &[f64], v: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut cur = Vec::new();
    for (&t, &v) in t.iter().zip(v) {
        if t.is_finite() && v.is_finite() {
            cur.push((t, v));
        } else if !cur.is_empty() {
            runs.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        runs.push(cur);
    }
    runs
}

/// Linear interpolation of `v(t)` at `at` (None outside the samples or on non-finite data).
fn interpolate(t: &[f64], v: &[f64], at: f64) -> Option<f64> {
    let n = t.len().min(v.len());
    if n == 0 || !at.is_finite() {
        return None;
    }
    let i = t[..n].partition_point(|&x| x < at);
    let value = if i == 0 {
        if (t[0] - at).abs() <= 1e-12 * t[0].abs().max(1.0) {
            v[0]
        } else {
            return None;
        }
    } else if i >= n {
        if (t[n - 1] - at).abs() <= 1e-9 * t[n - 1].abs().max(1.0) {
            v[n - 1]
        } else {
            return None;
        }
    } else {
        let (t0, t1) = (t[i - 1], t[i]);
        let s = if t1 > t0 { (at - t0) / (t1 - t0) } else { 1.0 };
        v[i - 1] + s * (v[i] - v[i - 1])
    };
    value.is_finite().then_some(value)
}

fn style(c: Rgba, width: u32) -> ShapeStyle {
    ShapeStyle {
        color: c.plotters(),
        filled: false,
        stroke_width: width,
    }
}

/// The limit of joint `j` from a shared or per-joint list.
fn limit_of(lim: &Option<Vec<f64>>, j: usize) -> Option<f64> {
    let lim = lim.as_ref()?;
    if lim.len() == 1 {
        lim.first().copied()
    } else {
        lim.get(j).copied()
    }
}

fn draw_traj<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: &TrajPlot,
    (w, h): (u32, u32),
) -> Result<TrajLayout, RenderError> {
    let e = RenderError::backend;
    root.fill(&plotters::style::WHITE).map_err(e)?;
    let base = (h.min(w * 3 / 4) as f64 / 52.0).clamp(7.0, 15.0);
    let font = |s: f64| (FONT_FAMILY, s).into_font();
    let ink = palette::INK.plotters();

    // plotters panics when a title leaves a negative height: only title tall enough pictures.
    let area = if plot.title.is_empty() || (h as f64) < base * 1.35 * 8.0 {
        root.clone()
    } else {
        root.titled(&plot.title, font(base * 1.35).color(&ink))
            .map_err(e)?
    };

    // Legend strip on the right.
    let mut legend: Vec<(String, LegendMark)> = plot
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name.clone(), LegendMark::Line(palette::joint(i))))
        .collect();
    if !plot.via_times.is_empty() {
        legend.push(("via point".into(), LegendMark::Via));
    }
    if plot.vmax.is_some() || plot.amax.is_some() {
        legend.push(("limit".into(), LegendMark::Limit));
    }
    let label_w = legend
        .iter()
        .map(|(s, _)| text_size(s, base).0)
        .fold(0.0, f64::max);
    let legend_w = if legend.is_empty() {
        0.0
    } else {
        (label_w + 52.0).min(w as f64 * 0.3)
    };
    let (aw, _) = area.dim_in_pixel();
    let split = (aw as f64 - legend_w).max(aw as f64 * 0.5).round() as u32;
    let (charts, legend_area) = area.split_horizontally(split);

    let unit = plot.unit();
    let panels = charts.split_evenly((3, 1));
    let t_range = {
        let lo = plot
            .t
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(f64::INFINITY, f64::min);
        let hi = plot
            .t
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(f64::NEG_INFINITY, f64::max);
        if lo.is_finite() && hi > lo {
            lo..hi
        } else if lo.is_finite() {
            (lo - 0.5).max(if lo >= 0.0 { 0.0 } else { f64::NEG_INFINITY })..(lo + 0.5)
        } else {
            0.0..1.0
        }
    };
    let mut layout = TrajLayout {
        t0: t_range.start,
        t1: t_range.end,
        panels: Vec::new(),
    };
    type Pick = fn(&JointSeries) -> &Vec<f64>;
    let quantities: [(&str, String, Pick, &Option<Vec<f64>>); 3] = [
        ("position", unit.to_string(), |j| &j.q, &None),
        ("velocity", format!("{unit}/s"), |j| &j.qd, &plot.vmax),
        ("acceleration", format!("{unit}/s²"), |j| &j.qdd, &plot.amax),
    ];
    let grid = palette::MUTED.alpha(0.06).plotters();
    for (k, (panel, (name, qunit, pick, limits))) in panels.iter().zip(quantities).enumerate() {
        let lim_values: Vec<f64> = limits.clone().unwrap_or_default();
        let y_range = value_range(plot.joints.iter().flat_map(|j| pick(j).iter()), &lim_values);
        let last = k == 2;
        let mut chart = ChartBuilder::on(panel)
            .margin_top(base * 0.6)
            .margin_bottom(if last { base * 0.4 } else { 0.0 })
            .margin_left(base * 0.6)
            .margin_right(base * 1.5)
            .x_label_area_size(if last { base * 3.4 } else { base * 1.8 })
            .y_label_area_size(base * 5.2)
            .build_cartesian_2d(t_range.clone(), y_range.clone())
            .map_err(e)?;
        let label_font = font(base * 0.85).color(&palette::MUTED.plotters());
        let desc_font = font(base).color(&ink);
        let tick = tick_label;
        let (t_span, y_span) = (
            (t_range.end - t_range.start).abs(),
            (y_range.end - y_range.start).abs(),
        );
        let x_fmt = |v: &f64| tick(*v, t_span);
        let y_fmt = |v: &f64| tick(*v, y_span);
        let y_desc = format!("{name} [{qunit}]");
        let mut mesh = chart.configure_mesh();
        mesh.light_line_style(grid)
            .bold_line_style(palette::MUTED.alpha(0.25).plotters())
            .axis_style(palette::MUTED.plotters())
            .label_style(label_font)
            .axis_desc_style(desc_font)
            .x_labels(10)
            .y_labels(6)
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .y_desc(y_desc.as_str());
        if last {
            mesh.x_desc("time [s]");
        }
        mesh.draw().map_err(e)?;

        // Zero line for velocity and acceleration.
        if k > 0 && y_range.start < 0.0 && y_range.end > 0.0 {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(t_range.start, 0.0), (t_range.end, 0.0)],
                    style(palette::MUTED.alpha(0.5), 1),
                )))
                .map_err(e)?;
        }
        // Via points: dashed vertical lines.
        for &tv in &plot.via_times {
            if tv.is_finite() && tv >= t_range.start && tv <= t_range.end {
                chart
                    .draw_series(std::iter::once(DashedPathElement::new(
                        vec![(tv, y_range.start), (tv, y_range.end)],
                        3,
                        4,
                        style(palette::MUTED.alpha(0.7), 1),
                    )))
                    .map_err(e)?;
            }
        }
        // Limits: dashed horizontal lines at ±v.
        if let Some(lim) = limits {
            let shared = lim.len() == 1;
            for j in 0..if shared { 1 } else { plot.joints.len() } {
                let Some(v) = limit_of(limits, j) else {
                    continue;
                };
                let col = if shared {
                    palette::INK.alpha(0.75)
                } else {
                    palette::joint(j).alpha(0.8)
                };
                for s in [v, -v] {
                    chart
                        .draw_series(std::iter::once(DashedPathElement::new(
                            vec![(t_range.start, s), (t_range.end, s)],
                            8,
                            5,
                            style(col, 1),
                        )))
                        .map_err(e)?;
                }
            }
        }
        // Curves.
        for (j, series) in plot.joints.iter().enumerate() {
            let col = palette::joint(j);
            for run in finite_runs(&plot.t, pick(series)) {
                if run.len() == 1 {
                    chart
                        .draw_series(std::iter::once(Circle::new(
                            run[0],
                            2,
                            col.plotters().filled(),
                        )))
                        .map_err(e)?;
                } else {
                    chart
                        .draw_series(LineSeries::new(run, style(col, 2)))
                        .map_err(e)?;
                }
            }
            if k == 0 {
                for &tv in &plot.via_times {
                    if let Some(v) = interpolate(&plot.t, &series.q, tv) {
                        chart
                            .draw_series(std::iter::once(Circle::new(
                                (tv, v),
                                4,
                                ShapeStyle {
                                    color: palette::BACKGROUND.plotters(),
                                    filled: true,
                                    stroke_width: 1,
                                },
                            )))
                            .map_err(e)?;
                        chart
                            .draw_series(std::iter::once(Circle::new((tv, v), 4, style(col, 2))))
                            .map_err(e)?;
                    }
                }
            }
        }
        let (x0, y0) = chart.backend_coord(&(t_range.start, y_range.end));
        let (x1, y1) = chart.backend_coord(&(t_range.end, y_range.start));
        layout
            .panels
            .push([x0 as f64, y0 as f64, x1 as f64, y1 as f64]);
    }

    // Legend.
    let top = layout.panels.first().map(|p| p[1]).unwrap_or(0.0);
    let (lx, ly) = legend_area.get_base_pixel();
    let row = base * 1.6;
    // as many rows as the strip holds: the joints beyond them are counted in one row
    let (_, strip_h) = legend_area.dim_in_pixel();
    let fit = ((f64::from(strip_h) - (top - ly as f64) - base) / row)
        .floor()
        .max(1.0) as usize;
    let joints = plot.joints.len();
    if legend.len() > fit && joints > 1 {
        let extras = legend.split_off(joints);
        let keep = fit.saturating_sub(extras.len() + 1).clamp(1, joints - 1);
        legend.truncate(keep);
        legend.push((format!("+{} more", joints - keep), LegendMark::Text));
        legend.extend(extras);
    }
    for (i, (label, mark)) in legend.iter().enumerate() {
        let y = (top - ly as f64 + base * 0.5 + i as f64 * row).round() as i32;
        let x = 8;
        match mark {
            LegendMark::Line(c) => legend_area
                .draw(&PathElement::new(vec![(x, y), (x + 26, y)], style(*c, 3)))
                .map_err(e)?,
            LegendMark::Via => {
                legend_area
                    .draw(&Circle::new((x + 13, y), 4, style(palette::INK, 2)))
                    .map_err(e)?;
            }
            LegendMark::Limit => legend_area
                .draw(&DashedPathElement::new(
                    vec![(x, y), (x + 26, y)],
                    6,
                    4,
                    style(palette::INK, 1),
                ))
                .map_err(e)?,
            LegendMark::Text => {}
        }
        let ts = TextStyle::from(font(base))
            .color(&ink)
            .pos(Pos::new(HPos::Left, VPos::Center));
        legend_area
            .draw(&Text::new(label.clone(), (x + 34, y), ts))
            .map_err(e)?;
    }
    let _ = lx;
    Ok(layout)
}

enum LegendMark {
    Line(Rgba),
    Via,
    Limit,
    /// A row of text alone.
    Text,
}

/// An axis tick's label on an axis spanning `span`: a tick computed as a sum of steps can
/// miss zero by rounding (`-5.55e-17`), which is labelled `0`.
fn tick_label(v: f64, span: f64) -> String {
    fmt_num(if v.abs() <= 1e-9 * span { 0.0 } else { v })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::render::DEFAULT_TRAJ_SIZE;

    /// Two joints on a quintic-like rest-to-rest motion with one via point, limits given.
    pub(crate) fn example() -> TrajPlot {
        let mut p = TrajPlot::new();
        p.title = "example trajectory".into();
        let n = 121;
        let total = 3.0;
        for i in 0..n {
            let t = total * i as f64 / (n - 1) as f64;
            let s = t / total;
            let pos = 10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5);
            let vel = (30.0 * s.powi(2) - 60.0 * s.powi(3) + 30.0 * s.powi(4)) / total;
            let acc = (60.0 * s - 180.0 * s.powi(2) + 120.0 * s.powi(3)) / (total * total);
            p.push_sample(
                t,
                &[1.5 * pos, -0.5 + 2.0 * pos],
                &[1.5 * vel, 2.0 * vel],
                &[1.5 * acc, 2.0 * acc],
            );
        }
        p.via_times = vec![0.0, 1.5, 3.0];
        p.vmax = Some(vec![1.0, 1.2]);
        p.amax = Some(vec![2.0]);
        p
    }

    fn svg(p: &TrajPlot) -> String {
        String::from_utf8(render_traj(p, Format::Svg, DEFAULT_TRAJ_SIZE).unwrap()).unwrap()
    }

    #[test]
    fn svg_has_three_panels_legend_and_units() {
        let s = svg(&example());
        crate::render::scene::tests::assert_well_formed(&s);
        for label in [
            "position [rad]",
            "velocity [rad/s]",
            "acceleration [rad/s²]",
            "time [s]",
            "joint 1",
            "joint 2",
            "via point",
            "limit",
            "example trajectory",
        ] {
            assert!(s.contains(label), "missing {label}");
        }
        // Curves: 2 joints x 3 panels drawn as polylines in the joint colours.
        for j in 0..2 {
            let col = palette::joint(j).css().to_uppercase();
            let needle = format!("stroke=\"{col}\"");
            assert!(
                s.matches(&needle).count() >= 3,
                "joint {j} colour {col} drawn fewer than 3 times"
            );
        }
    }

    #[test]
    fn unit_is_used_in_labels() {
        let mut p = example();
        p.unit = "m".into();
        let s = svg(&p);
        assert!(s.contains("position [m]") && s.contains("velocity [m/s]"));
    }

    #[test]
    fn layout_has_three_increasing_panels() {
        let (_, layout) = render_traj_svg(&example(), DEFAULT_TRAJ_SIZE).unwrap();
        assert_eq!(layout.panels.len(), 3);
        assert_eq!((layout.t0, layout.t1), (0.0, 3.0));
        for w in layout.panels.windows(2) {
            assert!(w[0][3] < w[1][1], "panels overlap: {:?}", layout.panels);
        }
        for p in &layout.panels {
            assert!(p[0] < p[2] && p[1] < p[3]);
        }
    }

    #[test]
    fn png_decodes_at_requested_size() {
        let png = render_traj(&example(), Format::Png, (500, 400)).unwrap();
        let img = image::load_from_memory(&png).unwrap();
        assert_eq!((img.width(), img.height()), (500, 400));
    }

    #[test]
    fn degenerate_inputs_do_not_panic() {
        let mut single = TrajPlot::new();
        single.push_sample(0.0, &[1.0], &[0.0], &[0.0]);
        let mut constant = TrajPlot::new();
        for i in 0..5 {
            constant.push_sample(i as f64, &[0.0, 2.0], &[], &[]);
        }
        constant.via_times = vec![f64::NAN, 2.0, 99.0];
        let mut nan = example();
        nan.joints[0].q[10] = f64::NAN;
        nan.joints[1].qd[3] = f64::INFINITY;
        let empty = TrajPlot::new();
        let mut no_joints = TrajPlot::new();
        no_joints.t = vec![0.0, 1.0];
        let mut huge = TrajPlot::new();
        huge.push_sample(0.0, &[1e300], &[-1e300], &[1e-300]);
        huge.push_sample(1e-9, &[-1e300], &[1e300], &[0.0]);
        for p in [single, constant, nan, empty, no_joints, huge] {
            for f in [Format::Svg, Format::Png] {
                for size in [(16, 16), (900, 700), (3000, 120)] {
                    render_traj(&p, f, size).unwrap_or_else(|e| panic!("{e}: {p:?}"));
                }
            }
        }
    }

    #[test]
    fn small_and_odd_sizes_do_not_panic() {
        let p = example();
        for w in [16, 23, 40, 61, 97, 150, 230] {
            for h in [16, 29, 44, 70, 120, 200, 333] {
                render_traj(&p, Format::Png, (w, h)).unwrap();
                render_traj(&p, Format::Svg, (w, h)).unwrap();
            }
        }
    }

    #[test]
    fn many_joints_fit_the_legend() {
        let mut p = TrajPlot::new();
        for i in 0..11 {
            let t = i as f64 * 0.1;
            p.push_sample(t, &[t; 40], &[1.0; 40], &[0.0; 40]);
        }
        let s = svg(&p);
        assert!(s.contains("\njoint 1\n"));
        assert!(s.contains(" more\n"), "the rest counted");
        assert!(!s.contains("\njoint 40\n"), "40 rows do not fit 700 px");
        // every legend text inside the picture
        for y in s.split("<text").skip(1).filter_map(|t| {
            let a = t.find(" y=\"")? + 4;
            t[a..].split('"').next()?.parse::<f64>().ok()
        }) {
            assert!(y <= f64::from(DEFAULT_TRAJ_SIZE.1), "text at y = {y}");
        }
    }

    #[test]
    fn ticks_near_zero_are_zero() {
        assert_eq!(tick_label(-5.551115123125783e-17, 2.0), "0");
        assert_eq!(tick_label(0.25, 2.0), "0.25");
        assert_eq!(tick_label(1e-12, 1e-6), "1.00e-12");
    }

    #[test]
    fn bad_inputs_are_errors() {
        let mut p = example();
        p.t[5] = -1.0;
        assert!(matches!(
            render_traj(&p, Format::Svg, (900, 700)),
            Err(RenderError::TimeNotIncreasing { index: 5, .. })
        ));
        let mut p = example();
        p.joints[1].qd.pop();
        let err = render_traj(&p, Format::Png, (900, 700)).unwrap_err();
        assert_eq!(
            err.to_string(),
            "qd of `joint 2` has 120 entries, expected 121"
        );
        let mut p = example();
        p.vmax = Some(vec![1.0, 2.0, 3.0]);
        assert!(render_traj(&p, Format::Svg, (900, 700)).is_err());
        let mut p = example();
        p.amax = Some(vec![0.0]);
        assert!(render_traj(&p, Format::Svg, (900, 700)).is_err());
        assert!(render_traj(&example(), Format::Svg, (9000, 700)).is_err());
    }

    #[test]
    fn ranges_are_padded() {
        assert_eq!(padded(0.0, 0.0), -1.0..1.0);
        let r = padded(5.0, 5.0);
        assert!(r.start < 5.0 && r.end > 5.0);
        assert_eq!(padded(f64::INFINITY, f64::NEG_INFINITY), -1.0..1.0);
        let r = value_range([1.0, 2.0].iter(), &[3.0]);
        assert!(r.start < -3.0 && r.end > 3.0);
    }

    #[test]
    fn via_interpolation() {
        let t = [0.0, 1.0, 2.0];
        let v = [0.0, 10.0, 30.0];
        assert_eq!(interpolate(&t, &v, 0.5), Some(5.0));
        assert_eq!(interpolate(&t, &v, 2.0), Some(30.0));
        assert_eq!(interpolate(&t, &v, 0.0), Some(0.0));
        assert_eq!(interpolate(&t, &v, 3.0), None);
        assert_eq!(interpolate(&[], &[], 0.0), None);
    }
}
