//! Text rasterisation for bitmaps.
//!
//! plotters 0.3.7's `ab_glyph` text drawing ignores each glyph's left side bearing and rounds
//! the pen position per glyph, which gives visibly uneven letter spacing ("obstac le"). The
//! [`GoodText`] back-end wraps a bitmap back-end and draws text itself with `ab_glyph`
//! (same embedded font, same scale, so layout estimates agree), delegating everything else.

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use plotters::style::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

use super::FONT_BYTES;

/// A drawing back-end that draws text with correct glyph placement.
pub struct GoodText<B> {
    inner: B,
    font: Option<FontRef<'static>>,
}

impl<B: DrawingBackend> GoodText<B> {
    /// Wraps `inner`; if the embedded font cannot be parsed, text falls back to plotters.
    pub fn new(inner: B) -> Self {
        GoodText {
            inner,
            font: FontRef::try_from_slice(FONT_BYTES).ok(),
        }
    }
}

/// Width and line height of `text` at `size` pixels (plotters' scale convention).
fn layout_width(font: &FontRef<'static>, size: f64, text: &str) -> (f32, f32) {
    let scaled = font.as_scaled(PxScale::from(size as f32));
    let mut x = 0.0f32;
    let mut prev = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = prev {
            x += scaled.kern(p, id);
        }
        x += scaled.h_advance(id);
        prev = Some(id);
    }
    (x, scaled.ascent() - scaled.descent())
}

impl<B: DrawingBackend> DrawingBackend for GoodText<B> {
    type ErrorType = B::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        (iw, ih): (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.blit_bitmap(pos, (iw, ih), src)
    }

    fn estimate_text_size<TStyle: BackendTextStyle>(
        &self,
        text: &str,
        style: &TStyle,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        match &self.font {
            Some(font) => {
                let (w, h) = layout_width(font, style.size(), text);
                Ok((w.ceil().max(0.0) as u32, h.ceil().max(0.0) as u32))
            }
            None => self.inner.estimate_text_size(text, style),
        }
    }

    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let Some(font) = self.font.clone() else {
            return self.inner.draw_text(text, style, pos);
        };
        let color = style.color();
        if color.alpha == 0.0 || text.is_empty() {
            return Ok(());
        }
        let size = style.size();
        let scale = PxScale::from(size as f32);
        let scaled = font.as_scaled(scale);
        let (width, height) = layout_width(&font, size, text);
        let anchor = style.anchor();
        let dx = match anchor.h_pos {
            HPos::Left => 0.0,
            HPos::Center => -width / 2.0,
            HPos::Right => -width,
        };
        let dy = match anchor.v_pos {
            VPos::Top => 0.0,
            VPos::Center => -height / 2.0,
            VPos::Bottom => -height,
        };
        let transform = style.transform();
        let (w, h) = self.get_size();
        let mut pen = 0.0f32;
        let mut prev = None;
        let mut pixels: Vec<(i32, i32, f32)> = Vec::new();
        for c in text.chars() {
            let id = scaled.glyph_id(c);
            if let Some(p) = prev {
                pen += scaled.kern(p, id);
            }
            prev = Some(id);
            let glyph = id.with_scale_and_position(scale, point(pen + dx, scaled.ascent() + dy));
            pen += scaled.h_advance(id);
            let Some(outline) = font.outline_glyph(glyph) else {
                continue;
            };
            let bounds = outline.px_bounds();
            outline.draw(|x, y, coverage| {
                if coverage > 0.0 {
                    pixels.push((
                        bounds.min.x as i32 + x as i32,
                        bounds.min.y as i32 + y as i32,
                        coverage.min(1.0),
                    ));
                }
            });
        }
        for (x, y, coverage) in pixels {
            let (x, y) = transform.transform(x, y);
            let (x, y) = (pos.0 + x, pos.1 + y);
            if x >= 0 && y >= 0 && (x as u32) < w && (y as u32) < h {
                self.inner.draw_pixel(
                    (x, y),
                    BackendColor {
                        alpha: color.alpha * coverage as f64,
                        rgb: color.rgb,
                    },
                )?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use plotters::backend::BitMapBackend;
    use plotters::drawing::IntoDrawingArea;
    use plotters::element::Text;
    use plotters::style::text_anchor::Pos;
    use plotters::style::{IntoFont, TextStyle};

    use super::*;

    /// Columns that have any dark pixel, for a label drawn at the left of a 200x40 bitmap.
    fn ink_columns(text: &str) -> Vec<bool> {
        crate::render::ensure_font().unwrap();
        let mut buf = vec![255u8; 200 * 40 * 3];
        {
            let backend = GoodText::new(BitMapBackend::with_buffer(&mut buf, (200, 40)));
            let area = backend.into_drawing_area();
            let style = TextStyle::from(("sans-serif", 20.0).into_font())
                .pos(Pos::new(HPos::Left, VPos::Center));
            area.draw(&Text::new(text.to_string(), (5, 20), style))
                .unwrap();
            area.present().unwrap();
        }
        (0..200)
            .map(|x| (0..40).any(|y| buf[(y * 200 + x) * 3] < 128))
            .collect()
    }

    #[test]
    fn glyphs_keep_their_bearings() {
        // "ll": two thin glyphs with the same bearings must leave the same gap on both sides
        // of the second one as "l" alone has before it; simply: ink starts after x = 5 and
        // the two stems are separated by a blank column.
        let cols = ink_columns("ll");
        let first = cols.iter().position(|&c| c).unwrap();
        assert!(first > 5, "left bearing ignored: ink starts at {first}");
        let stems = cols.windows(2).filter(|w| !w[0] && w[1]).count();
        assert_eq!(stems, 2);
    }

    #[test]
    fn text_is_drawn_and_measured() {
        let cols = ink_columns("Hello");
        let inked = cols.iter().filter(|&&c| c).count();
        assert!(inked > 20);
        let font = FontRef::try_from_slice(FONT_BYTES).unwrap();
        let (w, h) = layout_width(&font, 20.0, "Hello");
        assert!(w > 30.0 && w < 80.0 && h > 15.0, "{w} {h}");
    }
}
