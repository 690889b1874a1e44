//! Pictures: scene drawings, trajectory plots and a self-contained HTML animation.
//!
//! The module draws from its own plain drawing model (structs of `f64`, `Vec` and `String`), so it
//! does not depend on the planner, scene or trajectory types; small adapters in the CLI fill it.
//!
//! Entry points:
//! - [`scene::render_scene`] draws a [`scene::SceneDrawing`] (obstacles, bounds, start and goal,
//!   roadmap coloured by connected component, raw and smoothed paths, a planar arm, an optional
//!   configuration-space panel [`cspace::CSpaceDrawing`], a legend and a scale bar);
//! - [`traj::render_traj`] draws a [`traj::TrajPlot`] (position, velocity and acceleration
//!   against time, one line per joint, via points and limits);
//! - [`html::render_html`] writes one self-contained HTML page from an [`html::HtmlAnimation`];
//! - [`Format::from_path`] picks SVG or PNG from an output file name and [`parse_size`] reads
//!   the `--size WxH` option.
//!
//! Internals: [`canvas`] (SVG writer and plotters bitmap behind one trait, geometric clipping),
//! [`geom`] (views, clipping), [`glyphs`] (a bitmap back-end wrapper that places glyphs
//! correctly, working around plotters 0.3.7's `ab_glyph` spacing).
//!
//! Rendering functions return bytes; writing files is the caller's job. Nothing here panics on
//! user data: bad input is a [`RenderError`], and non-finite coordinates are skipped.

pub mod canvas;
pub mod cspace;
pub mod geom;
pub mod glyphs;
pub mod html;
pub mod scene;
pub mod traj;

use std::path::Path;
use std::sync::OnceLock;

use plotters::style::FontStyle;

/// The embedded font (DejaVu Sans), registered with plotters as `sans-serif`.
const FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// The font family name used by every picture.
pub(crate) const FONT_FAMILY: &str = "sans-serif";

/// The CSS font stack written into SVG and HTML output.
pub(crate) const CSS_FONT_STACK: &str = "'DejaVu Sans', Verdana, Arial, sans-serif";

/// The smallest accepted picture side in pixels.
pub const MIN_SIDE: u32 = 16;

/// The largest accepted picture side in pixels.
pub const MAX_SIDE: u32 = 8192;

/// The default size of a scene picture with one panel, in pixels.
pub const DEFAULT_SCENE_SIZE: (u32, u32) = (800, 800);

/// The default size of a scene picture with a configuration-space panel, in pixels.
pub const DEFAULT_SCENE_WITH_CSPACE_SIZE: (u32, u32) = (1400, 760);

/// The default size of a trajectory plot, in pixels.
pub const DEFAULT_TRAJ_SIZE: (u32, u32) = (900, 700);

/// Why a picture could not be drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// The output file name has an extension we cannot draw.
    #[error("{}", if extension.is_empty() {
        "a picture's file name must end in `.svg` or `.png`, and this one has no extension".to_string()
    } else {
        format!("unsupported picture extension `{extension}` (expected `.svg` or `.png`)")
    })]
    UnsupportedExtension {
        /// The extension found (empty when there was none).
        extension: String,
    },
    /// The requested picture size is outside the accepted range.
    #[error("picture size {width}x{height} is outside {min}..={max} pixels per side")]
    InvalidSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// Smallest accepted side.
        min: u32,
        /// Largest accepted side.
        max: u32,
    },
    /// A rectangle (scene bounds, C-space ranges) is not finite or has min > max.
    #[error("{what} must be finite with min <= max, found {min:?}..{max:?}")]
    InvalidBounds {
        /// Which rectangle.
        what: &'static str,
        /// Its lower corner.
        min: [f64; 2],
        /// Its upper corner.
        max: [f64; 2],
    },
    /// A roadmap edge names a node that does not exist.
    #[error("{what} edge {edge} refers to node {node}, but there are only {nodes} nodes")]
    EdgeOutOfRange {
        /// Which roadmap (workspace or C-space).
        what: &'static str,
        /// Index of the edge.
        edge: usize,
        /// The missing node.
        node: usize,
        /// Number of nodes.
        nodes: usize,
    },
    /// Two lists that must have the same length do not.
    #[error("{what} has {found} entries, expected {expected}")]
    LengthMismatch {
        /// Which list.
        what: String,
        /// Expected length.
        expected: usize,
        /// Length found.
        found: usize,
    },
    /// A value that must be finite (or positive) is not.
    #[error("{what} must be {requirement}, found {value}")]
    InvalidValue {
        /// Which value.
        what: String,
        /// What it must be (e.g. "finite", "non-negative").
        requirement: &'static str,
        /// The value found.
        value: f64,
    },
    /// Times of a trajectory or animation go backwards.
    #[error("{what} time {index} ({value}) is before the previous time {previous}")]
    TimeNotIncreasing {
        /// Which time list.
        what: &'static str,
        /// Index of the offending sample.
        index: usize,
        /// Its time.
        value: f64,
        /// The previous time.
        previous: f64,
    },
    /// The embedded font could not be registered.
    #[error("the embedded font could not be loaded")]
    Font,
    /// The drawing back-end failed.
    #[error("drawing failed: {message}")]
    Backend {
        /// The back-end's message.
        message: String,
    },
}

impl RenderError {
    /// Wraps any back-end error.
    pub(crate) fn backend(err: impl std::fmt::Display) -> Self {
        RenderError::Backend {
            message: err.to_string(),
        }
    }
}

/// The picture format, chosen by the output file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics (`.svg`).
    Svg,
    /// Portable network graphics (`.png`).
    Png,
}

impl Format {
    /// Picks the format from a file name's extension (case-insensitive `.svg` or `.png`).
    ///
    /// # Errors
    /// [`RenderError::UnsupportedExtension`] naming the extension for anything else.
    pub fn from_path(path: &Path) -> Result<Self, RenderError> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().into_owned())
            .unwrap_or_default();
        match ext.to_ascii_lowercase().as_str() {
            "svg" => Ok(Format::Svg),
            "png" => Ok(Format::Png),
            _ => Err(RenderError::UnsupportedExtension { extension: ext }),
        }
    }
}

/// Parses a `WxH` picture size such as `800x600` (also `800X600`), each side in
/// [`MIN_SIDE`]`..=`[`MAX_SIDE`].
///
/// # Errors
/// A one-sentence lowercase message naming the bad text.
pub fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let trimmed = text.trim();
    let Some((w, h)) = trimmed.split_once(['x', 'X']) else {
        return Err(format!(
            "size `{text}` is not of the form WIDTHxHEIGHT, e.g. 800x600"
        ));
    };
    let side = |s: &str, name: &str| -> Result<u32, String> {
        let v: u32 = s
            .trim()
            .parse()
            .map_err(|_| format!("size `{text}` has a {name} `{s}` that is not a whole number"))?;
        if !(MIN_SIDE..=MAX_SIDE).contains(&v) {
            return Err(format!(
                "size `{text}` has a {name} of {v}, outside {MIN_SIDE}..={MAX_SIDE} pixels"
            ));
        }
        Ok(v)
    };
    Ok((side(w, "width")?, side(h, "height")?))
}

/// Checks a requested picture size against [`MIN_SIDE`]..=[`MAX_SIDE`].
pub(crate) fn check_size((width, height): (u32, u32)) -> Result<(), RenderError> {
    let ok = |v: u32| (MIN_SIDE..=MAX_SIDE).contains(&v);
    if ok(width) && ok(height) {
        Ok(())
    } else {
        Err(RenderError::InvalidSize {
            width,
            height,
            min: MIN_SIDE,
            max: MAX_SIDE,
        })
    }
}

/// Registers the embedded font with plotters once per process.
pub(crate) fn ensure_font() -> Result<(), RenderError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok { Ok(()) } else { Err(RenderError::Font) }
}

/// Encodes a tightly packed RGB8 buffer as PNG bytes, in memory.
pub(crate) fn encode_png(rgb: &[u8], (width, height): (u32, u32)) -> Result<Vec<u8>, RenderError> {
    use image::ImageEncoder;
    let mut out = Vec::new();
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    PngEncoder::new_with_quality(&mut out, CompressionType::Best, FilterType::Adaptive)
        .write_image(rgb, width, height, image::ColorType::Rgb8)
        .map_err(RenderError::backend)?;
    Ok(out)
}

/// An sRGB colour with opacity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rgba {
    /// Red, 0..=255.
    pub r: u8,
    /// Green, 0..=255.
    pub g: u8,
    /// Blue, 0..=255.
    pub b: u8,
    /// Opacity, 0.0..=1.0.
    pub a: f64,
}

impl Rgba {
    /// An opaque colour from `0xRRGGBB`.
    pub const fn hex(rgb: u32) -> Self {
        Rgba {
            r: ((rgb >> 16) & 0xff) as u8,
            g: ((rgb >> 8) & 0xff) as u8,
            b: (rgb & 0xff) as u8,
            a: 1.0,
        }
    }

    /// The same colour with another opacity.
    pub const fn alpha(self, a: f64) -> Self {
        Rgba { a, ..self }
    }

    /// `#rrggbb` (opacity is written separately in SVG).
    pub fn css(&self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.r, self.g, self.b)
    }

    /// The plotters colour.
    pub(crate) fn plotters(&self) -> plotters::style::RGBAColor {
        plotters::style::RGBAColor(self.r, self.g, self.b, self.a)
    }
}

/// Colours shared by every picture.
pub mod palette {
    use super::Rgba;

    /// Page background.
    pub const BACKGROUND: Rgba = Rgba::hex(0xffffff);
    /// Text and frames.
    pub const INK: Rgba = Rgba::hex(0x1f2937);
    /// Secondary text (notes, tick labels).
    pub const MUTED: Rgba = Rgba::hex(0x6b7280);
    /// Inside of the scene bounds.
    pub const FREE: Rgba = Rgba::hex(0xfbfbfd);
    /// Obstacle fill.
    pub const OBSTACLE: Rgba = Rgba::hex(0x6b7280);
    /// Obstacle outline.
    pub const OBSTACLE_EDGE: Rgba = Rgba::hex(0x374151);
    /// The largest roadmap component: a calm light grey-blue.
    pub const LARGEST_COMPONENT: Rgba = Rgba::hex(0x9fb3c8);
    /// Edges of a lazy roadmap that are not checked yet (drawn thin and dashed).
    pub const UNCHECKED_EDGE: Rgba = Rgba::hex(0xc9b99a);
    /// Raw (unsmoothed) path.
    pub const RAW_PATH: Rgba = Rgba::hex(0xf28e2b);
    /// Smoothed path.
    pub const SMOOTH_PATH: Rgba = Rgba::hex(0x1d4ed8);
    /// Start marker and start pose.
    pub const START: Rgba = Rgba::hex(0x16a34a);
    /// Goal marker and goal pose.
    pub const GOAL: Rgba = Rgba::hex(0xdc2626);
    /// Intermediate arm poses.
    pub const POSE: Rgba = Rgba::hex(0x475569);

    /// Colours for the smaller roadmap components, in order of decreasing size.
    const OTHERS: [u32; 8] = [
        0x9467bd, 0x8c564b, 0xe377c2, 0x17becf, 0xbcbd22, 0x2ca02c, 0xd62728, 0x7f7f7f,
    ];

    /// The colour of the component of rank `rank` (0 = largest).
    ///
    /// Rank 0 is [`LARGEST_COMPONENT`], ranks 1..=8 a fixed palette, then hues spread by the
    /// golden angle.
    pub fn component(rank: usize) -> Rgba {
        match rank {
            0 => LARGEST_COMPONENT,
            r if r <= OTHERS.len() => Rgba::hex(OTHERS[r - 1]),
            r => hsl(((r as f64) * 137.508) % 360.0, 0.65, 0.45),
        }
    }

    /// Colours for trajectory joints.
    const JOINTS: [u32; 10] = [
        0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd, 0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22,
        0x17becf,
    ];

    /// The colour of joint `i` in trajectory plots.
    pub fn joint(i: usize) -> Rgba {
        match JOINTS.get(i) {
            Some(&c) => Rgba::hex(c),
            None => hsl(((i as f64) * 137.508) % 360.0, 0.7, 0.42),
        }
    }

    /// An opaque colour from hue (degrees), saturation and lightness (0..=1).
    pub fn hsl(h: f64, s: f64, l: f64) -> Rgba {
        let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
        let hp = (h.rem_euclid(360.0)) / 60.0;
        let x = c * (1.0 - (hp % 2.0 - 1.0).abs());
        let (r, g, b) = match hp as u32 {
            0 => (c, x, 0.0),
            1 => (x, c, 0.0),
            2 => (0.0, c, x),
            3 => (0.0, x, c),
            4 => (x, 0.0, c),
            _ => (c, 0.0, x),
        };
        let m = l - c / 2.0;
        let to = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
        Rgba {
            r: to(r),
            g: to(g),
            b: to(b),
            a: 1.0,
        }
    }
}

/// Escapes text for XML/HTML content and attribute values.
pub(crate) fn escape_xml(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c if (c as u32) < 0x20 && c != '\n' && c != '\t' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// A "nice" number close to `x` (1, 2 or 5 times a power of ten), not larger than `x`.
pub(crate) fn nice_floor(x: f64) -> f64 {
    if !x.is_finite() || x <= 0.0 {
        return 1.0;
    }
    let exp = x.log10().floor();
    let base = 10f64.powf(exp);
    let f = x / base;
    let n = if f >= 5.0 {
        5.0
    } else if f >= 2.0 {
        2.0
    } else {
        1.0
    };
    n * base
}

/// Formats a number compactly for labels (no trailing zeros, at most 4 significant digits).
pub(crate) fn fmt_num(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.2e}");
    }
    let decimals = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_from_extension() {
        assert_eq!(Format::from_path(Path::new("a/b.svg")), Ok(Format::Svg));
        assert_eq!(Format::from_path(Path::new("B.PNG")), Ok(Format::Png));
        let err = Format::from_path(Path::new("x.jpg")).unwrap_err();
        assert_eq!(
            err,
            RenderError::UnsupportedExtension {
                extension: "jpg".into()
            }
        );
        assert!(err.to_string().contains("`jpg`"));
        let none = Format::from_path(Path::new("noext")).unwrap_err();
        assert!(none.to_string().contains("has no extension"), "{none}");
    }

    #[test]
    fn size_parser() {
        assert_eq!(parse_size("800x600"), Ok((800, 600)));
        assert_eq!(parse_size(" 16X8192 "), Ok((16, 8192)));
        for bad in [
            "800", "x600", "800x", "0x600", "15x600", "800x8193", "8e2x600", "-1x5", "",
        ] {
            let msg = parse_size(bad).unwrap_err();
            assert!(msg.starts_with("size `"), "{bad}: {msg}");
            assert!(!msg.ends_with('.'), "{msg}");
        }
    }

    #[test]
    fn size_check_rejects_zero() {
        assert!(check_size((0, 10)).is_err());
        assert!(check_size((800, 800)).is_ok());
    }

    #[test]
    fn font_registers() {
        ensure_font().unwrap();
        ensure_font().unwrap();
    }

    #[test]
    fn nice_numbers_and_labels() {
        assert_eq!(nice_floor(7.3), 5.0);
        assert_eq!(nice_floor(0.031), 0.02);
        assert_eq!(nice_floor(1.0), 1.0);
        assert_eq!(nice_floor(f64::NAN), 1.0);
        assert_eq!(fmt_num(0.5), "0.5");
        assert_eq!(fmt_num(2.0), "2");
        assert_eq!(fmt_num(-1.25), "-1.25");
        assert_eq!(fmt_num(1.23456), "1.235");
    }

    #[test]
    fn component_colours_are_distinct() {
        let colours: Vec<String> = (0..30).map(|r| palette::component(r).css()).collect();
        for i in 0..colours.len() {
            for j in 0..i {
                assert_ne!(colours[i], colours[j], "ranks {i} and {j}");
            }
        }
    }

    /// `target/<sub>` of this workspace (or of `CARGO_TARGET_DIR`), created.
    pub(crate) fn target_subdir(sub: &str) -> std::path::PathBuf {
        let target = std::env::var_os("CARGO_TARGET_DIR")
            .map(std::path::PathBuf::from)
            .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target"));
        let dir = target.join(sub);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// Writes example pictures into `target/render-examples/` for people to look at.
    #[test]
    fn write_examples() {
        let dir = target_subdir("render-examples");
        let scene = scene::tests::example();
        let size = scene.default_size();
        for (name, format) in [("scene.svg", Format::Svg), ("scene.png", Format::Png)] {
            let bytes = scene::render_scene(&scene, format, size).unwrap();
            std::fs::write(dir.join(name), bytes).unwrap();
        }
        let arm = scene::tests::arm_example();
        let bytes = scene::render_scene(&arm, Format::Png, arm.default_size()).unwrap();
        std::fs::write(dir.join("arm.png"), bytes).unwrap();
        let cs = cspace::tests::example();
        let bytes = scene::render_scene(&cs, Format::Png, cs.default_size()).unwrap();
        std::fs::write(dir.join("cspace.png"), bytes).unwrap();
        let p = scene::Projection::XZ;
        let mut proj = scene::SceneDrawing::new(p.bounds([[0.0, 0.0, 0.0], [4.0, 5.0, 3.0]]))
            .with_projection(p);
        proj.title = "point robot in 3-D".into();
        proj.obstacles = vec![
            p.aabb([1.0, 1.0, 0.5], [2.0, 4.0, 2.0]),
            p.sphere([3.0, 2.0, 2.0], 0.5),
        ];
        proj.start = Some(p.point([0.5, 0.5, 0.5]));
        proj.goal = Some(p.point([3.5, 4.5, 2.6]));
        proj.smooth_path = p.path(&[[0.5, 0.5, 0.5], [2.5, 2.5, 2.5], [3.5, 4.5, 2.6]]);
        let bytes = scene::render_scene(&proj, Format::Png, (800, 600)).unwrap();
        std::fs::write(dir.join("projection.png"), bytes).unwrap();
        let traj = traj::tests::example();
        for (name, format) in [("traj.svg", Format::Svg), ("traj.png", Format::Png)] {
            let bytes = traj::render_traj(&traj, format, DEFAULT_TRAJ_SIZE).unwrap();
            std::fs::write(dir.join(name), bytes).unwrap();
        }
    }

    #[test]
    fn xml_escaping() {
        assert_eq!(escape_xml("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    }
}
