//! An RGB raster with the few primitives the picture needs: filled rectangles, thick lines,
//! circles and text, and PNG output.

use std::io::Write;

use super::font;

/// An sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// White.
    pub const WHITE: Rgb = Rgb(255, 255, 255);
    /// Black.
    pub const BLACK: Rgb = Rgb(0, 0, 0);
    /// Mid grey.
    pub const GREY: Rgb = Rgb(128, 128, 128);

    /// `self` blended over `under` with opacity `alpha` (0…1).
    pub fn over(self, under: Rgb, alpha: f32) -> Rgb {
        let a = alpha.clamp(0.0, 1.0);
        let mix = |f: u8, b: u8| (f32::from(f) * a + f32::from(b) * (1.0 - a)).round() as u8;
        Rgb(
            mix(self.0, under.0),
            mix(self.1, under.1),
            mix(self.2, under.2),
        )
    }
}

/// A pixel buffer, row-major, origin top-left.
#[derive(Clone, Debug)]
pub struct Canvas {
    width: u32,
    height: u32,
    pixels: Vec<Rgb>,
    /// Drawing is limited to [x0, x1) × [y0, y1) while set.
    clip: Option<(i64, i64, i64, i64)>,
}

impl Canvas {
    /// A canvas filled with `background`.
    pub fn new(width: u32, height: u32, background: Rgb) -> Self {
        Self {
            width,
            height,
            pixels: vec![background; width as usize * height as usize],
            clip: None,
        }
    }
    /// Width, pixels.
    pub fn width(&self) -> u32 {
        self.width
    }
    /// Height, pixels.
    pub fn height(&self) -> u32 {
        self.height
    }
    /// The pixel at (x, y), `None` outside.
    pub fn get(&self, x: i64, y: i64) -> Option<Rgb> {
        if x < 0 || y < 0 || x >= i64::from(self.width) || y >= i64::from(self.height) {
            return None;
        }
        Some(self.pixels[y as usize * self.width as usize + x as usize])
    }

    /// Limits drawing to [x0, x1) × [y0, y1) (`None`: the whole canvas), so a panel's
    /// contents never spill over its frame.
    pub fn set_clip(&mut self, clip: Option<(i64, i64, i64, i64)>) {
        self.clip = clip;
    }

    fn index(&self, x: i64, y: i64) -> Option<usize> {
        if x < 0 || y < 0 || x >= i64::from(self.width) || y >= i64::from(self.height) {
            return None;
        }
        if let Some((x0, y0, x1, y1)) = self.clip {
            if x < x0 || y < y0 || x >= x1 || y >= y1 {
                return None;
            }
        }
        Some(y as usize * self.width as usize + x as usize)
    }

    /// Sets one pixel; outside the canvas it is clipped.
    pub fn set(&mut self, x: i64, y: i64, c: Rgb) {
        if let Some(i) = self.index(x, y) {
            self.pixels[i] = c;
        }
    }

    /// Blends one pixel.
    pub fn blend(&mut self, x: i64, y: i64, c: Rgb, alpha: f32) {
        if let Some(i) = self.index(x, y) {
            self.pixels[i] = c.over(self.pixels[i], alpha);
        }
    }

    /// Fills the rectangle [x0, x1) × [y0, y1).
    pub fn fill_rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, c: Rgb) {
        for y in y0.max(0)..y1.min(i64::from(self.height)) {
            for x in x0.max(0)..x1.min(i64::from(self.width)) {
                self.set(x, y, c);
            }
        }
    }

    /// Outlines the rectangle [x0, x1] × [y0, y1].
    pub fn rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, c: Rgb) {
        self.line(x0 as f32, y0 as f32, x1 as f32, y0 as f32, 1.0, c);
        self.line(x1 as f32, y0 as f32, x1 as f32, y1 as f32, 1.0, c);
        self.line(x1 as f32, y1 as f32, x0 as f32, y1 as f32, 1.0, c);
        self.line(x0 as f32, y1 as f32, x0 as f32, y0 as f32, 1.0, c);
    }

    /// A line of `width` pixels, drawn as a row of discs so joints of a polyline are round.
    pub fn line(&mut self, x0: f32, y0: f32, x1: f32, y1: f32, width: f32, c: Rgb) {
        if !(x0.is_finite() && y0.is_finite() && x1.is_finite() && y1.is_finite()) {
            return;
        }
        let len = ((x1 - x0).powi(2) + (y1 - y0).powi(2)).sqrt();
        // Lines far outside the canvas (a path point at 1e6 m) would take forever to walk.
        let limit = 4.0 * (self.width + self.height) as f32;
        if len > limit {
            return;
        }
        let steps = len.ceil().max(1.0) as u32;
        let r = (width / 2.0).max(0.5);
        for i in 0..=steps {
            let t = i as f32 / steps as f32;
            self.disc(x0 + (x1 - x0) * t, y0 + (y1 - y0) * t, r, c);
        }
    }

    /// A dashed line: `dash` pixels on, `dash` off.
    pub fn dashed(&mut self, x0: f32, y0: f32, x1: f32, y1: f32, dash: f32, c: Rgb) {
        let len = ((x1 - x0).powi(2) + (y1 - y0).powi(2)).sqrt();
        if !len.is_finite() || len > 4.0 * (self.width + self.height) as f32 {
            return;
        }
        let n = (len / dash).ceil().max(1.0) as u32;
        for i in (0..n).step_by(2) {
            let a = i as f32 / n as f32;
            let b = ((i + 1) as f32 / n as f32).min(1.0);
            self.line(
                x0 + (x1 - x0) * a,
                y0 + (y1 - y0) * a,
                x0 + (x1 - x0) * b,
                y0 + (y1 - y0) * b,
                1.0,
                c,
            );
        }
    }

    /// A filled disc of radius `r` centred at (cx, cy).
    pub fn disc(&mut self, cx: f32, cy: f32, r: f32, c: Rgb) {
        let (x0, x1) = ((cx - r).floor() as i64, (cx + r).ceil() as i64);
        let (y0, y1) = ((cy - r).floor() as i64, (cy + r).ceil() as i64);
        for y in y0..=y1 {
            for x in x0..=x1 {
                let (dx, dy) = (x as f32 - cx, y as f32 - cy);
                if dx * dx + dy * dy <= r * r + 0.25 {
                    self.set(x, y, c);
                }
            }
        }
    }

    /// A circle outline.
    pub fn circle(&mut self, cx: f32, cy: f32, r: f32, c: Rgb) {
        let n = (r * 8.0).clamp(16.0, 720.0) as u32;
        for i in 0..n {
            let a0 = i as f32 / n as f32 * std::f32::consts::TAU;
            let a1 = (i + 1) as f32 / n as f32 * std::f32::consts::TAU;
            self.line(
                cx + r * a0.cos(),
                cy + r * a0.sin(),
                cx + r * a1.cos(),
                cy + r * a1.sin(),
                1.5,
                c,
            );
        }
    }

    /// Text with its top-left corner at (x, y), each font pixel drawn `scale`×`scale`.
    pub fn text(&mut self, x: i64, y: i64, text: &str, scale: u32, c: Rgb) {
        let s = i64::from(scale.max(1));
        for (n, ch) in text.chars().enumerate() {
            let gx = x + n as i64 * i64::from(font::ADVANCE) * s;
            for (row, bits) in font::glyph(ch).iter().enumerate() {
                for col in 0..font::GLYPH_W {
                    if bits & (1 << (font::GLYPH_W - 1 - col)) != 0 {
                        let px = gx + i64::from(col) * s;
                        let py = y + row as i64 * s;
                        self.fill_rect(px, py, px + s, py + s, c);
                    }
                }
            }
        }
    }

    /// Encodes as an 8-bit RGB PNG.
    pub fn write_png<W: Write>(&self, out: W) -> Result<(), png::EncodingError> {
        let mut enc = png::Encoder::new(out, self.width, self.height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header()?;
        let data: Vec<u8> = self.pixels.iter().flat_map(|p| [p.0, p.1, p.2]).collect();
        writer.write_image_data(&data)?;
        writer.finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drawing_is_clipped_and_lands_where_asked() {
        let mut c = Canvas::new(20, 10, Rgb::WHITE);
        c.fill_rect(-5, -5, 3, 3, Rgb::BLACK);
        assert_eq!(c.get(2, 2), Some(Rgb::BLACK));
        assert_eq!(c.get(3, 3), Some(Rgb::WHITE));
        c.line(0.0, 9.0, 19.0, 9.0, 1.0, Rgb::GREY);
        assert_eq!(c.get(10, 9), Some(Rgb::GREY));
        c.line(f32::NAN, 0.0, 1e9, 0.0, 1.0, Rgb::BLACK);
        assert_eq!(c.get(19, 0), Some(Rgb::WHITE));
        assert_eq!(c.get(20, 0), None);
        c.set_clip(Some((5, 0, 10, 10)));
        c.fill_rect(0, 0, 20, 10, Rgb::BLACK);
        assert_eq!(c.get(4, 5), Some(Rgb::WHITE));
        assert_eq!(c.get(5, 5), Some(Rgb::BLACK));
        assert_eq!(c.get(10, 5), Some(Rgb::WHITE));
    }

    #[test]
    fn text_sets_the_glyph_pixels() {
        let mut c = Canvas::new(10, 10, Rgb::WHITE);
        c.text(0, 0, "1", 1, Rgb::BLACK);
        // '1' row 0 is 00100: only column 2.
        assert_eq!(c.get(2, 0), Some(Rgb::BLACK));
        assert_eq!(c.get(0, 0), Some(Rgb::WHITE));
    }

    #[test]
    fn png_header_carries_the_size() {
        let c = Canvas::new(33, 17, Rgb::WHITE);
        let mut buf = Vec::new();
        c.write_png(&mut buf).unwrap();
        let dec = png::Decoder::new(std::io::Cursor::new(buf));
        let reader = dec.read_info().unwrap();
        assert_eq!((reader.info().width, reader.info().height), (33, 17));
    }
}
