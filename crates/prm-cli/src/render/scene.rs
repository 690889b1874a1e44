//! Scene pictures: obstacles, bounds, start and goal, the roadmap coloured by connected
//! component, raw and smoothed paths, a planar arm, an optional configuration-space panel, a
//! legend and a scale bar.
//!
//! Fill a [`SceneDrawing`] (start from [`SceneDrawing::new`]) and call [`render_scene`]. SVG is
//! written by a small hand-made writer whose elements carry classes (`bounds`, `obstacle`,
//! `roadmap`, `unchecked-edges`, `component`, `edges`, `nodes`, `raw-path`, `smooth-path`,
//! `start`, `goal`, `arm`, `arm-pose`, `link`, `joint`, `arm-base`, `legend`, `scale-bar`,
//! `title`, `projection-note`, `cspace`, `cspace-obstacle`); PNG is rasterised by plotters from the same drawing commands.

use std::collections::BTreeMap;

use serde::Serialize;

use super::canvas::{Anchor, BitmapCanvas, Canvas, Clipped, Label, Style, SvgCanvas, text_size};
use super::cspace::CSpaceDrawing;
use super::geom::{self, P, Rect, View};
use super::{
    DEFAULT_SCENE_SIZE, DEFAULT_SCENE_WITH_CSPACE_SIZE, Format, RenderError, Rgba, check_size,
    encode_png, ensure_font, fmt_num, nice_floor, palette,
};

/// An obstacle outline in the drawing plane.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Shape {
    /// An axis-aligned box from its lower to its upper corner.
    Box {
        /// Lower corner.
        min: [f64; 2],
        /// Upper corner.
        max: [f64; 2],
    },
    /// A disc.
    Circle {
        /// Centre.
        center: [f64; 2],
        /// Radius.
        radius: f64,
    },
    /// A convex (or any simple) polygon, vertices in order.
    Polygon {
        /// Vertices.
        points: Vec<[f64; 2]>,
    },
}

impl Shape {
    /// A box from its lower and upper corner (corners may come in any order).
    pub fn rect(a: [f64; 2], b: [f64; 2]) -> Shape {
        Shape::Box {
            min: [a[0].min(b[0]), a[1].min(b[1])],
            max: [a[0].max(b[0]), a[1].max(b[1])],
        }
    }

    /// A disc.
    pub fn circle(center: [f64; 2], radius: f64) -> Shape {
        Shape::Circle { center, radius }
    }

    /// A polygon.
    pub fn polygon(points: Vec<[f64; 2]>) -> Shape {
        Shape::Polygon { points }
    }
}

/// A roadmap in the drawing plane: node positions, edges as node index pairs and a component
/// label per node.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct RoadmapDrawing {
    /// Node positions.
    pub nodes: Vec<[f64; 2]>,
    /// Edges as pairs of indices into `nodes`: the roadmap's edges, drawn in the colour of
    /// their component.
    pub edges: Vec<(usize, usize)>,
    /// Edges not checked for collision yet (a lazy roadmap's), as pairs of indices into
    /// `nodes`: drawn light and dashed under the roadmap, with their own legend entry, never as
    /// its edges (they may cross obstacles).
    pub unchecked: Vec<(usize, usize)>,
    /// Connected-component label of each node (any numbers; only equality matters). Empty
    /// means "one component".
    pub component: Vec<usize>,
    /// The node count of each component of the whole roadmap, by label (the labels then index
    /// this list), for a drawing of part of a roadmap whose components are known: these sizes
    /// order the colours, and the legend counts every component, drawn or not. Empty: the
    /// components are those of the drawn nodes.
    pub component_sizes: Vec<usize>,
}

impl RoadmapDrawing {
    /// A roadmap whose components are computed from its edges (union-find); out-of-range
    /// edges are ignored here and reported by [`render_scene`]. (The roadmaps `prm` draws
    /// carry the components of the whole roadmap instead, see `draw.rs`.)
    #[cfg(test)]
    pub fn from_edges(nodes: Vec<[f64; 2]>, edges: Vec<(usize, usize)>) -> Self {
        let component = components_of(nodes.len(), &edges);
        RoadmapDrawing {
            nodes,
            edges,
            component,
            ..Default::default()
        }
    }

    /// Checks edge indices, the component list length and, with component sizes, the labels.
    pub(crate) fn validate(
        &self,
        what: &'static str,
        unchecked_what: &'static str,
    ) -> Result<(), RenderError> {
        let n = self.nodes.len();
        if !self.component.is_empty() && self.component.len() != n {
            return Err(RenderError::LengthMismatch {
                what: format!("{what} component list"),
                expected: n,
                found: self.component.len(),
            });
        }
        if !self.component_sizes.is_empty() {
            // (labels index the sizes; no labels means label 0 for every node)
            let bad = (0..n)
                .map(|i| (i, self.label(i)))
                .find(|&(_, l)| l >= self.component_sizes.len());
            if let Some((i, label)) = bad {
                return Err(RenderError::InvalidValue {
                    what: format!("{what} component label of node {i}"),
                    requirement: "less than the number of component sizes",
                    value: label as f64,
                });
            }
        }
        for (list, what) in [(&self.edges, what), (&self.unchecked, unchecked_what)] {
            for (i, &(a, b)) in list.iter().enumerate() {
                for node in [a, b] {
                    if node >= n {
                        return Err(RenderError::EdgeOutOfRange {
                            what,
                            edge: i,
                            node,
                            nodes: n,
                        });
                    }
                }
            }
        }
        Ok(())
    }

    /// The component label of node `i` (0 when no labels were given).
    fn label(&self, i: usize) -> usize {
        self.component.get(i).copied().unwrap_or(0)
    }

    /// Components ordered by decreasing size (ties: smaller label first):
    /// `(label, node count)`; index in the list is the colour rank. With
    /// [`component_sizes`](Self::component_sizes), every component of the whole roadmap with
    /// its size there; otherwise the components of the drawn nodes.
    pub fn ranked_components(&self) -> Vec<(usize, usize)> {
        let mut ranked: Vec<(usize, usize)> = if self.component_sizes.is_empty() {
            let mut counts: BTreeMap<usize, usize> = BTreeMap::new();
            for i in 0..self.nodes.len() {
                *counts.entry(self.label(i)).or_default() += 1;
            }
            counts.into_iter().collect()
        } else {
            self.component_sizes
                .iter()
                .copied()
                .enumerate()
                .filter(|&(_, size)| size > 0)
                .collect()
        };
        ranked.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
        ranked
    }
}

/// Connected components of a graph with `n` nodes: the smallest node index of each node's
/// component. Out-of-range edges are ignored.
#[cfg(test)]
pub fn components_of(n: usize, edges: &[(usize, usize)]) -> Vec<usize> {
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(parent: &mut [usize], mut x: usize) -> usize {
        while parent[x] != x {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        x
    }
    for &(a, b) in edges {
        if a < n && b < n {
            let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
            if ra != rb {
                let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
                parent[hi] = lo;
            }
        }
    }
    (0..n).map(|i| find(&mut parent, i)).collect()
}

/// A planar serial arm: revolute joints, the first at `base`; the absolute angle of link `i` is
/// the sum of joint angles `0..=i`.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ArmDrawing {
    /// Position of the first joint.
    pub base: [f64; 2],
    /// Link lengths, one per joint.
    pub link_lengths: Vec<f64>,
    /// Link half-thickness (links are capsules of this radius); 0 draws thin lines.
    pub link_radius: f64,
    /// Poses to draw (joint angles in rad, one per link): the first is drawn as the start,
    /// the last as the goal, those between faintly.
    pub poses: Vec<Vec<f64>>,
}

impl ArmDrawing {
    /// Joint positions of `pose`: the base, then the end of every link (forward kinematics).
    /// Missing angles count as zero.
    pub fn joint_positions(&self, pose: &[f64]) -> Vec<[f64; 2]> {
        let mut out = Vec::with_capacity(self.link_lengths.len() + 1);
        let mut p = self.base;
        let mut angle = 0.0;
        out.push(p);
        for (i, &l) in self.link_lengths.iter().enumerate() {
            angle += pose.get(i).copied().unwrap_or(0.0);
            p = [p[0] + l * angle.cos(), p[1] + l * angle.sin()];
            out.push(p);
        }
        out
    }

    /// Up to `count` poses spread evenly (by index) along `path`, always including its first
    /// and last entries: handy to fill [`ArmDrawing::poses`] from a dense path.
    pub fn sample_poses(path: &[Vec<f64>], count: usize) -> Vec<Vec<f64>> {
        if path.len() <= count.max(2) {
            return path.to_vec();
        }
        let count = count.max(2);
        (0..count)
            .map(|k| {
                let i = (k as f64 * (path.len() - 1) as f64 / (count - 1) as f64).round() as usize;
                path[i.min(path.len() - 1)].clone()
            })
            .collect()
    }
}

/// The three axis pairs onto which a 3-D point scene can be projected.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Projection {
    /// Top view: x right, y up (z dropped).
    XY,
    /// Front view: x right, z up (y dropped).
    XZ,
    /// Side view: y right, z up (x dropped).
    YZ,
}

impl Projection {
    /// Indices of the two kept axes.
    pub fn axes(self) -> [usize; 2] {
        match self {
            Projection::XY => [0, 1],
            Projection::XZ => [0, 2],
            Projection::YZ => [1, 2],
        }
    }

    /// Names of the two kept axes.
    pub fn axis_names(self) -> [&'static str; 2] {
        match self {
            Projection::XY => ["x", "y"],
            Projection::XZ => ["x", "z"],
            Projection::YZ => ["y", "z"],
        }
    }

    /// The note written in the picture, e.g. "3-D scene projected onto the x-y plane (top
    /// view, z dropped)".
    pub fn note(self) -> String {
        let (view, dropped) = match self {
            Projection::XY => ("top view", "z"),
            Projection::XZ => ("front view", "y"),
            Projection::YZ => ("side view", "x"),
        };
        let [a, b] = self.axis_names();
        format!("3-D scene projected onto the {a}-{b} plane ({view}, {dropped} dropped)")
    }

    /// Projects a point.
    pub fn point(self, p: [f64; 3]) -> [f64; 2] {
        let [a, b] = self.axes();
        [p[a], p[b]]
    }

    /// Projects an axis-aligned 3-D box to a rectangle.
    pub fn aabb(self, min: [f64; 3], max: [f64; 3]) -> Shape {
        Shape::rect(self.point(min), self.point(max))
    }

    /// Projects a sphere to a disc.
    pub fn sphere(self, center: [f64; 3], radius: f64) -> Shape {
        Shape::circle(self.point(center), radius)
    }

    /// Projects 3-D bounds `[min, max]`.
    pub fn bounds(self, b: [[f64; 3]; 2]) -> [[f64; 2]; 2] {
        [self.point(b[0]), self.point(b[1])]
    }

    /// Projects a 3-D path.
    #[cfg(test)]
    pub fn path(self, path: &[[f64; 3]]) -> Vec<[f64; 2]> {
        path.iter().map(|&p| self.point(p)).collect()
    }
}

/// Everything a scene picture shows, in world coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneDrawing {
    /// Title above the picture (empty: none).
    pub title: String,
    /// The scene bounds `[min corner, max corner]`.
    pub bounds: [[f64; 2]; 2],
    /// Obstacles.
    pub obstacles: Vec<Shape>,
    /// Start marker position.
    pub start: Option<[f64; 2]>,
    /// Goal marker position.
    pub goal: Option<[f64; 2]>,
    /// The roadmap in the drawing plane (for a point robot: its configurations).
    pub roadmap: Option<RoadmapDrawing>,
    /// The raw path (dashed thin orange).
    pub raw_path: Vec<[f64; 2]>,
    /// The smoothed path (solid thick blue).
    pub smooth_path: Vec<[f64; 2]>,
    /// A planar arm drawn at its poses.
    pub arm: Option<ArmDrawing>,
    /// A second panel with the configuration space of a 2-joint arm.
    pub cspace: Option<CSpaceDrawing>,
    /// A note about the view, e.g. [`Projection::note`].
    pub projection_note: Option<String>,
    /// Names of the horizontal and vertical axes (default `x`, `y`).
    pub axis_names: [String; 2],
    /// Length unit of the scale bar (default `m`).
    pub unit: String,
}

impl Default for SceneDrawing {
    fn default() -> Self {
        SceneDrawing {
            title: String::new(),
            bounds: [[0.0, 0.0], [1.0, 1.0]],
            obstacles: Vec::new(),
            start: None,
            goal: None,
            roadmap: None,
            raw_path: Vec::new(),
            smooth_path: Vec::new(),
            arm: None,
            cspace: None,
            projection_note: None,
            axis_names: ["x".into(), "y".into()],
            unit: "m".into(),
        }
    }
}

impl SceneDrawing {
    /// An empty drawing of the given bounds `[min corner, max corner]`.
    pub fn new(bounds: [[f64; 2]; 2]) -> Self {
        SceneDrawing {
            bounds,
            ..Default::default()
        }
    }

    /// Marks the drawing as a projection of a 3-D scene: sets the note and the axis names.
    pub fn with_projection(mut self, projection: Projection) -> Self {
        self.projection_note = Some(projection.note());
        self.axis_names = projection.axis_names().map(String::from);
        self
    }

    /// The default picture size: [`DEFAULT_SCENE_SIZE`], or
    /// [`DEFAULT_SCENE_WITH_CSPACE_SIZE`] when there is a configuration-space panel.
    pub fn default_size(&self) -> (u32, u32) {
        if self.cspace.is_some() {
            DEFAULT_SCENE_WITH_CSPACE_SIZE
        } else {
            DEFAULT_SCENE_SIZE
        }
    }

    fn validate(&self) -> Result<(), RenderError> {
        check_rect("scene bounds", self.bounds)?;
        if let Some(r) = &self.roadmap {
            r.validate("roadmap", "roadmap unchecked")?;
        }
        if let Some(arm) = &self.arm {
            for (i, &l) in arm.link_lengths.iter().enumerate() {
                if !l.is_finite() || l < 0.0 {
                    return Err(RenderError::InvalidValue {
                        what: format!("arm link {} length", i + 1),
                        requirement: "finite and non-negative",
                        value: l,
                    });
                }
            }
            if !arm.link_radius.is_finite() || arm.link_radius < 0.0 {
                return Err(RenderError::InvalidValue {
                    what: "arm link radius".into(),
                    requirement: "finite and non-negative",
                    value: arm.link_radius,
                });
            }
            for (i, pose) in arm.poses.iter().enumerate() {
                if pose.len() != arm.link_lengths.len() {
                    return Err(RenderError::LengthMismatch {
                        what: format!("arm pose {}", i + 1),
                        expected: arm.link_lengths.len(),
                        found: pose.len(),
                    });
                }
            }
        }
        if let Some(c) = &self.cspace {
            c.validate()?;
        }
        Ok(())
    }
}

/// Checks a `[min, max]` rectangle.
pub(crate) fn check_rect(what: &'static str, r: [[f64; 2]; 2]) -> Result<(), RenderError> {
    let [min, max] = r;
    let ok =
        min.iter().chain(max.iter()).all(|v| v.is_finite()) && min[0] <= max[0] && min[1] <= max[1];
    if ok {
        Ok(())
    } else {
        Err(RenderError::InvalidBounds { what, min, max })
    }
}

/// Draws a scene picture.
///
/// # Arguments
/// - `drawing`: what to draw;
/// - `format`: SVG or PNG (see [`Format::from_path`]);
/// - `size`: picture size in pixels (see [`SceneDrawing::default_size`]).
///
/// # Returns
/// The file contents (UTF-8 SVG text or PNG bytes).
///
/// # Errors
/// [`RenderError`] for a size out of range, invalid bounds, roadmap edges naming missing
/// nodes, component or pose lists of the wrong length, or a back-end failure. Non-finite
/// coordinates are skipped, never an error.
pub fn render_scene(
    drawing: &SceneDrawing,
    format: Format,
    size: (u32, u32),
) -> Result<Vec<u8>, RenderError> {
    check_size(size)?;
    ensure_font()?;
    drawing.validate()?;
    match format {
        Format::Svg => {
            let mut canvas = SvgCanvas::new(size);
            draw_scene(&mut canvas, drawing, size)?;
            Ok(canvas.finish().into_bytes())
        }
        Format::Png => {
            let mut buf = vec![0u8; size.0 as usize * size.1 as usize * 3];
            {
                let mut canvas = BitmapCanvas::new(&mut buf, size)?;
                draw_scene(&mut canvas, drawing, size)?;
                canvas.finish()?;
            }
            encode_png(&buf, size)
        }
    }
}

/// Font sizes and spacing derived from the picture size.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Metrics {
    pub margin: f64,
    pub title: f64,
    pub text: f64,
    pub small: f64,
}

impl Metrics {
    pub(crate) fn for_size((w, h): (u32, u32)) -> Self {
        let s = (w.min(h) as f64).max(16.0);
        Metrics {
            margin: (s * 0.025).clamp(4.0, 24.0),
            title: (s * 0.027).clamp(8.0, 22.0),
            text: (s * 0.018).clamp(7.0, 14.0),
            small: (s * 0.016).clamp(6.0, 12.0),
        }
    }
}

/// One legend entry.
#[derive(Debug, Clone)]
pub(crate) enum Swatch {
    Fill(Rgba, Rgba),
    Line(Rgba, f64, Option<[f64; 2]>),
    Start,
    Goal,
    Dots(Vec<Rgba>),
    Capsule(Rgba),
}

fn legend_entries(d: &SceneDrawing) -> Vec<(Swatch, String)> {
    let mut out = Vec::new();
    let cs = d.cspace.as_ref();
    let any_obstacle = !d.obstacles.is_empty() || cs.is_some_and(|c| c.blocked.iter().any(|&b| b));
    if any_obstacle {
        let label = if cs.is_some() {
            "obstacle / C-obstacle"
        } else {
            "obstacle"
        };
        out.push((
            Swatch::Fill(palette::OBSTACLE, palette::OBSTACLE_EDGE),
            label.into(),
        ));
    }
    let roadmaps: Vec<&RoadmapDrawing> = d
        .roadmap
        .iter()
        .chain(cs.and_then(|c| c.roadmap.as_ref()))
        .collect();
    if !roadmaps.is_empty() {
        let comps = roadmaps
            .iter()
            .map(|r| r.ranked_components().len())
            .max()
            .unwrap_or(0);
        // components join nodes by every edge not known to be in collision, unchecked ones
        // too (as the roadmap's own component count does): say so when there are any
        let lazy = roadmaps.iter().any(|r| !r.unchecked.is_empty());
        if lazy {
            let st = unchecked_edge_style();
            out.push((
                Swatch::Line(palette::UNCHECKED_EDGE, st.width, st.dash),
                "unchecked edges (lazy roadmap)".into(),
            ));
        }
        out.push((
            Swatch::Dots(vec![palette::LARGEST_COMPONENT]),
            if lazy {
                "roadmap, largest component (joined by checked or unchecked edges)"
            } else {
                "roadmap, largest component"
            }
            .into(),
        ));
        if comps > 1 {
            let colours = (1..comps.min(4)).map(palette::component).collect();
            out.push((
                Swatch::Dots(colours),
                format!("other components ({})", comps - 1),
            ));
        }
    }
    let raw = !d.raw_path.is_empty() || cs.is_some_and(|c| !c.raw_path.is_empty());
    let smooth = !d.smooth_path.is_empty() || cs.is_some_and(|c| !c.smooth_path.is_empty());
    if raw {
        out.push((
            Swatch::Line(palette::RAW_PATH, 2.0, Some([6.0, 4.0])),
            "raw path".into(),
        ));
    }
    if smooth {
        out.push((
            Swatch::Line(palette::SMOOTH_PATH, 3.5, None),
            "smoothed path".into(),
        ));
    }
    if let Some(arm) = &d.arm
        && !arm.poses.is_empty()
    {
        out.push((Swatch::Capsule(palette::START), "arm at start".into()));
        if arm.poses.len() > 1 {
            out.push((Swatch::Capsule(palette::GOAL), "arm at goal".into()));
        }
        if arm.poses.len() > 2 {
            out.push((
                Swatch::Capsule(palette::POSE.alpha(0.35)),
                "arm along path".into(),
            ));
        }
    }
    if d.start.is_some() || cs.is_some_and(|c| c.start.is_some()) {
        out.push((Swatch::Start, "start".into()));
    }
    if d.goal.is_some() || cs.is_some_and(|c| c.goal.is_some()) {
        out.push((Swatch::Goal, "goal".into()));
    }
    out
}

const SWATCH_W: f64 = 26.0;

/// Lays legend entries out in rows within `width`; returns entry positions `(row, x)`.
fn layout_legend(
    entries: &[(Swatch, String)],
    width: f64,
    text: f64,
) -> (Vec<(usize, f64)>, usize) {
    let gap = text * 1.4;
    let mut row = 0;
    let mut x = 0.0;
    let mut out = Vec::with_capacity(entries.len());
    for (_, label) in entries {
        let w = SWATCH_W + 6.0 + text_size(label, text).0;
        if x > 0.0 && x + w > width {
            row += 1;
            x = 0.0;
        }
        out.push((row, x));
        x += w + gap;
    }
    let rows = if entries.is_empty() { 0 } else { row + 1 };
    (out, rows)
}

fn draw_swatch(c: &mut dyn Canvas, s: &Swatch, at: P, text: f64) -> Result<(), RenderError> {
    let (x, y) = (at[0], at[1]);
    let h = text * 0.9;
    match s {
        Swatch::Fill(f, e) => c.rect(
            Rect::new(x + 3.0, y - h / 2.0, x + SWATCH_W - 3.0, y + h / 2.0),
            &Style::fill(*f).with_stroke(*e, 1.0),
        ),
        Swatch::Line(col, w, dash) => {
            let mut st = Style::stroke(*col, *w);
            st.dash = *dash;
            c.polyline(&[[x, y], [x + SWATCH_W, y]], &st)
        }
        Swatch::Start => start_marker(c, [x + SWATCH_W / 2.0, y], h * 0.55),
        Swatch::Goal => goal_marker(c, [x + SWATCH_W / 2.0, y], h * 0.6),
        Swatch::Dots(cols) => {
            let k = cols.len().max(1) as f64;
            for (i, col) in cols.iter().enumerate() {
                let cx = x + SWATCH_W * (i as f64 + 0.5) / k;
                c.circle([cx, y], (h * 0.3).max(2.0), &Style::fill(*col))?;
            }
            if cols.len() == 1 {
                c.polyline(
                    &[[x + 2.0, y], [x + SWATCH_W - 2.0, y]],
                    &Style::stroke(cols[0], 1.2),
                )?;
            }
            Ok(())
        }
        Swatch::Capsule(col) => c.polygon(
            &geom::capsule_polygon([x + 4.0, y], [x + SWATCH_W - 4.0, y], h * 0.3),
            &Style::fill(*col),
        ),
    }
}

fn start_marker(c: &mut dyn Canvas, p: P, r: f64) -> Result<(), RenderError> {
    c.circle(
        p,
        r,
        &Style::fill(palette::START).with_stroke(palette::BACKGROUND, (r * 0.3).max(1.0)),
    )?;
    c.circle(p, r * 1.15, &Style::stroke(palette::INK, 1.0))
}

fn goal_marker(c: &mut dyn Canvas, p: P, r: f64) -> Result<(), RenderError> {
    let r = r * 1.2;
    let diamond = [
        [p[0], p[1] - r],
        [p[0] + r, p[1]],
        [p[0], p[1] + r],
        [p[0] - r, p[1]],
    ];
    c.polygon(
        &diamond,
        &Style::fill(palette::GOAL).with_stroke(palette::INK, 1.0),
    )?;
    c.circle(p, r * 0.3, &Style::fill(palette::BACKGROUND))
}

/// Draws the whole scene picture on `c`.
fn draw_scene(c: &mut dyn Canvas, d: &SceneDrawing, size: (u32, u32)) -> Result<(), RenderError> {
    let m = Metrics::for_size(size);
    let (w, h) = (size.0 as f64, size.1 as f64);
    let mut top = m.margin;
    if !d.title.is_empty() {
        let mut l = Label::new(m.title, palette::INK, Anchor::Middle);
        l.class = Some("title");
        c.text([w / 2.0, top + m.title * 0.6], &d.title, &l)?;
        top += m.title * 1.5;
    }
    if let Some(note) = &d.projection_note {
        let mut l = Label::new(m.text, palette::MUTED, Anchor::Middle);
        l.class = Some("projection-note");
        c.text([w / 2.0, top + m.text * 0.6], note, &l)?;
        top += m.text * 1.6;
    }

    // Bottom band: legend rows with the scale bar at the right of the first row; beside a
    // configuration-space panel the scale bar stays under the workspace (the left half) and
    // the legend goes under the configuration space
    let entries = legend_entries(d);
    let split = d.cspace.is_some();
    let scale_w = (w * 0.22).clamp(60.0, 220.0);
    let (legend_x0, legend_w) = if split {
        (
            w / 2.0 + m.margin / 2.0,
            (w / 2.0 - 1.5 * m.margin).max(40.0),
        )
    } else {
        (m.margin, (w - 2.0 * m.margin - scale_w - m.text).max(40.0))
    };
    let (pos, rows) = layout_legend(&entries, legend_w, m.text);
    let row_h = m.text * 1.7;
    let band = rows.max(1) as f64 * row_h;
    let band_top = h - m.margin - band;
    let body = Rect::new(m.margin, top, w - m.margin, band_top - m.text * 0.5);

    let panels: Vec<Rect> = if d.cspace.is_some() {
        let mid = (body.x0 + body.x1) / 2.0;
        vec![
            Rect::new(body.x0, body.y0, mid - m.margin / 2.0, body.y1),
            Rect::new(mid + m.margin / 2.0, body.y0, body.x1, body.y1),
        ]
    } else {
        vec![body]
    };

    let view = draw_workspace(c, d, panels[0], &m)?;
    if let (Some(cs), Some(&panel)) = (&d.cspace, panels.get(1)) {
        super::cspace::draw_cspace(c, cs, panel, &m)?;
    }

    // Legend.
    c.begin_group("legend", &[]);
    for ((swatch, label), &(row, x)) in entries.iter().zip(&pos) {
        let y = band_top + row as f64 * row_h + row_h / 2.0;
        let x = legend_x0 + x;
        draw_swatch(c, swatch, [x, y], m.text)?;
        c.text(
            [x + SWATCH_W + 6.0, y],
            label,
            &Label::new(m.text, palette::INK, Anchor::Start),
        )?;
    }
    c.end_group();

    // Scale bar (world units of the workspace panel).
    if view.scale.is_finite() && view.scale > 0.0 {
        let max_px = scale_w - m.text * 0.5;
        let len = nice_floor(max_px / view.scale);
        let px = len * view.scale;
        if px.is_finite() && px >= 4.0 {
            let x1 = if split {
                w / 2.0 - m.margin / 2.0
            } else {
                w - m.margin
            };
            let x0 = x1 - px;
            let y = band_top + row_h * 0.65;
            c.begin_group("scale-bar", &[("data-length", fmt_num(len))]);
            let st = Style::stroke(palette::INK, 2.0);
            c.polyline(&[[x0, y], [x1, y]], &st)?;
            c.polyline(&[[x0, y - 4.0], [x0, y + 4.0]], &st)?;
            c.polyline(&[[x1, y - 4.0], [x1, y + 4.0]], &st)?;
            let label = if d.unit.is_empty() {
                fmt_num(len)
            } else {
                format!("{} {}", fmt_num(len), d.unit)
            };
            c.text(
                [(x0 + x1) / 2.0, y - m.small * 0.9],
                &label,
                &Label::new(m.small, palette::INK, Anchor::Middle),
            )?;
            c.end_group();
        }
    }
    Ok(())
}

/// Draws the workspace panel; returns its view.
fn draw_workspace(
    c: &mut dyn Canvas,
    d: &SceneDrawing,
    panel: Rect,
    m: &Metrics,
) -> Result<View, RenderError> {
    let mut area = panel;
    if d.cspace.is_some() {
        c.text(
            [(panel.x0 + panel.x1) / 2.0, panel.y0 + m.text * 0.6],
            "workspace",
            &Label::new(m.text, palette::INK, Anchor::Middle),
        )?;
        area.y0 += m.text * 1.6;
    }
    // Room for the coordinate note under the frame.
    area.y1 -= m.small * 1.8;
    let [min, max] = d.bounds;
    let pad = 0.02 * (max[0] - min[0]).max(max[1] - min[1]).max(1e-9);
    let view = View::fit(
        [min[0] - pad, min[1] - pad],
        [max[0] + pad, max[1] + pad],
        area,
    );
    let frame = view.frame;
    let bounds_px = Rect::new(
        view.to_px([min[0], max[1]])[0],
        view.to_px([min[0], max[1]])[1],
        view.to_px([max[0], min[1]])[0],
        view.to_px([max[0], min[1]])[1],
    );
    c.rect(
        bounds_px,
        &Style::fill(palette::FREE)
            .with_stroke(palette::INK, 1.5)
            .class("bounds"),
    )?;

    let mut k = Clipped {
        canvas: c,
        clip: frame,
    };
    k.canvas.begin_group("obstacles", &[]);
    let obstacle =
        Style::fill(palette::OBSTACLE.alpha(0.9)).with_stroke(palette::OBSTACLE_EDGE, 1.0);
    let obstacle = obstacle.class("obstacle");
    for s in &d.obstacles {
        draw_shape(&mut k, &view, s, &obstacle)?;
    }
    k.canvas.end_group();

    let overlay = Overlay {
        roadmap: d.roadmap.as_ref(),
        raw: &d.raw_path,
        smooth: &d.smooth_path,
        start: d.start,
        goal: d.goal,
    };
    overlay.draw_paths(&mut k, &view)?;
    if let Some(arm) = &d.arm {
        draw_arm(&mut k, &view, arm)?;
    }
    overlay.draw_markers(&mut k, &view)?;

    let [ax, ay] = &d.axis_names;
    let note = format!(
        "{ax} ∈ [{}, {}], {ay} ∈ [{}, {}]",
        fmt_num(min[0]),
        fmt_num(max[0]),
        fmt_num(min[1]),
        fmt_num(max[1])
    );
    c.text(
        [frame.x0, frame.y1 + m.small * 0.9],
        &note,
        &Label::new(m.small, palette::MUTED, Anchor::Start),
    )?;
    Ok(view)
}

fn draw_shape(k: &mut Clipped, view: &View, s: &Shape, style: &Style) -> Result<(), RenderError> {
    match s {
        Shape::Box { min, max } => {
            let a = view.to_px([min[0], max[1]]);
            let b = view.to_px([max[0], min[1]]);
            if geom::finite(a) && geom::finite(b) {
                let r = Rect::new(
                    a[0].min(b[0]),
                    a[1].min(b[1]),
                    a[0].max(b[0]),
                    a[1].max(b[1]),
                );
                k.rect(r, style)?;
            }
        }
        Shape::Circle { center, radius } => {
            if radius.is_finite() && *radius >= 0.0 {
                k.circle(view.to_px(*center), view.len_px(*radius), style)?;
            }
        }
        Shape::Polygon { points } => {
            if points.len() >= 3 && points.iter().all(|&p| geom::finite(p)) {
                let px: Vec<P> = points.iter().map(|&p| view.to_px(p)).collect();
                k.polygon(&px, style)?;
            }
        }
    }
    Ok(())
}

/// Roadmap, paths and markers shared by the workspace and C-space panels.
pub(crate) struct Overlay<'a> {
    pub roadmap: Option<&'a RoadmapDrawing>,
    pub raw: &'a [[f64; 2]],
    pub smooth: &'a [[f64; 2]],
    pub start: Option<[f64; 2]>,
    pub goal: Option<[f64; 2]>,
}

impl Overlay<'_> {
    /// Roadmap (largest component first, then smaller ones on top), raw and smoothed path.
    pub(crate) fn draw_paths(&self, k: &mut Clipped, view: &View) -> Result<(), RenderError> {
        if let Some(r) = self.roadmap {
            draw_roadmap(k, view, r)?;
        }
        if self.raw.len() >= 2 {
            let px: Vec<P> = self.raw.iter().map(|&p| view.to_px(p)).collect();
            k.polyline(
                &px,
                &Style::stroke(palette::RAW_PATH, 2.0)
                    .dashed(7.0, 5.0)
                    .class("raw-path"),
            )?;
        }
        if self.smooth.len() >= 2 {
            let px: Vec<P> = self.smooth.iter().map(|&p| view.to_px(p)).collect();
            k.polyline(
                &px,
                &Style::stroke(palette::SMOOTH_PATH, 3.5).class("smooth-path"),
            )?;
        }
        Ok(())
    }

    /// Start and goal markers.
    pub(crate) fn draw_markers(&self, k: &mut Clipped, view: &View) -> Result<(), RenderError> {
        let r = (view.frame.width().min(view.frame.height()) * 0.013).clamp(3.0, 11.0);
        for (p, class) in [(self.start, "start"), (self.goal, "goal")] {
            let Some(p) = p else { continue };
            let px = view.to_px(p);
            if !geom::finite(px) || !k.clip.inset(-r).contains(px) {
                continue;
            }
            k.canvas.begin_group(class, &[]);
            if class == "start" {
                start_marker(k.canvas, px, r)?;
            } else {
                goal_marker(k.canvas, px, r)?;
            }
            k.canvas.end_group();
        }
        Ok(())
    }
}

fn draw_roadmap(k: &mut Clipped, view: &View, r: &RoadmapDrawing) -> Result<(), RenderError> {
    let ranked = r.ranked_components();
    let rank_of: BTreeMap<usize, usize> = ranked
        .iter()
        .enumerate()
        .map(|(rank, &(label, _))| (label, rank))
        .collect();
    let mut edges: Vec<Vec<(P, P)>> = vec![Vec::new(); ranked.len()];
    for &(a, b) in &r.edges {
        let (Some(&pa), Some(&pb)) = (r.nodes.get(a), r.nodes.get(b)) else {
            continue;
        };
        if !geom::finite(pa) || !geom::finite(pb) {
            continue;
        }
        let rank = rank_of.get(&r.label(a)).copied().unwrap_or(0);
        if let Some(list) = edges.get_mut(rank) {
            list.push((view.to_px(pa), view.to_px(pb)));
        }
    }
    let mut nodes: Vec<Vec<P>> = vec![Vec::new(); ranked.len()];
    for (i, &p) in r.nodes.iter().enumerate() {
        if geom::finite(p) {
            let rank = rank_of.get(&r.label(i)).copied().unwrap_or(0);
            nodes[rank].push(view.to_px(p));
        }
    }
    let unchecked: Vec<(P, P)> = r
        .unchecked
        .iter()
        .filter_map(|&(a, b)| {
            let (&pa, &pb) = (r.nodes.get(a)?, r.nodes.get(b)?);
            (geom::finite(pa) && geom::finite(pb)).then(|| (view.to_px(pa), view.to_px(pb)))
        })
        .collect();
    let node_r = if r.nodes.len() > 3000 {
        1.2
    } else if r.nodes.len() > 500 {
        1.8
    } else {
        2.6
    };
    k.canvas.begin_group(
        "roadmap",
        &[
            ("data-nodes", r.nodes.len().to_string()),
            ("data-edges", r.edges.len().to_string()),
            ("data-components", ranked.len().to_string()),
            ("data-unchecked-edges", r.unchecked.len().to_string()),
        ],
    );
    if !r.unchecked.is_empty() {
        // under the components: a lazy roadmap's edges that no query has checked yet
        k.segments(&unchecked, &unchecked_edge_style().class("unchecked-edges"))?;
    }
    for (rank, &(label, count)) in ranked.iter().enumerate() {
        if edges[rank].is_empty() && nodes[rank].is_empty() {
            // a component of the whole roadmap none of whose nodes is drawn (a roadmap too
            // big to draw whole): counted in the legend, nothing to draw
            continue;
        }
        let col = palette::component(rank);
        k.canvas.begin_group(
            "component",
            &[
                ("data-component", label.to_string()),
                ("data-rank", rank.to_string()),
                ("data-size", count.to_string()),
                ("data-color", col.css()),
            ],
        );
        let edge_w = if rank == 0 { 1.0 } else { 1.4 };
        k.segments(&edges[rank], &Style::stroke(col, edge_w).class("edges"))?;
        k.canvas.begin_group("nodes", &[("fill", col.css())]);
        for &p in &nodes[rank] {
            k.circle(
                p,
                node_r,
                &Style {
                    fill: Some(col),
                    stroke: None,
                    width: 0.0,
                    dash: None,
                    class: Some("node"),
                },
            )?;
        }
        k.canvas.end_group();
        k.canvas.end_group();
    }
    k.canvas.end_group();
    Ok(())
}

/// The light dashed line of unchecked edges (and of their legend swatch).
fn unchecked_edge_style() -> Style<'static> {
    Style::stroke(palette::UNCHECKED_EDGE, 1.0).dashed(3.0, 3.0)
}

fn draw_arm(k: &mut Clipped, view: &View, arm: &ArmDrawing) -> Result<(), RenderError> {
    let n = arm.poses.len();
    if n == 0 {
        return Ok(());
    }
    let r_px = view.len_px(arm.link_radius);
    k.canvas
        .begin_group("arm", &[("data-poses", n.to_string())]);
    // Faint poses first, then the goal, then the start on top.
    let mut order: Vec<usize> = (1..n.saturating_sub(1)).collect();
    if n > 1 {
        order.push(n - 1);
    }
    order.push(0);
    for i in order {
        let pose = &arm.poses[i];
        if pose.iter().any(|v| !v.is_finite()) {
            continue;
        }
        let (role, col) = if i == 0 {
            ("start-pose", palette::START.alpha(0.85))
        } else if i == n - 1 {
            ("goal-pose", palette::GOAL.alpha(0.85))
        } else {
            ("via-pose", palette::POSE.alpha(0.16))
        };
        let pts: Vec<P> = arm
            .joint_positions(pose)
            .into_iter()
            .map(|p| view.to_px(p))
            .collect();
        let faint = role == "via-pose";
        k.canvas.begin_group(
            &format!("arm-pose {role}"),
            &[("data-index", i.to_string())],
        );
        for w in pts.windows(2) {
            if r_px >= 1.5 {
                k.polygon(
                    &geom::capsule_polygon(w[0], w[1], r_px),
                    &Style::fill(col).class("link"),
                )?;
            } else {
                k.polyline(&[w[0], w[1]], &Style::stroke(col, 3.0).class("link"))?;
            }
        }
        if !faint {
            let jr = (r_px * 0.45).clamp(2.5, 8.0);
            for &p in &pts[1..pts.len().saturating_sub(1).max(1)] {
                k.circle(
                    p,
                    jr,
                    &Style::fill(palette::BACKGROUND)
                        .with_stroke(palette::INK, 1.2)
                        .class("joint"),
                )?;
            }
            if let Some(&tip) = pts.last()
                && pts.len() > 1
            {
                k.circle(tip, jr * 0.8, &Style::fill(palette::INK).class("tool"))?;
            }
        }
        k.canvas.end_group();
    }
    // Base marker: a small dark square with a ground line.
    let b = view.to_px(arm.base);
    if geom::finite(b) {
        let s = (r_px * 1.2).clamp(5.0, 14.0);
        k.rect(
            Rect::new(b[0] - s, b[1] - s, b[0] + s, b[1] + s),
            &Style::fill(palette::INK).class("arm-base"),
        )?;
        k.circle(b, s * 0.45, &Style::fill(palette::BACKGROUND))?;
    }
    k.canvas.end_group();
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A small scene with three obstacle kinds, a roadmap with three components and two paths.
    pub(crate) fn example() -> SceneDrawing {
        let mut nodes = vec![
            [1.0, 1.0],
            [2.0, 1.5],
            [3.0, 1.0],
            [3.5, 3.0],
            [2.5, 4.0],
            [1.0, 4.5],
        ];
        let mut edges = vec![(0, 1), (1, 2), (2, 3), (3, 4), (4, 5), (1, 4)];
        // Component 2: two nodes.
        nodes.extend([[8.0, 8.0], [8.8, 8.5]]);
        edges.push((6, 7));
        // Component 3: an isolated node.
        nodes.push([9.0, 1.0]);
        let mut d = SceneDrawing::new([[0.0, 0.0], [10.0, 10.0]]);
        d.title = "example scene".into();
        d.obstacles = vec![
            Shape::rect([4.0, 4.0], [6.0, 7.0]),
            Shape::circle([7.5, 3.0], 1.2),
            Shape::polygon(vec![[1.5, 6.5], [3.0, 6.0], [3.5, 8.0], [2.0, 8.5]]),
        ];
        d.roadmap = Some(RoadmapDrawing::from_edges(nodes, edges));
        d.start = Some([1.0, 1.0]);
        d.goal = Some([1.0, 4.5]);
        d.raw_path = vec![[1.0, 1.0], [2.0, 1.5], [2.5, 4.0], [1.0, 4.5]];
        d.smooth_path = vec![[1.0, 1.0], [2.2, 3.0], [1.0, 4.5]];
        d
    }

    fn svg(d: &SceneDrawing) -> String {
        String::from_utf8(render_scene(d, Format::Svg, (800, 800)).unwrap()).unwrap()
    }

    /// The attribute `name` of every element whose opening tag contains `needle`.
    pub(crate) fn attrs_of(svg: &str, needle: &str, name: &str) -> Vec<String> {
        svg.split('<')
            .filter(|tag| tag.contains(needle))
            .filter_map(|tag| {
                let key = format!(" {name}=\"");
                let start = tag.find(&key)? + key.len();
                let end = tag[start..].find('"')? + start;
                Some(tag[start..end].to_string())
            })
            .collect()
    }

    /// A minimal well-formedness check: every opening tag is closed in order.
    pub(crate) fn assert_well_formed(svg: &str) {
        let mut stack: Vec<String> = Vec::new();
        let mut rest = svg;
        while let Some(i) = rest.find('<') {
            let end = rest[i..].find('>').expect("unclosed tag") + i;
            let tag = &rest[i + 1..end];
            rest = &rest[end + 1..];
            if tag.starts_with('?') || tag.starts_with('!') {
                continue;
            }
            if let Some(name) = tag.strip_prefix('/') {
                assert_eq!(
                    stack.pop().as_deref(),
                    Some(name.trim()),
                    "mismatched </{name}>"
                );
            } else if !tag.ends_with('/') {
                let name = tag.split_whitespace().next().unwrap_or("").to_string();
                stack.push(name);
            }
        }
        assert!(stack.is_empty(), "unclosed: {stack:?}");
    }

    #[test]
    fn svg_structure() {
        let d = example();
        let s = svg(&d);
        assert_well_formed(&s);
        assert!(s.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"800\""));
        assert_eq!(s.matches("class=\"start\"").count(), 1);
        assert_eq!(s.matches("class=\"goal\"").count(), 1);
        assert_eq!(s.matches("class=\"obstacle\"").count(), 3);
        assert_eq!(s.matches("class=\"bounds\"").count(), 1);
        assert_eq!(s.matches("class=\"raw-path\"").count(), 1);
        assert_eq!(s.matches("class=\"smooth-path\"").count(), 1);
        assert!(s.contains("stroke-dasharray"), "raw path is dashed");
        assert!(s.contains("class=\"legend\"") && s.contains(">smoothed path</text>"));
        assert!(s.contains("class=\"scale-bar\""));
        assert!(s.contains(">example scene</text>"));
        // One path per component with one M per edge.
        let d_attrs = attrs_of(&s, "class=\"edges\"", "d");
        let moves: usize = d_attrs.iter().map(|d| d.matches('M').count()).sum();
        assert_eq!(moves, 7);
        assert_eq!(s.matches("class=\"node\"").count(), 9);
    }

    #[test]
    fn components_get_distinct_colours_and_largest_is_calm() {
        let s = svg(&example());
        let colours = attrs_of(&s, "class=\"component\"", "data-color");
        assert_eq!(colours.len(), 3);
        assert_eq!(colours[0], palette::LARGEST_COMPONENT.css());
        assert_ne!(colours[0], colours[1]);
        assert_ne!(colours[1], colours[2]);
        assert_ne!(colours[0], colours[2]);
        let sizes = attrs_of(&s, "class=\"component\"", "data-size");
        assert_eq!(sizes, ["6", "2", "1"]);
        // The stroke of each component's edge path is its colour.
        let strokes = attrs_of(&s, "class=\"edges\"", "stroke");
        assert_eq!(strokes, colours[..2].to_vec(), "isolated node has no edges");
    }

    #[test]
    fn known_component_sizes_colour_and_count_every_component() {
        // the drawn part of a bigger roadmap: nodes 0 and 1 are in its largest component
        // though no drawn edge joins them, and two components have no drawn node
        let mut d = SceneDrawing::new([[0.0, 0.0], [10.0, 10.0]]);
        d.roadmap = Some(RoadmapDrawing {
            nodes: vec![[1.0, 1.0], [2.0, 2.0], [3.0, 3.0], [4.0, 4.0]],
            edges: vec![(2, 3)],
            component: vec![0, 0, 1, 1],
            component_sizes: vec![50, 7, 3, 1],
            ..Default::default()
        });
        let s = svg(&d);
        assert_well_formed(&s);
        assert!(s.contains(">other components (3)</text>"), "{s}");
        assert_eq!(attrs_of(&s, "class=\"roadmap\"", "data-components"), ["4"]);
        // groups only for the components with something drawn, sized as in the roadmap
        assert_eq!(
            attrs_of(&s, "class=\"component\"", "data-size"),
            ["50", "7"]
        );
        let colours = attrs_of(&s, "class=\"component\"", "data-color");
        assert_eq!(colours[0], palette::LARGEST_COMPONENT.css());
        assert_eq!(s.matches("class=\"node\"").count(), 4);
        // a label past the sizes is an error
        d.roadmap.as_mut().unwrap().component[3] = 4;
        let err = render_scene(&d, Format::Svg, (800, 800)).unwrap_err();
        assert_eq!(
            err.to_string(),
            "roadmap component label of node 3 must be less than the number of component sizes, found 4"
        );
    }

    #[test]
    fn unchecked_edges_are_drawn_apart_with_their_own_legend_entry() {
        let mut d = example();
        let r = d.roadmap.as_mut().unwrap();
        // a lazy roadmap's edge, not checked yet: it crosses the box obstacle
        r.unchecked = vec![(3, 6), (2, 8)];
        let s = svg(&d);
        assert_well_formed(&s);
        let paths = attrs_of(&s, "class=\"unchecked-edges\"", "d");
        assert_eq!(paths.len(), 1);
        assert_eq!(paths[0].matches('M').count(), 2);
        let dash = attrs_of(&s, "class=\"unchecked-edges\"", "stroke-dasharray");
        assert_eq!(dash.len(), 1, "unchecked edges are dashed");
        let stroke = attrs_of(&s, "class=\"unchecked-edges\"", "stroke");
        assert_eq!(stroke, [palette::UNCHECKED_EDGE.css()]);
        // the component paths hold the checked edges only
        let moves: usize = attrs_of(&s, "class=\"edges\"", "d")
            .iter()
            .map(|d| d.matches('M').count())
            .sum();
        assert_eq!(moves, 7);
        assert!(s.contains(">unchecked edges (lazy roadmap)</text>"), "{s}");
        assert!(
            s.contains(">roadmap, largest component (joined by checked or unchecked edges)</text>")
        );
        assert!(!s.contains(">roadmap, largest component</text>"));
        assert_eq!(
            attrs_of(&s, "class=\"roadmap\"", "data-unchecked-edges"),
            ["2"]
        );
        // without unchecked edges: neither the entry nor the note
        let s = svg(&example());
        assert!(!s.contains("class=\"unchecked-edges\"") && !s.contains("unchecked edges"));
        assert_eq!(
            attrs_of(&s, "class=\"roadmap\"", "data-unchecked-edges"),
            ["0"]
        );
        assert!(s.contains(">roadmap, largest component</text>"));
        // unchecked edges are checked like the others
        d.roadmap.as_mut().unwrap().unchecked.push((0, 99));
        let err = render_scene(&d, Format::Svg, (800, 800)).unwrap_err();
        assert_eq!(
            err.to_string(),
            "roadmap unchecked edge 2 refers to node 99, but there are only 9 nodes"
        );
        // and the PNG draws them too
        let png = render_scene(&example_lazy(), Format::Png, (400, 400)).unwrap();
        assert!(image::load_from_memory(&png).is_ok());
    }

    fn example_lazy() -> SceneDrawing {
        let mut d = example();
        d.roadmap.as_mut().unwrap().unchecked = vec![(3, 6)];
        d
    }

    #[test]
    fn union_find_components() {
        let c = components_of(5, &[(0, 1), (3, 4), (4, 9)]);
        assert_eq!(c, vec![0, 0, 2, 3, 3]);
    }

    #[test]
    fn png_decodes_at_requested_size() {
        let png = render_scene(&example(), Format::Png, (640, 480)).unwrap();
        let img = image::load_from_memory(&png).unwrap();
        assert_eq!((img.width(), img.height()), (640, 480));
        let rgb = img.to_rgb8();
        let non_white = rgb.pixels().filter(|p| p.0 != [255, 255, 255]).count();
        assert!(non_white > 640 * 480 / 20, "picture is nearly blank");
    }

    #[test]
    fn empty_and_degenerate_inputs_do_not_panic() {
        let mut d = SceneDrawing::new([[0.0, 0.0], [0.0, 0.0]]);
        d.roadmap = Some(RoadmapDrawing::default());
        d.raw_path = vec![[f64::NAN, 1.0]];
        d.smooth_path = vec![[0.0, 0.0], [f64::INFINITY, 1.0], [0.5, 0.5]];
        d.start = Some([f64::NAN, 0.0]);
        d.obstacles = vec![
            Shape::circle([0.0, 0.0], f64::NAN),
            Shape::polygon(vec![[0.0, 0.0]]),
            Shape::rect([f64::NAN, 0.0], [1.0, 1.0]),
            Shape::circle([1e300, 0.0], 1e300),
        ];
        d.arm = Some(ArmDrawing {
            base: [0.0, 0.0],
            link_lengths: vec![1.0],
            link_radius: 0.0,
            poses: vec![vec![f64::NAN]],
        });
        for format in [Format::Svg, Format::Png] {
            for size in [(16, 16), (800, 800), (2000, 40)] {
                render_scene(&d, format, size).unwrap();
            }
        }
        let s = svg(&d);
        assert_well_formed(&s);
        assert!(!s.contains("NaN") && !s.contains("inf"));
    }

    #[test]
    fn scale_bar_stays_under_the_workspace_beside_a_cspace_panel() {
        let d = crate::render::cspace::tests::example();
        let s = String::from_utf8(render_scene(&d, Format::Svg, (1400, 760)).unwrap()).unwrap();
        let group = &s[s.find("class=\"scale-bar\"").expect("a scale bar")..];
        let points = attrs_of(group, "polyline ", "points");
        let xs: Vec<f64> = points[0]
            .split([' ', ','])
            .step_by(2)
            .filter_map(|v| v.parse().ok())
            .collect();
        assert!(
            xs.len() == 2 && xs.iter().all(|&x| x < 700.0),
            "scale bar at {xs:?}, not under the left (workspace) half"
        );
    }

    #[test]
    fn small_and_odd_sizes_do_not_panic() {
        let scenes = [
            example(),
            arm_example(),
            crate::render::cspace::tests::example(),
        ];
        for d in &scenes {
            for w in [16, 23, 40, 61, 97, 150] {
                for h in [16, 29, 44, 70, 120, 200] {
                    render_scene(d, Format::Png, (w, h)).unwrap();
                    render_scene(d, Format::Svg, (w, h)).unwrap();
                }
            }
        }
    }

    #[test]
    fn bad_inputs_are_errors() {
        let mut d = example();
        assert!(matches!(
            render_scene(&d, Format::Svg, (0, 800)),
            Err(RenderError::InvalidSize { .. })
        ));
        d.bounds = [[1.0, 0.0], [0.0, 1.0]];
        assert!(matches!(
            render_scene(&d, Format::Svg, (800, 800)),
            Err(RenderError::InvalidBounds { .. })
        ));
        let mut d = example();
        d.roadmap.as_mut().unwrap().edges.push((0, 99));
        let err = render_scene(&d, Format::Png, (100, 100)).unwrap_err();
        assert_eq!(
            err.to_string(),
            "roadmap edge 7 refers to node 99, but there are only 9 nodes"
        );
        let mut d = example();
        d.roadmap.as_mut().unwrap().component.pop();
        assert!(matches!(
            render_scene(&d, Format::Svg, (100, 100)),
            Err(RenderError::LengthMismatch { .. })
        ));
        let mut d = example();
        d.arm = Some(ArmDrawing {
            base: [0.0, 0.0],
            link_lengths: vec![1.0, 1.0],
            link_radius: 0.1,
            poses: vec![vec![0.0]],
        });
        assert!(render_scene(&d, Format::Svg, (100, 100)).is_err());
    }

    pub(crate) fn arm_example() -> SceneDrawing {
        let mut d = SceneDrawing::new([[-2.5, -2.5], [2.5, 2.5]]);
        d.title = "planar 2-link arm".into();
        d.obstacles = vec![
            Shape::circle([1.2, 1.2], 0.35),
            Shape::rect([-2.0, 0.8], [-1.2, 1.6]),
        ];
        let path: Vec<Vec<f64>> = (0..=20)
            .map(|i| {
                let s = i as f64 / 20.0;
                vec![-0.3 + 2.2 * s, 0.4 + 0.8 * s]
            })
            .collect();
        let arm = ArmDrawing {
            base: [0.0, 0.0],
            link_lengths: vec![1.0, 0.8],
            link_radius: 0.07,
            poses: ArmDrawing::sample_poses(&path, 7),
        };
        let tip = |pose: &Vec<f64>| *arm.joint_positions(pose).last().unwrap();
        d.start = Some(tip(&path[0]));
        d.goal = Some(tip(&path[20]));
        d.smooth_path = path.iter().map(tip).collect();
        d.arm = Some(arm);
        d
    }

    #[test]
    fn arm_is_drawn_at_every_pose() {
        let d = arm_example();
        assert_eq!(d.arm.as_ref().unwrap().poses.len(), 7);
        let s = svg(&d);
        assert_well_formed(&s);
        assert_eq!(s.matches("arm-pose start-pose").count(), 1);
        assert_eq!(s.matches("arm-pose goal-pose").count(), 1);
        assert_eq!(s.matches("arm-pose via-pose").count(), 5);
        assert_eq!(s.matches("class=\"link\"").count(), 14);
        // Joints (not the base) are drawn on start and goal poses: 1 elbow each.
        assert_eq!(s.matches("class=\"joint\"").count(), 2);
        assert_eq!(s.matches("class=\"arm-base\"").count(), 1);
    }

    #[test]
    fn forward_kinematics_sums_angles() {
        let arm = ArmDrawing {
            base: [1.0, 0.0],
            link_lengths: vec![1.0, 1.0],
            link_radius: 0.0,
            poses: vec![],
        };
        let p = arm.joint_positions(&[std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2]);
        assert!((p[1][0] - 1.0).abs() < 1e-12 && (p[1][1] - 1.0).abs() < 1e-12);
        assert!((p[2][0] - 2.0).abs() < 1e-12 && (p[2][1] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn projection_of_a_3d_scene() {
        let p = Projection::XZ;
        let mut d =
            SceneDrawing::new(p.bounds([[0.0, 0.0, 0.0], [4.0, 5.0, 3.0]])).with_projection(p);
        d.obstacles = vec![
            p.aabb([1.0, 1.0, 1.0], [2.0, 4.0, 2.0]),
            p.sphere([3.0, 2.0, 2.0], 0.5),
        ];
        d.smooth_path = p.path(&[[0.5, 0.5, 0.5], [3.5, 4.5, 2.5]]);
        assert_eq!(d.bounds, [[0.0, 0.0], [4.0, 3.0]]);
        assert_eq!(d.obstacles[0], Shape::rect([1.0, 1.0], [2.0, 2.0]));
        let s = svg(&d);
        assert!(s.contains("class=\"projection-note\""));
        assert!(s.contains("projected onto the x-z plane (front view, y dropped)"));
        assert!(s.contains("z ∈ [0, 3]"));
    }

    #[test]
    fn sample_poses_keeps_ends() {
        let path: Vec<Vec<f64>> = (0..10).map(|i| vec![i as f64]).collect();
        let s = ArmDrawing::sample_poses(&path, 4);
        assert_eq!(s, vec![vec![0.0], vec![3.0], vec![6.0], vec![9.0]]);
        assert_eq!(ArmDrawing::sample_poses(&path[..1], 4).len(), 1);
        assert!(ArmDrawing::sample_poses(&[], 4).is_empty());
    }
}
