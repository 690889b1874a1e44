//! The configuration-space panel of a 2-joint arm: the obstacle region sampled on a grid of
//! joint angles, plus roadmap and paths in joint angles.

use super::RenderError;
use super::canvas::{Anchor, Canvas, Clipped, Label, Style};
use super::geom::{Rect, View};
use super::palette;
use super::scene::{Metrics, Overlay, RoadmapDrawing, check_rect};
use super::{fmt_num, nice_floor};

/// The largest grid side [`CSpaceDrawing::sample`] accepts (larger requests are clamped).
pub const MAX_CELLS: usize = 1024;

/// A configuration-space picture of a 2-joint robot, in joint angles.
#[derive(Debug, Clone, PartialEq)]
pub struct CSpaceDrawing {
    /// Joint ranges `[[q0 min, q1 min], [q0 max, q1 max]]`.
    pub bounds: [[f64; 2]; 2],
    /// Grid cells along q0 and q1.
    pub cells: [usize; 2],
    /// Whether each cell's centre is in collision, row by row: index `j * cells[0] + i` for
    /// cell `i` along q0 and `j` along q1.
    pub blocked: Vec<bool>,
    /// The roadmap in joint angles.
    pub roadmap: Option<RoadmapDrawing>,
    /// Raw path in joint angles.
    pub raw_path: Vec<[f64; 2]>,
    /// Smoothed path in joint angles.
    pub smooth_path: Vec<[f64; 2]>,
    /// Start configuration.
    pub start: Option<[f64; 2]>,
    /// Goal configuration.
    pub goal: Option<[f64; 2]>,
    /// Axis names (default `q1`, `q2`: joints numbered from 1, as in every message).
    pub axis_names: [String; 2],
    /// Angle unit for the axis labels (default `rad`).
    pub unit: String,
}

impl CSpaceDrawing {
    /// An empty panel over the given joint ranges (no grid yet).
    pub fn new(bounds: [[f64; 2]; 2]) -> Self {
        CSpaceDrawing {
            bounds,
            cells: [0, 0],
            blocked: Vec::new(),
            roadmap: None,
            raw_path: Vec::new(),
            smooth_path: Vec::new(),
            start: None,
            goal: None,
            axis_names: ["q1".into(), "q2".into()],
            unit: "rad".into(),
        }
    }

    /// A panel whose obstacle region is sampled at the centre of each cell of a
    /// `cells[0] x cells[1]` grid with `collides(q0, q1)` (each side clamped to
    /// [`MAX_CELLS`]).
    ///
    /// # Complexity
    /// `cells[0] * cells[1]` calls of `collides`.
    pub fn sample(
        bounds: [[f64; 2]; 2],
        cells: [usize; 2],
        collides: impl Fn(f64, f64) -> bool,
    ) -> Self {
        let cells = cells.map(|c| c.min(MAX_CELLS));
        let mut d = CSpaceDrawing::new(bounds);
        d.cells = cells;
        d.blocked = Vec::with_capacity(cells[0] * cells[1]);
        for j in 0..cells[1] {
            for i in 0..cells[0] {
                let [q0, q1] = d.cell_center(i, j);
                d.blocked.push(collides(q0, q1));
            }
        }
        d
    }

    /// The centre of cell `(i, j)` in joint angles.
    pub fn cell_center(&self, i: usize, j: usize) -> [f64; 2] {
        let [min, max] = self.bounds;
        let step = |k: usize| {
            if self.cells[k] == 0 {
                0.0
            } else {
                (max[k] - min[k]) / self.cells[k] as f64
            }
        };
        [
            min[0] + (i as f64 + 0.5) * step(0),
            min[1] + (j as f64 + 0.5) * step(1),
        ]
    }

    pub(crate) fn validate(&self) -> Result<(), RenderError> {
        check_rect("configuration-space bounds", self.bounds)?;
        let expected = self.cells[0].saturating_mul(self.cells[1]);
        if self.blocked.len() != expected {
            return Err(RenderError::LengthMismatch {
                what: "configuration-space grid".into(),
                expected,
                found: self.blocked.len(),
            });
        }
        if let Some(r) = &self.roadmap {
            r.validate(
                "configuration-space roadmap",
                "configuration-space roadmap unchecked",
            )?;
        }
        Ok(())
    }
}

/// Draws the panel into `panel`.
pub(crate) fn draw_cspace(
    c: &mut dyn Canvas,
    d: &CSpaceDrawing,
    panel: Rect,
    m: &Metrics,
) -> Result<(), RenderError> {
    c.begin_group("cspace", &[]);
    c.text(
        [(panel.x0 + panel.x1) / 2.0, panel.y0 + m.text * 0.6],
        "configuration space",
        &Label::new(m.text, palette::INK, Anchor::Middle),
    )?;
    let area = Rect::new(
        panel.x0 + m.text * 4.2,
        panel.y0 + m.text * 1.6,
        panel.x1 - m.text * 0.5,
        panel.y1 - m.text * 3.2,
    );
    let [min, max] = d.bounds;
    let view = View::fit(min, max, area);
    let frame = view.frame;
    c.rect(
        frame,
        &Style::fill(palette::FREE)
            .with_stroke(palette::INK, 1.5)
            .class("bounds"),
    )?;

    // Obstacle region: merge blocked cells into horizontal runs.
    let [nx, ny] = d.cells;
    c.begin_group("cspace-obstacles", &[]);
    // Opaque, so the half-pixel overlaps between rows do not show as stripes.
    let fill = Style::fill(palette::OBSTACLE).class("cspace-obstacle");
    if nx > 0 && ny > 0 {
        let dx = (max[0] - min[0]) / nx as f64;
        let dy = (max[1] - min[1]) / ny as f64;
        for j in 0..ny {
            let mut i = 0;
            while i < nx {
                if !d.blocked[j * nx + i] {
                    i += 1;
                    continue;
                }
                let start = i;
                while i < nx && d.blocked[j * nx + i] {
                    i += 1;
                }
                let a = view.to_px([min[0] + start as f64 * dx, min[1] + (j + 1) as f64 * dy]);
                let b = view.to_px([min[0] + i as f64 * dx, min[1] + j as f64 * dy]);
                // Half a pixel of overlap avoids hairline gaps between rows.
                c.rect(Rect::new(a[0], a[1] - 0.25, b[0], b[1] + 0.25), &fill)?;
            }
        }
    }
    c.end_group();

    // Ticks and axis labels.
    let tick_st = Style::stroke(palette::INK, 1.0);
    let small = Label::new(m.small, palette::MUTED, Anchor::Middle);
    for axis in 0..2 {
        let (lo, hi) = (min[axis], max[axis]);
        let step = nice_floor((hi - lo) / 4.0);
        if !(step > 0.0 && step.is_finite()) {
            continue;
        }
        let mut v = (lo / step).ceil() * step;
        let mut count = 0;
        while v <= hi + step * 1e-9 && count < 20 {
            let p = if axis == 0 {
                view.to_px([v, min[1]])
            } else {
                view.to_px([min[0], v])
            };
            let label = fmt_num(if v.abs() < step * 1e-9 { 0.0 } else { v });
            if axis == 0 {
                c.polyline(&[p, [p[0], p[1] + 4.0]], &tick_st)?;
                c.text([p[0], p[1] + 4.0 + m.small * 0.8], &label, &small)?;
            } else {
                c.polyline(&[p, [p[0] - 4.0, p[1]]], &tick_st)?;
                let l = Label::new(m.small, palette::MUTED, Anchor::End);
                c.text([p[0] - 6.0, p[1]], &label, &l)?;
            }
            v += step;
            count += 1;
        }
    }
    let unit = if d.unit.is_empty() {
        String::new()
    } else {
        format!(" [{}]", d.unit)
    };
    c.text(
        [
            (frame.x0 + frame.x1) / 2.0,
            frame.y1 + 4.0 + m.small * 1.6 + m.text * 0.7,
        ],
        &format!("{}{unit}", d.axis_names[0]),
        &Label::new(m.text, palette::INK, Anchor::Middle),
    )?;
    let mut l = Label::new(m.text, palette::INK, Anchor::Middle);
    l.vertical = true;
    c.text(
        [frame.x0 - m.text * 3.4, (frame.y0 + frame.y1) / 2.0],
        &format!("{}{unit}", d.axis_names[1]),
        &l,
    )?;

    let mut k = Clipped {
        canvas: c,
        clip: frame,
    };
    let overlay = Overlay {
        roadmap: d.roadmap.as_ref(),
        raw: &d.raw_path,
        smooth: &d.smooth_path,
        start: d.start,
        goal: d.goal,
    };
    overlay.draw_paths(&mut k, &view)?;
    overlay.draw_markers(&mut k, &view)?;
    c.end_group();
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    use std::f64::consts::PI;

    use super::*;
    use crate::render::Format;
    use crate::render::scene::tests::{arm_example, assert_well_formed};
    use crate::render::scene::{SceneDrawing, render_scene};

    /// The arm example with a C-space panel whose obstacle region is a disc in joint space.
    pub(crate) fn example() -> SceneDrawing {
        let mut d = arm_example();
        let mut cs = CSpaceDrawing::sample([[-PI, -PI], [PI, PI]], [90, 90], |a, b| {
            (a - 1.8).hypot(b + 1.0) < 0.9 || (a + 2.0).hypot(b - 2.0) < 0.7
        });
        let poses: Vec<[f64; 2]> = (0..=20)
            .map(|i| {
                let s = i as f64 / 20.0;
                [-0.3 + 2.2 * s, 0.4 + 0.8 * s]
            })
            .collect();
        cs.roadmap = Some(RoadmapDrawing::from_edges(
            vec![
                [-0.3, 0.4],
                [0.8, 0.6],
                [1.9, 1.2],
                [-2.5, -2.5],
                [-2.0, -2.8],
            ],
            vec![(0, 1), (1, 2), (3, 4)],
        ));
        cs.start = Some(poses[0]);
        cs.goal = Some(poses[20]);
        cs.raw_path = vec![[-0.3, 0.4], [0.8, 0.6], [1.9, 1.2]];
        cs.smooth_path = poses;
        d.cspace = Some(cs);
        d
    }

    #[test]
    fn grid_is_sampled_at_cell_centres() {
        let cs = CSpaceDrawing::sample([[0.0, 0.0], [4.0, 2.0]], [4, 2], |a, b| a > 2.0 && b < 1.0);
        assert_eq!(cs.cell_center(0, 0), [0.5, 0.5]);
        assert_eq!(
            cs.blocked,
            vec![false, false, true, true, false, false, false, false]
        );
        let huge = CSpaceDrawing::sample([[0.0, 0.0], [1.0, 1.0]], [usize::MAX, 0], |_, _| true);
        assert_eq!(huge.cells, [MAX_CELLS, 0]);
        assert!(huge.blocked.is_empty());
    }

    #[test]
    fn second_panel_is_drawn() {
        let d = example();
        assert_eq!(
            d.default_size(),
            crate::render::DEFAULT_SCENE_WITH_CSPACE_SIZE
        );
        let s =
            String::from_utf8(render_scene(&d, Format::Svg, d.default_size()).unwrap()).unwrap();
        assert_well_formed(&s);
        assert!(s.contains("<g class=\"cspace\">"));
        assert!(s.matches("class=\"cspace-obstacle\"").count() > 10);
        assert_eq!(s.matches("class=\"start\"").count(), 2);
        assert_eq!(s.matches("class=\"goal\"").count(), 2);
        assert!(s.contains(">q1 [rad]</text>") && s.contains(">q2 [rad]</text>"));
        assert_eq!(s.matches("class=\"roadmap\"").count(), 1);
        let png = render_scene(&d, Format::Png, (700, 380)).unwrap();
        let img = image::load_from_memory(&png).unwrap();
        assert_eq!((img.width(), img.height()), (700, 380));
    }

    #[test]
    fn wrong_grid_length_is_an_error() {
        let mut d = example();
        d.cspace.as_mut().unwrap().blocked.pop();
        let err = render_scene(&d, Format::Svg, (800, 800)).unwrap_err();
        assert_eq!(
            err.to_string(),
            "configuration-space grid has 8099 entries, expected 8100"
        );
    }
}
