//! Anti-aliased PNG pictures by supersampling: a drawing backend of the picture's own
//! size that draws everything `k` times larger on a bitmap `k` times wider and higher,
//! which [`downsample`] then averages block by block.
//!
//! A line's edge, a diagonal and a glyph's outline thus come out with intermediate
//! shades instead of a staircase of full pixels, and text is laid out on a grid `k`
//! times finer, so that the spacing between letters is even. Every chart draws through
//! this unchanged: it sees a backend of the logical size.

use plotters::prelude::*;
use plotters::style::{FontDesc, TextStyle};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};

/// The factor a picture of `size` pixels is supersampled by: 3 (9 samples a pixel) while
/// the large bitmap stays within `max_pixels`, else 2, else 1 (drawn as it is).
pub fn factor((w, h): (u32, u32), max_pixels: u64) -> u32 {
    let area = u64::from(w) * u64::from(h);
    [3u32, 2]
        .into_iter()
        .find(|&k| area * u64::from(k * k) <= max_pixels)
        .unwrap_or(1)
}

/// A backend of logical size `size` drawing on an RGB buffer `k` times as large.
pub struct Supersampled<'a> {
    inner: BitMapBackend<'a>,
    k: i32,
    size: (u32, u32),
}

type Error<'a> = DrawingErrorKind<<BitMapBackend<'a> as DrawingBackend>::ErrorType>;

impl<'a> Supersampled<'a> {
    /// A backend of `size` logical pixels over `buffer` (RGB, `k·w × k·h` pixels).
    pub fn new(buffer: &'a mut [u8], size: (u32, u32), k: u32) -> Self {
        Self {
            inner: BitMapBackend::with_buffer(buffer, (size.0 * k, size.1 * k)),
            k: k as i32,
            size,
        }
    }

    /// The centre of the block of logical pixel `p`.
    fn centre(&self, (x, y): BackendCoord) -> BackendCoord {
        (x * self.k + self.k / 2, y * self.k + self.k / 2)
    }

    /// A line between two points of the large bitmap: a level or upright one as the
    /// rectangle of whole pixels its width covers (the bitmap's rectangles exclude their
    /// lower right corner) (so that a 1-pixel line on a pixel's
    /// row stays one pixel, not smeared over two), any other as a quadrilateral.
    fn segment(&mut self, a: BackendCoord, b: BackendCoord, wide: &Wide) -> Result<(), Error<'a>> {
        let w = wide.width as i32;
        let fill = Wide { width: 1, ..*wide };
        if a.1 == b.1 {
            let y0 = a.1 - w / 2;
            self.inner
                .draw_rect((a.0.min(b.0), y0), (a.0.max(b.0) + 1, y0 + w), &fill, true)
        } else if a.0 == b.0 {
            let x0 = a.0 - w / 2;
            self.inner
                .draw_rect((x0, a.1.min(b.1)), (x0 + w, a.1.max(b.1) + 1), &fill, true)
        } else {
            self.inner.draw_line(a, b, wide)
        }
    }

    /// A line style `k` times as wide.
    fn wide<S: BackendStyle>(&self, style: &S) -> Wide {
        Wide {
            color: style.color(),
            width: style.stroke_width() * self.k as u32,
        }
    }
}

/// A line style of the large bitmap: a colour and a width in its pixels.
#[derive(Clone, Copy)]
struct Wide {
    color: BackendColor,
    width: u32,
}

impl BackendStyle for Wide {
    fn color(&self) -> BackendColor {
        self.color
    }
    fn stroke_width(&self) -> u32 {
        self.width
    }
}

/// `style` (text) `k` times as large.
fn scaled_text<'s, T: BackendTextStyle>(style: &'s T, k: i32) -> TextStyle<'s> {
    let font = FontDesc::new(style.family(), style.size() * f64::from(k), style.style())
        .transform(style.transform());
    TextStyle {
        font,
        color: style.color(),
        pos: style.anchor(),
    }
}

impl<'a> DrawingBackend for Supersampled<'a> {
    type ErrorType = <BitMapBackend<'a> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }

    fn ensure_prepared(&mut self) -> Result<(), Error<'a>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), Error<'a>> {
        self.inner.present()
    }

    fn draw_pixel(&mut self, (x, y): BackendCoord, color: BackendColor) -> Result<(), Error<'a>> {
        let k = self.k;
        let ul = (x * k, y * k);
        // (The bitmap fills a rectangle up to its lower right corner, exclusive.)
        let br = (ul.0 + k, ul.1 + k);
        self.inner
            .draw_rect(ul, br, &Wide { color, width: 1 }, true)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), Error<'a>> {
        let (a, b) = (self.centre(from), self.centre(to));
        self.segment(a, b, &self.wide(style))
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        ul: BackendCoord,
        br: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), Error<'a>> {
        if !fill {
            let corners = [ul, (br.0, ul.1), br, (ul.0, br.1), ul];
            return self.draw_path(corners, style);
        }
        let k = self.k;
        let (x0, x1) = (ul.0.min(br.0), ul.0.max(br.0));
        let (y0, y1) = (ul.1.min(br.1), ul.1.max(br.1));
        let wide = Wide {
            color: style.color(),
            width: 1,
        };
        self.inner
            .draw_rect((x0 * k, y0 * k), (x1 * k + k, y1 * k + k), &wide, true)
    }

    /// Each segment its own quadrilateral, joined by round dots: a polyline that doubles
    /// back on itself (a dense time history) stays solid, where one polygon of the whole
    /// line would leave holes where it overlaps itself.
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), Error<'a>> {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let wide = self.wide(style);
        let points: Vec<BackendCoord> = path.into_iter().map(|p| self.centre(p)).collect();
        for pair in points.windows(2) {
            self.segment(pair[0], pair[1], &wide)?;
        }
        if wide.width >= 4 && style.color().alpha >= 1.0 {
            let dot = Wide { width: 1, ..wide };
            for &p in points.iter().skip(1).take(points.len().saturating_sub(2)) {
                self.inner.draw_circle(p, wide.width / 2, &dot, true)?;
            }
        }
        Ok(())
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        centre: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), Error<'a>> {
        let c = self.centre(centre);
        let r = radius * self.k as u32 + self.k as u32 / 2;
        self.inner.draw_circle(c, r, &self.wide(style), fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), Error<'a>> {
        let points: Vec<BackendCoord> = vert.into_iter().map(|p| self.centre(p)).collect();
        self.inner.fill_polygon(points, &self.wide(style))
    }

    fn draw_text<T: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &T,
        pos: BackendCoord,
    ) -> Result<(), Error<'a>> {
        let scaled = scaled_text(style, self.k);
        self.inner
            .draw_text(text, &scaled, (pos.0 * self.k, pos.1 * self.k))
    }

    fn estimate_text_size<T: BackendTextStyle>(
        &self,
        text: &str,
        style: &T,
    ) -> Result<(u32, u32), Error<'a>> {
        let (w, h) = self
            .inner
            .estimate_text_size(text, &scaled_text(style, self.k))?;
        let k = self.k as u32;
        Ok((w.div_ceil(k), h.div_ceil(k)))
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        (iw, ih): (u32, u32),
        src: &[u8],
    ) -> Result<(), Error<'a>> {
        for (i, px) in src.chunks_exact(3).take((iw * ih) as usize).enumerate() {
            let (dx, dy) = ((i as u32 % iw) as i32, (i as u32 / iw) as i32);
            let color = BackendColor {
                alpha: 1.0,
                rgb: (px[0], px[1], px[2]),
            };
            self.draw_pixel((pos.0 + dx, pos.1 + dy), color)?;
        }
        Ok(())
    }
}

/// The `w × h` RGB picture whose every pixel is the mean of a `k × k` block of `large`
/// (`k·w × k·h` pixels), rounded to the nearest level.
pub fn downsample(large: &[u8], (w, h): (u32, u32), k: u32) -> Vec<u8> {
    let (w, h, k) = (w as usize, h as usize, k as usize);
    let n = (k * k) as u32;
    let mut out = vec![0u8; 3 * w * h];
    for y in 0..h {
        for x in 0..w {
            let mut sum = [0u32; 3];
            for sy in 0..k {
                let row = (y * k + sy) * w * k;
                for sx in 0..k {
                    let at = 3 * (row + x * k + sx);
                    for (c, s) in sum.iter_mut().enumerate() {
                        *s += u32::from(large[at + c]);
                    }
                }
            }
            let at = 3 * (y * w + x);
            for c in 0..3 {
                out[at + c] = ((sum[c] + n / 2) / n) as u8;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_factor_keeps_the_large_bitmap_within_the_budget() {
        assert_eq!(factor((900, 500), 4096 * 4096), 3);
        assert_eq!(factor((2000, 2000), 4096 * 4096), 2);
        assert_eq!(factor((4096, 4096), 4096 * 4096), 1);
    }

    #[test]
    fn a_block_becomes_its_mean() {
        // 2 x 1 picture from a 4 x 2 bitmap: a black and a half-white block.
        let mut large = vec![0u8; 3 * 8];
        for px in [2usize, 7] {
            large[3 * px..3 * px + 3].fill(255);
        }
        large[3 * 3..3 * 3 + 3].fill(255);
        let small = downsample(&large, (2, 1), 2);
        assert_eq!(small, vec![0, 0, 0, 191, 191, 191]);
    }

    #[test]
    fn a_diagonal_line_has_intermediate_shades_and_a_level_one_does_not() {
        let (w, h, k) = (60u32, 40u32, 3u32);
        let draw = |from: BackendCoord, to: BackendCoord| {
            let mut large = vec![255u8; 3 * (w * k * h * k) as usize];
            {
                let mut b = Supersampled::new(&mut large, (w, h), k);
                b.draw_line(
                    from,
                    to,
                    &Wide {
                        color: BackendColor {
                            alpha: 1.0,
                            rgb: (0, 0, 0),
                        },
                        width: 1,
                    },
                )
                .unwrap();
            }
            downsample(&large, (w, h), k)
        };
        let greys = |px: &[u8]| px.chunks(3).filter(|p| p[0] > 20 && p[0] < 235).count();
        let diagonal = draw((2, 3), (55, 30));
        assert!(greys(&diagonal) > 40, "{} grey pixels", greys(&diagonal));
        // A level line one pixel wide falls on whole pixels: black, no grey but at its
        // two ends, which run from the end pixels' centres.
        let level = draw((2, 10), (55, 10));
        assert_eq!(greys(&level), 2);
        let black = level.chunks(3).filter(|p| p[0] == 0).count();
        assert_eq!(black, 52);
    }
}
