//! A figure as PNG (docs/formats.md#figures): the very SVG
//! [`super::figure_svg`] draws, rasterised with `resvg` (`usvg` parses it,
//! `tiny-skia` paints it), so the PNG and the SVG of a figure are one
//! drawing.
//!
//! **Text without system fonts.** The SVG asks for the generic family
//! `sans-serif`. Its glyphs come from a font compiled into the program,
//! DejaVu Sans (`assets/fonts/DejaVuSans.ttf`, unmodified from the DejaVu
//! fonts 2.37 release, <https://dejavu-fonts.github.io/>), loaded from bytes
//! into `usvg`'s font database and made its `sans-serif`, so a PNG is drawn
//! the same on a server with no fonts installed. DejaVu Sans may be
//! redistributed under the Bitstream Vera and Arev font licences (DejaVu's
//! changes are in the public domain); the release's licence file is
//! `assets/fonts/LICENSE-DejaVu.txt`, beside the font. It has every glyph
//! the figures use (Greek letters, `°`, `²`).
//!
//! **Resolution.** The SVG is a paper column (3.5 in) wide per grid column
//! at [`SVG_PX_PER_INCH`]; a PNG is the same size in inches at `dpi` pixels
//! per inch (default [`DEFAULT_DPI`], print quality: 1050 px for one
//! column), and says so in its `pHYs` chunk so a word processor or LaTeX
//! places it at its printed size. 8-bit RGB on a white background.

use std::sync::{Arc, OnceLock};

use resvg::tiny_skia::{Color, Pixmap, Transform};
use resvg::usvg;

use super::ExportError;

/// The font every PNG's text is drawn in (see the module doc).
const FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
/// Its family name, as the font file gives it.
const FONT_FAMILY: &str = "DejaVu Sans";

/// Pixels per inch of the SVG figures ([`super::figure_svg::COLUMN_PX`] is 3.5 in).
pub const SVG_PX_PER_INCH: f64 = 144.0;
/// Default resolution of a PNG figure, dots per inch.
pub const DEFAULT_DPI: u32 = 300;
/// Allowed resolutions (`--dpi`): from screen to high-end print.
pub const DPI_RANGE: (u32, u32) = (72, 1200);

/// The pixel size of a PNG of an SVG `svg_px` (width, height) pixels in
/// size at `dpi`: the same inches, rounded to whole pixels.
pub fn png_size(svg_px: (u32, u32), dpi: u32) -> (u32, u32) {
    let scale = f64::from(dpi) / SVG_PX_PER_INCH;
    let px = |n: u32| ((f64::from(n) * scale).round() as u32).max(1);
    (px(svg_px.0), px(svg_px.1))
}

/// Refuses a resolution outside [`DPI_RANGE`], naming it.
pub fn check_dpi(dpi: u32) -> Result<(), ExportError> {
    let (lower, upper) = DPI_RANGE;
    if (lower..=upper).contains(&dpi) {
        Ok(())
    } else {
        Err(ExportError::Dpi {
            value: dpi,
            lower,
            upper,
        })
    }
}

/// The font database with the bundled font as `sans-serif`, built once.
fn fonts() -> Arc<usvg::fontdb::Database> {
    static FONTS: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    FONTS
        .get_or_init(|| {
            let mut db = usvg::fontdb::Database::new();
            db.load_font_data(FONT.to_vec());
            db.set_sans_serif_family(FONT_FAMILY);
            Arc::new(db)
        })
        .clone()
}

/// The SVG document `svg` rasterised at `dpi` as PNG bytes.
pub fn png(svg: &[u8], dpi: u32) -> Result<Vec<u8>, ExportError> {
    check_dpi(dpi)?;
    let draw = |e: String| ExportError::Draw(format!("PNG: {e}"));
    let options = usvg::Options {
        font_family: FONT_FAMILY.to_string(),
        fontdb: fonts(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_data(svg, &options).map_err(|e| draw(e.to_string()))?;
    let size = tree.size();
    let svg_px = (size.width().round() as u32, size.height().round() as u32);
    let (width, height) = png_size(svg_px, dpi);
    let mut pixmap = Pixmap::new(width, height)
        .ok_or_else(|| draw(format!("cannot allocate {width} × {height} pixels")))?;
    pixmap.fill(Color::WHITE);
    let transform =
        Transform::from_scale(width as f32 / size.width(), height as f32 / size.height());
    resvg::render(&tree, transform, &mut pixmap.as_mut());
    // Opaque everywhere (the white fill below everything): RGB is exact.
    let rgb: Vec<u8> = pixmap
        .pixels()
        .iter()
        .flat_map(|p| {
            let c = p.demultiply();
            [c.red(), c.green(), c.blue()]
        })
        .collect();
    encode(&rgb, (width, height), dpi).map_err(|e| draw(e.to_string()))
}

/// 8-bit RGB pixels as a PNG with its resolution in the `pHYs` chunk.
fn encode(
    rgb: &[u8],
    (width, height): (u32, u32),
    dpi: u32,
) -> Result<Vec<u8>, png::EncodingError> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let per_metre = (f64::from(dpi) / 0.0254).round() as u32;
    encoder.set_pixel_dims(Some(png::PixelDimensions {
        xppu: per_metre,
        yppu: per_metre,
        unit: png::Unit::Meter,
    }));
    let mut writer = encoder.write_header()?;
    writer.write_image_data(rgb)?;
    writer.finish()?;
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_column_at_300_dpi_is_1050_pixels_wide() {
        assert_eq!(png_size((504, 378), 300), (1050, 788));
        assert_eq!(png_size((504, 378), 144), (504, 378));
    }

    #[test]
    fn the_bundled_font_is_the_sans_serif_family() {
        let db = fonts();
        let query = usvg::fontdb::Query {
            families: &[usvg::fontdb::Family::SansSerif],
            ..Default::default()
        };
        let id = db.query(&query).expect("a sans-serif font");
        let face = db.face(id).unwrap();
        assert_eq!(face.families[0].0, FONT_FAMILY);
    }

    #[test]
    fn a_resolution_outside_its_range_is_refused() {
        assert!(check_dpi(300).is_ok());
        let e = check_dpi(10).unwrap_err().to_string();
        assert!(e.contains("--dpi 10") && e.contains("72–1200"), "{e}");
    }
}
