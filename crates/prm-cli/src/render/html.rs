//! One self-contained HTML page (inline CSS, JS and SVG; no network) that animates the robot
//! along its timed path, with play/pause, a time slider and the trajectory plot with a moving
//! time cursor beside it.
//!
//! The animated data (times, configurations, robot, obstacles) is embedded as JSON in
//! `<script type="application/json" id="prm-data">`. Opening the page with `#autoplay` starts
//! playing (looping) at once.

use serde::Serialize;

use super::scene::{Shape, check_rect};
use super::traj::{TrajPlot, render_traj_svg};
use super::{RenderError, escape_xml, geom};

/// The default size of the trajectory plot in the page: smaller than a stand-alone plot, so
/// its labels stay readable once scaled into the page.
pub const HTML_TRAJ_SIZE: (u32, u32) = (720, 620);

const PLAYER_JS: &str = include_str!("player.js");
const PLAYER_CSS: &str = include_str!("player.css");

/// The robot the page animates.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum RobotDrawing {
    /// A point or disc robot: configurations are `[x, y]` (extra coordinates are ignored).
    Point {
        /// Disc radius in world units (0: a dot of fixed size).
        radius: f64,
    },
    /// A planar serial arm: configurations are joint angles (rad), one per link; the absolute
    /// angle of link `i` is the sum of joint angles `0..=i`.
    Arm {
        /// Position of the first joint.
        base: [f64; 2],
        /// Link lengths.
        link_lengths: Vec<f64>,
        /// Link half-thickness (0: thin lines).
        link_radius: f64,
    },
}

impl RobotDrawing {
    /// The number of coordinates a configuration must have (at least).
    fn dof(&self) -> usize {
        match self {
            RobotDrawing::Point { .. } => 2,
            RobotDrawing::Arm { link_lengths, .. } => link_lengths.len(),
        }
    }
}

/// Everything the HTML page shows.
#[derive(Debug, Clone, PartialEq)]
pub struct HtmlAnimation {
    /// Page title.
    pub title: String,
    /// Scene bounds `[min corner, max corner]`.
    pub bounds: [[f64; 2]; 2],
    /// Obstacles (non-finite ones are left out).
    pub obstacles: Vec<Shape>,
    /// The robot.
    pub robot: RobotDrawing,
    /// Sample times in s, non-decreasing.
    pub times: Vec<f64>,
    /// One configuration per time.
    pub configs: Vec<Vec<f64>>,
    /// Start marker.
    pub start: Option<[f64; 2]>,
    /// Goal marker.
    pub goal: Option<[f64; 2]>,
    /// A path drawn under the robot (empty: the point robot's positions or the arm's tool
    /// positions along `configs`).
    pub path: Vec<[f64; 2]>,
    /// A note under the title, e.g. a projection note.
    pub note: Option<String>,
    /// The trajectory plot shown beside the scene, with a time cursor.
    pub traj: Option<TrajPlot>,
    /// Size of the trajectory plot in pixels (it is scaled to fit the page; default
    /// [`HTML_TRAJ_SIZE`]).
    pub traj_size: (u32, u32),
}

impl HtmlAnimation {
    /// An animation of `robot` in `bounds` with no samples yet.
    pub fn new(bounds: [[f64; 2]; 2], robot: RobotDrawing) -> Self {
        HtmlAnimation {
            title: "prm animation".into(),
            bounds,
            obstacles: Vec::new(),
            robot,
            times: Vec::new(),
            configs: Vec::new(),
            start: None,
            goal: None,
            path: Vec::new(),
            note: None,
            traj: None,
            traj_size: HTML_TRAJ_SIZE,
        }
    }

    /// Appends one timed configuration.
    pub fn push(&mut self, t: f64, config: Vec<f64>) {
        self.times.push(t);
        self.configs.push(config);
    }

    fn validate(&self) -> Result<(), RenderError> {
        check_rect("scene bounds", self.bounds)?;
        if self.configs.len() != self.times.len() {
            return Err(RenderError::LengthMismatch {
                what: "configuration list".into(),
                expected: self.times.len(),
                found: self.configs.len(),
            });
        }
        let mut previous = f64::NEG_INFINITY;
        for (i, &t) in self.times.iter().enumerate() {
            if !t.is_finite() {
                return Err(RenderError::InvalidValue {
                    what: format!("animation time {i}"),
                    requirement: "finite",
                    value: t,
                });
            }
            if t < previous {
                return Err(RenderError::TimeNotIncreasing {
                    what: "animation",
                    index: i,
                    value: t,
                    previous,
                });
            }
            previous = t;
        }
        let dof = self.robot.dof();
        for (i, q) in self.configs.iter().enumerate() {
            if q.len() < dof {
                return Err(RenderError::LengthMismatch {
                    what: format!("configuration {i}"),
                    expected: dof,
                    found: q.len(),
                });
            }
            if let Some(&v) = q.iter().find(|v| !v.is_finite()) {
                return Err(RenderError::InvalidValue {
                    what: format!("configuration {i}"),
                    requirement: "finite",
                    value: v,
                });
            }
        }
        let robot_values: Vec<f64> = match &self.robot {
            RobotDrawing::Point { radius } => vec![*radius],
            RobotDrawing::Arm {
                base,
                link_lengths,
                link_radius,
            } => base
                .iter()
                .chain(link_lengths)
                .chain([link_radius])
                .copied()
                .collect(),
        };
        if let Some(&v) = robot_values.iter().find(|v| !v.is_finite()) {
            return Err(RenderError::InvalidValue {
                what: "robot description".into(),
                requirement: "finite",
                value: v,
            });
        }
        Ok(())
    }
}

/// The JSON embedded in the page.
#[derive(Debug, Serialize)]
struct Data<'a> {
    title: &'a str,
    bounds: [[f64; 2]; 2],
    obstacles: Vec<&'a Shape>,
    robot: &'a RobotDrawing,
    times: &'a [f64],
    configs: Vec<&'a [f64]>,
    start: Option<[f64; 2]>,
    goal: Option<[f64; 2]>,
    path: Vec<[f64; 2]>,
    cursor: Option<Cursor>,
}

/// Where the trajectory plot's panels are, for the time cursor.
#[derive(Debug, Serialize)]
struct Cursor {
    t0: f64,
    t1: f64,
    panels: Vec<[f64; 4]>,
}

fn shape_is_finite(s: &Shape) -> bool {
    match s {
        Shape::Box { min, max } => geom::finite(*min) && geom::finite(*max),
        Shape::Circle { center, radius } => geom::finite(*center) && radius.is_finite(),
        Shape::Polygon { points } => points.iter().all(|&p| geom::finite(p)),
    }
}

/// JSON that is safe inside a `<script>` element.
fn script_json(value: &impl Serialize) -> Result<String, RenderError> {
    let json = serde_json::to_string(value).map_err(RenderError::backend)?;
    Ok(json
        .replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026"))
}

/// Writes the HTML page.
///
/// # Returns
/// The page as one string (UTF-8), with no external resources.
///
/// # Errors
/// [`RenderError`] for invalid bounds, non-finite or decreasing times, configurations of the
/// wrong length or with non-finite values, a non-finite robot description, or an invalid
/// trajectory plot.
pub fn render_html(anim: &HtmlAnimation) -> Result<String, RenderError> {
    anim.validate()?;
    let (plot_svg, cursor) = match &anim.traj {
        Some(plot) => {
            let (svg, layout) = render_traj_svg(plot, anim.traj_size)?;
            (
                Some(svg),
                Some(Cursor {
                    t0: layout.t0,
                    t1: layout.t1,
                    panels: layout.panels,
                }),
            )
        }
        None => (None, None),
    };
    let data = Data {
        title: &anim.title,
        bounds: anim.bounds,
        obstacles: anim
            .obstacles
            .iter()
            .filter(|s| shape_is_finite(s))
            .collect(),
        robot: &anim.robot,
        times: &anim.times,
        configs: anim.configs.iter().map(|q| q.as_slice()).collect(),
        start: anim.start.filter(|&p| geom::finite(p)),
        goal: anim.goal.filter(|&p| geom::finite(p)),
        path: anim
            .path
            .iter()
            .copied()
            .filter(|&p| geom::finite(p))
            .collect(),
        cursor,
    };
    let json = script_json(&data)?;
    let title = escape_xml(&anim.title);
    let mut page = String::with_capacity(json.len() + 32 * 1024);
    page.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    page.push_str(
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; \
         style-src 'unsafe-inline'; script-src 'unsafe-inline'; img-src data:\">\n",
    );
    page.push_str(&format!(
        "<title>{title}</title>\n<style>\n{PLAYER_CSS}</style>\n"
    ));
    page.push_str("</head>\n<body>\n");
    page.push_str(&format!("<h1>{title}</h1>\n"));
    if let Some(note) = &anim.note {
        page.push_str(&format!("<p class=\"note\">{}</p>\n", escape_xml(note)));
    }
    page.push_str(
        "<main>\n<section class=\"card scene-card\">\n\
         <svg id=\"scene\" xmlns=\"http://www.w3.org/2000/svg\" role=\"img\" \
         aria-label=\"robot animation\" preserveAspectRatio=\"xMidYMid meet\"></svg>\n\
         <div class=\"controls\">\n\
         <button id=\"play\" type=\"button\" aria-pressed=\"false\">Play</button>\n\
         <input id=\"time\" type=\"range\" min=\"0\" max=\"1\" step=\"0.001\" value=\"0\" \
         aria-label=\"time\">\n\
         <select id=\"speed\" aria-label=\"speed\"><option value=\"0.25\">0.25×</option>\
         <option value=\"0.5\">0.5×</option><option value=\"1\" selected>1×</option>\
         <option value=\"2\">2×</option><option value=\"4\">4×</option></select>\n\
         <span id=\"time-label\">t = 0.00 s</span>\n</div>\n\
         <div class=\"legend\">orange: robot · blue: path (solid: travelled) · \
         green: start · red: goal</div>\n\
         </section>\n",
    );
    if let Some(svg) = &plot_svg {
        page.push_str("<section class=\"card traj-card\" id=\"traj\">\n");
        page.push_str(svg);
        page.push_str("\n</section>\n");
    }
    page.push_str("</main>\n");
    page.push_str("<script type=\"application/json\" id=\"prm-data\">");
    page.push_str(&json);
    page.push_str("</script>\n<script>\n");
    page.push_str(PLAYER_JS);
    page.push_str("</script>\n</body>\n</html>\n");
    Ok(page)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::tests::target_subdir;

    /// The 2-link arm example moving through its path, with the trajectory plot.
    fn arm_example() -> HtmlAnimation {
        let scene = crate::render::scene::tests::arm_example();
        let arm = scene.arm.clone().unwrap();
        let mut anim = HtmlAnimation::new(
            scene.bounds,
            RobotDrawing::Arm {
                base: arm.base,
                link_lengths: arm.link_lengths.clone(),
                link_radius: arm.link_radius,
            },
        );
        anim.title = "planar 2-link arm </script> & friends".into();
        anim.obstacles = scene.obstacles.clone();
        anim.start = scene.start;
        anim.goal = scene.goal;
        let mut plot = TrajPlot::new();
        let total = 3.0;
        for i in 0..=60 {
            let t = total * i as f64 / 60.0;
            let s = t / total;
            let p = 10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5);
            let v = (30.0 * s.powi(2) - 60.0 * s.powi(3) + 30.0 * s.powi(4)) / total;
            let a = (60.0 * s - 180.0 * s.powi(2) + 120.0 * s.powi(3)) / (total * total);
            let q = vec![-0.3 + 2.2 * p, 0.4 + 0.8 * p];
            plot.push_sample(t, &q, &[2.2 * v, 0.8 * v], &[2.2 * a, 0.8 * a]);
            anim.push(t, q);
        }
        plot.via_times = vec![0.0, 3.0];
        plot.vmax = Some(vec![1.2]);
        anim.traj = Some(plot);
        anim
    }

    fn point_example() -> HtmlAnimation {
        let scene = crate::render::scene::tests::example();
        let mut anim = HtmlAnimation::new(scene.bounds, RobotDrawing::Point { radius: 0.25 });
        anim.title = "disc robot".into();
        anim.obstacles = scene.obstacles.clone();
        anim.start = scene.start;
        anim.goal = scene.goal;
        anim.path = scene.smooth_path.clone();
        for (i, p) in scene.smooth_path.iter().enumerate() {
            anim.push(i as f64 * 1.5, p.to_vec());
        }
        anim
    }

    /// The parsed JSON of the `prm-data` script element.
    fn embedded(page: &str) -> serde_json::Value {
        let open = "<script type=\"application/json\" id=\"prm-data\">";
        let start = page.find(open).expect("no prm-data tag") + open.len();
        let end = page[start..].find("</script>").expect("unclosed prm-data") + start;
        serde_json::from_str(&page[start..end]).expect("prm-data is not JSON")
    }

    #[test]
    fn page_embeds_the_animated_data() {
        let anim = arm_example();
        let page = render_html(&anim).unwrap();
        let data = embedded(&page);
        let times: Vec<f64> = serde_json::from_value(data["times"].clone()).unwrap();
        let configs: Vec<Vec<f64>> = serde_json::from_value(data["configs"].clone()).unwrap();
        // serde_json's default float parsing may differ in the last bit; browsers read exactly.
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(1.0);
        assert_eq!(times.len(), anim.times.len());
        assert!(times.iter().zip(&anim.times).all(|(&a, &b)| close(a, b)));
        assert_eq!(configs.len(), anim.configs.len());
        for (a, b) in configs.iter().zip(&anim.configs) {
            assert_eq!(a.len(), b.len());
            assert!(
                a.iter().zip(b).all(|(&x, &y)| close(x, y)),
                "{a:?} != {b:?}"
            );
        }
        assert_eq!(data["robot"]["kind"], "arm");
        assert_eq!(data["robot"]["link_lengths"], serde_json::json!([1.0, 0.8]));
        assert_eq!(data["obstacles"].as_array().unwrap().len(), 2);
        assert_eq!(data["obstacles"][0]["kind"], "circle");
        assert_eq!(data["obstacles"][1]["kind"], "box");
        assert_eq!(data["cursor"]["panels"].as_array().unwrap().len(), 3);
        assert_eq!(data["title"], anim.title.as_str());
    }

    #[test]
    fn page_is_self_contained_and_escaped() {
        let page = render_html(&arm_example()).unwrap();
        // The only URL is the SVG namespace name, which is never fetched.
        let urls = page.matches("http://").count() + page.matches("https://").count();
        assert_eq!(urls, page.matches("http://www.w3.org/2000/svg").count());
        for forbidden in [" src=", "<link", "@import", "url("] {
            assert!(
                !page.contains(forbidden),
                "external reference `{forbidden}`"
            );
        }
        // The title cannot close the data script early.
        assert_eq!(page.matches("</script>").count(), 2);
        assert!(page.contains("<title>planar 2-link arm &lt;/script&gt; &amp; friends</title>"));
        assert!(page.contains("id=\"play\"") && page.contains("id=\"time\""));
        assert!(page.contains("<section class=\"card traj-card\" id=\"traj\">\n<svg"));
        assert!(page.contains("#autoplay"));
    }

    #[test]
    fn point_robot_page_has_no_plot() {
        let page = render_html(&point_example()).unwrap();
        let data = embedded(&page);
        assert_eq!(data["robot"]["kind"], "point");
        assert!(data["cursor"].is_null());
        assert!(!page.contains("id=\"traj\""));
    }

    #[test]
    fn bad_animations_are_errors() {
        let mut a = point_example();
        a.configs.pop();
        assert!(matches!(
            render_html(&a),
            Err(RenderError::LengthMismatch { .. })
        ));
        let mut a = point_example();
        a.configs[1][0] = f64::NAN;
        assert!(render_html(&a).is_err());
        let mut a = point_example();
        a.times[2] = 0.1;
        assert!(matches!(
            render_html(&a),
            Err(RenderError::TimeNotIncreasing { index: 2, .. })
        ));
        let mut a = arm_example();
        a.configs[0] = vec![0.0];
        assert!(render_html(&a).is_err());
        // Empty and single-sample animations are fine.
        let mut a = point_example();
        a.times.clear();
        a.configs.clear();
        a.obstacles.push(Shape::circle([f64::NAN, 0.0], 1.0));
        let page = render_html(&a).unwrap();
        assert_eq!(embedded(&page)["obstacles"].as_array().unwrap().len(), 3);
        a.push(0.0, vec![1.0, 1.0]);
        render_html(&a).unwrap();
    }

    /// Always writes example pages into `target/html-smoke/` (cheap) for
    /// `scripts/html-smoke.sh`, which opens them in a headless browser.
    #[test]
    fn write_example() {
        let dir = target_subdir("html-smoke");
        std::fs::write(
            dir.join("example.html"),
            render_html(&arm_example()).unwrap(),
        )
        .unwrap();
        std::fs::write(
            dir.join("point.html"),
            render_html(&point_example()).unwrap(),
        )
        .unwrap();
    }
}
