//! A tiny drawing surface in pixel coordinates with two back-ends: a hand-written SVG writer
//! (clean output with classes and groups, easy to test) and a plotters bitmap for PNG.
//!
//! [`Clipped`] wraps any canvas and clips geometry to a rectangle before drawing, so both
//! back-ends clip identically.

use plotters::backend::BitMapBackend;
use plotters::coord::Shift;
use plotters::drawing::DrawingArea;
use plotters::element::{Circle, DashedPathElement, PathElement, Polygon, Text};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, FontTransform, IntoFont, ShapeStyle, TextStyle};

use super::geom::{self, P, Rect};
use super::glyphs::GoodText;
use super::{CSS_FONT_STACK, FONT_FAMILY, RenderError, Rgba, escape_xml};

/// How a shape is painted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Style<'a> {
    /// Fill colour (`None`: not filled).
    pub fill: Option<Rgba>,
    /// Stroke colour (`None`: no outline).
    pub stroke: Option<Rgba>,
    /// Stroke width in pixels.
    pub width: f64,
    /// Dash pattern `[dash, gap]` in pixels.
    pub dash: Option<[f64; 2]>,
    /// SVG class attribute (ignored by bitmaps).
    pub class: Option<&'a str>,
}

impl<'a> Style<'a> {
    /// A filled shape without outline.
    pub fn fill(c: Rgba) -> Self {
        Style {
            fill: Some(c),
            stroke: None,
            width: 0.0,
            dash: None,
            class: None,
        }
    }

    /// An outline only.
    pub fn stroke(c: Rgba, width: f64) -> Self {
        Style {
            fill: None,
            stroke: Some(c),
            width,
            dash: None,
            class: None,
        }
    }

    /// Adds an outline.
    pub fn with_stroke(self, c: Rgba, width: f64) -> Self {
        Style {
            stroke: Some(c),
            width,
            ..self
        }
    }

    /// Adds a dash pattern.
    pub fn dashed(self, dash: f64, gap: f64) -> Self {
        Style {
            dash: Some([dash, gap]),
            ..self
        }
    }

    /// Sets the SVG class.
    pub fn class(self, class: &'a str) -> Self {
        Style {
            class: Some(class),
            ..self
        }
    }
}

/// Horizontal text anchor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    /// Text starts at the point.
    Start,
    /// Text is centred on the point.
    Middle,
    /// Text ends at the point.
    End,
}

/// A text label, vertically centred on its point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Label<'a> {
    /// Font size in pixels.
    pub size: f64,
    /// Colour.
    pub color: Rgba,
    /// Horizontal anchor.
    pub anchor: Anchor,
    /// Rotated 90° counter-clockwise (reads bottom to top).
    pub vertical: bool,
    /// SVG class attribute.
    pub class: Option<&'a str>,
}

impl Label<'_> {
    /// A horizontal label.
    pub fn new(size: f64, color: Rgba, anchor: Anchor) -> Self {
        Label {
            size,
            color,
            anchor,
            vertical: false,
            class: None,
        }
    }
}

/// A drawing surface in pixel coordinates (y down).
pub trait Canvas {
    /// Opens a group (SVG `<g>`) with a class and extra attributes; bitmaps ignore it.
    fn begin_group(&mut self, class: &str, attrs: &[(&str, String)]);
    /// Closes the last group.
    fn end_group(&mut self);
    /// A closed polygon.
    fn polygon(&mut self, points: &[P], style: &Style) -> Result<(), RenderError>;
    /// An open polyline (stroke only).
    fn polyline(&mut self, points: &[P], style: &Style) -> Result<(), RenderError>;
    /// Many segments drawn with one style (one SVG path).
    fn segments(&mut self, segs: &[(P, P)], style: &Style) -> Result<(), RenderError>;
    /// A circle.
    fn circle(&mut self, c: P, r: f64, style: &Style) -> Result<(), RenderError>;
    /// An axis-aligned rectangle.
    fn rect(&mut self, r: Rect, style: &Style) -> Result<(), RenderError>;
    /// A text label.
    fn text(&mut self, at: P, text: &str, label: &Label) -> Result<(), RenderError>;
}

/// Text width and height in pixels, measured with the embedded font (estimated if it fails).
pub fn text_size(text: &str, size: f64) -> (f64, f64) {
    let font = (FONT_FAMILY, size).into_font();
    match font.box_size(text) {
        Ok((w, h)) => (w as f64, h as f64),
        Err(_) => (0.6 * size * text.chars().count() as f64, size),
    }
}

/// Formats a pixel coordinate for SVG (two decimals, trimmed).
fn n(v: f64) -> String {
    let v = if v.is_finite() { v } else { 0.0 };
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// Writes SVG into a string.
#[derive(Debug)]
pub struct SvgCanvas {
    out: String,
    open_groups: usize,
}

impl SvgCanvas {
    /// Starts a document of the given size with a white background.
    pub fn new((w, h): (u32, u32)) -> Self {
        let mut out = String::with_capacity(64 * 1024);
        out.push_str(&format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
             viewBox=\"0 0 {w} {h}\" font-family=\"{}\">\n",
            escape_xml(CSS_FONT_STACK)
        ));
        out.push_str(&format!(
            "<rect class=\"background\" x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" fill=\"#ffffff\"/>\n"
        ));
        SvgCanvas {
            out,
            open_groups: 0,
        }
    }

    /// Closes open groups and the document.
    pub fn finish(mut self) -> String {
        for _ in 0..self.open_groups {
            self.out.push_str("</g>\n");
        }
        self.out.push_str("</svg>\n");
        self.out
    }

    fn style_attrs(style: &Style) -> String {
        let mut s = String::new();
        if let Some(class) = style.class {
            s.push_str(&format!(" class=\"{}\"", escape_xml(class)));
        }
        match style.fill {
            Some(c) => {
                s.push_str(&format!(" fill=\"{}\"", c.css()));
                if c.a < 1.0 {
                    s.push_str(&format!(" fill-opacity=\"{}\"", n(c.a)));
                }
            }
            None => s.push_str(" fill=\"none\""),
        }
        if let Some(c) = style.stroke {
            s.push_str(&format!(
                " stroke=\"{}\" stroke-width=\"{}\" stroke-linejoin=\"round\" stroke-linecap=\"round\"",
                c.css(),
                n(style.width)
            ));
            if c.a < 1.0 {
                s.push_str(&format!(" stroke-opacity=\"{}\"", n(c.a)));
            }
            if let Some([d, g]) = style.dash {
                s.push_str(&format!(" stroke-dasharray=\"{} {}\"", n(d), n(g)));
            }
        }
        s
    }

    fn points(points: &[P]) -> String {
        points
            .iter()
            .map(|p| format!("{},{}", n(p[0]), n(p[1])))
            .collect::<Vec<_>>()
            .join(" ")
    }
}

impl Canvas for SvgCanvas {
    fn begin_group(&mut self, class: &str, attrs: &[(&str, String)]) {
        self.out
            .push_str(&format!("<g class=\"{}\"", escape_xml(class)));
        for (k, v) in attrs {
            self.out.push_str(&format!(" {k}=\"{}\"", escape_xml(v)));
        }
        self.out.push_str(">\n");
        self.open_groups += 1;
    }

    fn end_group(&mut self) {
        if self.open_groups > 0 {
            self.out.push_str("</g>\n");
            self.open_groups -= 1;
        }
    }

    fn polygon(&mut self, points: &[P], style: &Style) -> Result<(), RenderError> {
        if points.len() >= 3 {
            self.out.push_str(&format!(
                "<polygon points=\"{}\"{}/>\n",
                Self::points(points),
                Self::style_attrs(style)
            ));
        }
        Ok(())
    }

    fn polyline(&mut self, points: &[P], style: &Style) -> Result<(), RenderError> {
        if points.len() >= 2 {
            let style = Style {
                fill: None,
                ..*style
            };
            self.out.push_str(&format!(
                "<polyline points=\"{}\"{}/>\n",
                Self::points(points),
                Self::style_attrs(&style)
            ));
        }
        Ok(())
    }

    fn segments(&mut self, segs: &[(P, P)], style: &Style) -> Result<(), RenderError> {
        if segs.is_empty() {
            return Ok(());
        }
        let mut d = String::with_capacity(segs.len() * 28);
        for (a, b) in segs {
            d.push_str(&format!("M{} {}L{} {}", n(a[0]), n(a[1]), n(b[0]), n(b[1])));
        }
        let style = Style {
            fill: None,
            ..*style
        };
        self.out
            .push_str(&format!("<path d=\"{d}\"{}/>\n", Self::style_attrs(&style)));
        Ok(())
    }

    fn circle(&mut self, c: P, r: f64, style: &Style) -> Result<(), RenderError> {
        self.out.push_str(&format!(
            "<circle cx=\"{}\" cy=\"{}\" r=\"{}\"{}/>\n",
            n(c[0]),
            n(c[1]),
            n(r),
            Self::style_attrs(style)
        ));
        Ok(())
    }

    fn rect(&mut self, r: Rect, style: &Style) -> Result<(), RenderError> {
        self.out.push_str(&format!(
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"{}/>\n",
            n(r.x0),
            n(r.y0),
            n(r.width()),
            n(r.height()),
            Self::style_attrs(style)
        ));
        Ok(())
    }

    fn text(&mut self, at: P, text: &str, label: &Label) -> Result<(), RenderError> {
        let anchor = match label.anchor {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        };
        let class = label
            .class
            .map(|c| format!(" class=\"{}\"", escape_xml(c)))
            .unwrap_or_default();
        let rotate = if label.vertical {
            format!(" transform=\"rotate(-90 {} {})\"", n(at[0]), n(at[1]))
        } else {
            String::new()
        };
        let opacity = if label.color.a < 1.0 {
            format!(" fill-opacity=\"{}\"", n(label.color.a))
        } else {
            String::new()
        };
        self.out.push_str(&format!(
            "<text{class} x=\"{}\" y=\"{}\" dy=\"0.35em\" font-size=\"{}\" fill=\"{}\"{opacity} text-anchor=\"{anchor}\"{rotate}>{}</text>\n",
            n(at[0]),
            n(at[1]),
            n(label.size),
            label.color.css(),
            escape_xml(text)
        ));
        Ok(())
    }
}

/// Draws into an RGB buffer through plotters' bitmap back-end.
pub struct BitmapCanvas<'a> {
    area: DrawingArea<GoodText<BitMapBackend<'a>>, Shift>,
}

impl<'a> BitmapCanvas<'a> {
    /// A canvas over `buf` (`w * h * 3` bytes), filled white.
    pub fn new(buf: &'a mut [u8], size: (u32, u32)) -> Result<Self, RenderError> {
        let expected = size.0 as usize * size.1 as usize * 3;
        if buf.len() != expected {
            return Err(RenderError::LengthMismatch {
                what: "bitmap buffer".into(),
                expected,
                found: buf.len(),
            });
        }
        let backend = GoodText::new(BitMapBackend::with_buffer(buf, size));
        let area = DrawingArea::from(backend);
        area.fill(&plotters::style::WHITE)
            .map_err(RenderError::backend)?;
        Ok(BitmapCanvas { area })
    }

    /// Flushes drawing into the buffer.
    pub fn finish(self) -> Result<(), RenderError> {
        self.area.present().map_err(RenderError::backend)
    }

    fn px(p: P) -> (i32, i32) {
        (
            p[0].round().clamp(-1e6, 1e6) as i32,
            p[1].round().clamp(-1e6, 1e6) as i32,
        )
    }

    fn stroke_style(c: Rgba, width: f64) -> ShapeStyle {
        ShapeStyle {
            color: c.plotters(),
            filled: false,
            stroke_width: width.round().max(1.0) as u32,
        }
    }

    fn stroke_path(&mut self, points: &[P], style: &Style) -> Result<(), RenderError> {
        let Some(c) = style.stroke else {
            return Ok(());
        };
        if points.len() < 2 {
            return Ok(());
        }
        let pts: Vec<(i32, i32)> = points.iter().map(|&p| Self::px(p)).collect();
        let ss = Self::stroke_style(c, style.width);
        if let Some([d, g]) = style.dash {
            return self
                .area
                .draw(&DashedPathElement::new(
                    pts,
                    d.round().max(1.0) as i32,
                    g.round().max(1.0) as i32,
                    ss,
                ))
                .map_err(RenderError::backend);
        }
        self.area
            .draw(&PathElement::new(pts.clone(), ss))
            .map_err(RenderError::backend)?;
        // plotters' 1-pixel lines can leave out a segment's last pixel, which shows as a
        // dotted outline where many short segments meet: plot the vertices too.
        if ss.stroke_width == 1 {
            for p in pts {
                self.area
                    .draw_pixel(p, &ss.color)
                    .map_err(RenderError::backend)?;
            }
        }
        Ok(())
    }
}

impl Canvas for BitmapCanvas<'_> {
    fn begin_group(&mut self, _class: &str, _attrs: &[(&str, String)]) {}

    fn end_group(&mut self) {}

    fn polygon(&mut self, points: &[P], style: &Style) -> Result<(), RenderError> {
        if points.len() < 3 {
            return Ok(());
        }
        if let Some(f) = style.fill {
            let pts: Vec<(i32, i32)> = points.iter().map(|&p| Self::px(p)).collect();
            self.area
                .draw(&Polygon::new(pts, f.plotters()))
                .map_err(RenderError::backend)?;
        }
        let mut closed = points.to_vec();
        closed.push(points[0]);
        self.stroke_path(&closed, style)
    }

    fn polyline(&mut self, points: &[P], style: &Style) -> Result<(), RenderError> {
        self.stroke_path(points, style)
    }

    fn segments(&mut self, segs: &[(P, P)], style: &Style) -> Result<(), RenderError> {
        for (a, b) in segs {
            self.stroke_path(&[*a, *b], style)?;
        }
        Ok(())
    }

    fn circle(&mut self, c: P, r: f64, style: &Style) -> Result<(), RenderError> {
        if r >= 6.0 {
            // Large circles: a polygon gives a smoother outline than the integer circle.
            let poly = geom::circle_polygon(c, r, (r * 1.5).clamp(24.0, 180.0) as usize);
            return self.polygon(&poly, style);
        }
        let ri = r.round().max(1.0) as i32;
        if let Some(f) = style.fill {
            self.area
                .draw(&Circle::new(Self::px(c), ri, f.plotters().filled()))
                .map_err(RenderError::backend)?;
        }
        if let Some(s) = style.stroke {
            self.area
                .draw(&Circle::new(
                    Self::px(c),
                    ri,
                    Self::stroke_style(s, style.width),
                ))
                .map_err(RenderError::backend)?;
        }
        Ok(())
    }

    fn rect(&mut self, r: Rect, style: &Style) -> Result<(), RenderError> {
        self.polygon(&r.corners(), style)
    }

    fn text(&mut self, at: P, text: &str, label: &Label) -> Result<(), RenderError> {
        let h = match label.anchor {
            Anchor::Start => HPos::Left,
            Anchor::Middle => HPos::Center,
            Anchor::End => HPos::Right,
        };
        let mut font = (FONT_FAMILY, label.size).into_font();
        if label.vertical {
            font = font.transform(FontTransform::Rotate270);
        }
        let color = label.color.plotters();
        let style = TextStyle::from(font)
            .color(&color)
            .pos(Pos::new(h, VPos::Center));
        self.area
            .draw(&Text::new(text.to_string(), Self::px(at), style))
            .map_err(RenderError::backend)
    }
}

/// Clips geometry to a rectangle before handing it to a canvas.
pub struct Clipped<'c> {
    /// The canvas drawn on.
    pub canvas: &'c mut dyn Canvas,
    /// The clip rectangle.
    pub clip: Rect,
}

impl Clipped<'_> {
    /// A clipped polygon (dropped when nothing is left).
    pub fn polygon(&mut self, points: &[P], style: &Style) -> Result<(), RenderError> {
        let poly = geom::clip_polygon(points, &self.clip);
        self.canvas.polygon(&poly, style)
    }

    /// A clipped polyline (split into pieces where it leaves the rectangle).
    pub fn polyline(&mut self, points: &[P], style: &Style) -> Result<(), RenderError> {
        for piece in geom::clip_polyline(points, &self.clip) {
            self.canvas.polyline(&piece, style)?;
        }
        Ok(())
    }

    /// Clipped segments (always one call, so SVG gets one path, possibly empty).
    pub fn segments(&mut self, segs: &[(P, P)], style: &Style) -> Result<(), RenderError> {
        let clipped: Vec<(P, P)> = segs
            .iter()
            .filter_map(|&(a, b)| geom::clip_segment(a, b, &self.clip))
            .collect();
        self.canvas.segments(&clipped, style)
    }

    /// A clipped circle: drawn whole when inside, as a clipped polygon when it crosses the
    /// border, dropped when outside or not finite.
    pub fn circle(&mut self, c: P, r: f64, style: &Style) -> Result<(), RenderError> {
        if !geom::finite(c) || !r.is_finite() || r < 0.0 {
            return Ok(());
        }
        let k = &self.clip;
        let inside = c[0] - r >= k.x0 && c[0] + r <= k.x1 && c[1] - r >= k.y0 && c[1] + r <= k.y1;
        if inside {
            return self.canvas.circle(c, r, style);
        }
        let outside = c[0] + r < k.x0 || c[0] - r > k.x1 || c[1] + r < k.y0 || c[1] - r > k.y1;
        if outside {
            return Ok(());
        }
        let n = (r * 1.5).clamp(24.0, 360.0) as usize;
        self.polygon(&geom::circle_polygon(c, r, n), style)
    }

    /// A clipped rectangle.
    pub fn rect(&mut self, r: Rect, style: &Style) -> Result<(), RenderError> {
        let x0 = r.x0.max(self.clip.x0);
        let y0 = r.y0.max(self.clip.y0);
        let x1 = r.x1.min(self.clip.x1);
        let y1 = r.y1.min(self.clip.y1);
        if x1 > x0 && y1 > y0 && [x0, y0, x1, y1].iter().all(|v| v.is_finite()) {
            self.canvas.rect(Rect::new(x0, y0, x1, y1), style)
        } else {
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svg_canvas_writes_classes_and_closes_groups() {
        let mut c = SvgCanvas::new((100, 50));
        c.begin_group("layer", &[("data-k", "1".into())]);
        c.circle(
            [10.0, 10.0],
            3.0,
            &Style::fill(Rgba::hex(0xff0000)).class("dot"),
        )
        .unwrap();
        c.text(
            [5.0, 5.0],
            "a<b",
            &Label::new(12.0, Rgba::hex(0), Anchor::Start),
        )
        .unwrap();
        let svg = c.finish();
        assert!(svg.contains("<g class=\"layer\" data-k=\"1\">"));
        assert!(svg.contains("class=\"dot\" fill=\"#ff0000\""));
        assert!(svg.contains(">a&lt;b</text>"));
        assert_eq!(svg.matches("<g ").count(), svg.matches("</g>").count());
    }

    #[test]
    fn bitmap_canvas_rejects_wrong_buffer() {
        let mut buf = vec![0u8; 10];
        assert!(BitmapCanvas::new(&mut buf, (4, 4)).is_err());
    }

    #[test]
    fn clipped_circle_is_dropped_or_cut() {
        let mut c = SvgCanvas::new((100, 100));
        let mut k = Clipped {
            canvas: &mut c,
            clip: Rect::new(0.0, 0.0, 100.0, 100.0),
        };
        let s = Style::fill(Rgba::hex(0));
        k.circle([500.0, 500.0], 5.0, &s).unwrap();
        k.circle([f64::NAN, 5.0], 5.0, &s).unwrap();
        k.circle([0.0, 50.0], 10.0, &s).unwrap();
        let svg = c.finish();
        assert_eq!(svg.matches("<circle").count(), 0);
        assert_eq!(svg.matches("<polygon").count(), 1);
    }

    #[test]
    fn text_is_measured() {
        crate::render::ensure_font().unwrap();
        let (w1, _) = text_size("ab", 14.0);
        let (w2, _) = text_size("abcdef", 14.0);
        assert!(w2 > w1 && w1 > 0.0);
    }
}
