//! A [`Figure`] drawn as SVG with the `plotters` crate
//! (docs/formats.md#figures): one chart per panel in a grid, axes with
//! their labels and units, a legend per panel, vertical marks dashed.
//!
//! Size: a paper column, 3.5 in wide per grid column and 2.625 in (a 4:3
//! panel) per row, at 144 px per inch: 504 × 378 px for one panel. Text is
//! SVG `<text>` in the viewer's sans-serif font, so it stays sharp and
//! editable in Inkscape or Illustrator. PNG is not written: `plotters`
//! draws bitmap text only through system font libraries (FreeType and
//! Fontconfig) or a font file shipped with the program.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::figure::{Figure, Panel, Series, Style};
use super::ExportError;

/// Pixels per grid column (3.5 in at 144 px/in).
pub const COLUMN_PX: u32 = 504;
/// Pixels per grid row (a 4:3 panel).
pub const ROW_PX: u32 = 378;
/// Height of the figure's title band.
const TITLE_PX: u32 = 28;
/// Room for the x axis's numbers and label, and the y axis's.
const X_LABEL_PX: u32 = 40;
const Y_LABEL_PX: u32 = 58;
const CAPTION_PX: u32 = 20;

/// Series colours (a colour-blind-safe qualitative palette, Okabe & Ito 2008).
const PALETTE: [(u8, u8, u8); 8] = [
    (0, 114, 178),
    (213, 94, 0),
    (0, 158, 115),
    (204, 121, 167),
    (86, 180, 233),
    (230, 159, 0),
    (240, 228, 66),
    (0, 0, 0),
];

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
type DrawResult = Result<(), Box<dyn std::error::Error>>;

fn colour(i: usize) -> RGBColor {
    let (r, g, b) = PALETTE[i % PALETTE.len()];
    RGBColor(r, g, b)
}

/// Blue (negative) through white to red (positive), `t` in [-1, 1].
fn diverging(t: f64) -> RGBColor {
    let t = t.clamp(-1.0, 1.0);
    let (end, s) = if t < 0.0 {
        ((33.0, 102.0, 172.0), -t)
    } else {
        ((178.0, 24.0, 43.0), t)
    };
    let mix = |e: f64| (255.0 + (e - 255.0) * s).round() as u8;
    RGBColor(mix(end.0), mix(end.1), mix(end.2))
}

/// The figure as an SVG document.
pub fn svg(figure: &Figure) -> Result<Vec<u8>, ExportError> {
    let columns = figure.columns.max(1);
    let rows = figure.panels.len().div_ceil(columns).max(1);
    let size = (COLUMN_PX * columns as u32, ROW_PX * rows as u32 + TITLE_PX);
    let mut text = String::new();
    draw(figure, &mut text, size, (rows, columns)).map_err(|e| ExportError::Draw(e.to_string()))?;
    Ok(text.into_bytes())
}

fn draw(figure: &Figure, text: &mut String, size: (u32, u32), grid: (usize, usize)) -> DrawResult {
    let root = SVGBackend::with_string(text, size).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(&figure.title, ("sans-serif", 18))?;
    for (panel, area) in figure.panels.iter().zip(root.split_evenly(grid)) {
        draw_panel(panel, &area)?;
    }
    root.present()?;
    Ok(())
}

/// `[lo, hi]` of the values, padded by 5 % (a unit around a single value).
fn padded(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

/// The axes' ranges of a panel; with equal axes, the shorter widened so a
/// metre is as long on both in a plot of `pixels` (width, height).
fn ranges(p: &Panel, pixels: (u32, u32)) -> ((f64, f64), (f64, f64)) {
    let points = || p.series.iter().flat_map(|s| s.parts.iter().flatten());
    let uppers = p.series.iter().flat_map(|s| match &s.style {
        Style::Band(u) => u.clone(),
        _ => Vec::new(),
    });
    let x = padded(points().map(|q| q.0).chain(p.marks.iter().map(|m| m.x)));
    let y = padded(points().map(|q| q.1).chain(uppers));
    if !p.equal_axes {
        return (x, y);
    }
    let (w, h) = (f64::from(pixels.0.max(1)), f64::from(pixels.1.max(1)));
    let per_px = ((x.1 - x.0) / w).max((y.1 - y.0) / h);
    let widen = |(lo, hi): (f64, f64), px: f64| {
        let mid = 0.5 * (lo + hi);
        (mid - 0.5 * per_px * px, mid + 0.5 * per_px * px)
    };
    (widen(x, w), widen(y, h))
}

fn draw_panel(p: &Panel, area: &Area) -> DrawResult {
    let (w, h) = area.dim_in_pixel();
    let plot_px = (
        w.saturating_sub(Y_LABEL_PX + 16),
        h.saturating_sub(X_LABEL_PX + CAPTION_PX + 16),
    );
    let (x, y) = ranges(p, plot_px);
    let mut builder = ChartBuilder::on(area);
    if !p.title.is_empty() {
        builder.caption(&p.title, ("sans-serif", 14));
    }
    let mut chart = builder
        .margin(8)
        .x_label_area_size(X_LABEL_PX)
        .y_label_area_size(Y_LABEL_PX)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .x_labels(6)
        .y_labels(6)
        .light_line_style(WHITE)
        .bold_line_style(BLACK.mix(0.08))
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 13))
        .draw()?;
    for (i, s) in p.series.iter().enumerate() {
        draw_series(&mut chart, s, colour(i))?;
    }
    for m in &p.marks {
        let style = BLACK.mix(0.7).stroke_width(1);
        chart
            .draw_series(DashedLineSeries::new([(m.x, y.0), (m.x, y.1)], 5, 4, style))?
            .label(m.label.as_str())
            .legend(move |(a, b)| PathElement::new([(a, b), (a + 16, b)], style));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font(("sans-serif", 12))
        .draw()?;
    Ok(())
}

type Chart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// One series, with its one legend entry.
fn draw_series(chart: &mut Chart, s: &Series, c: RGBColor) -> DrawResult {
    let name = s.name.as_str();
    match &s.style {
        Style::Line => {
            let pts = s.parts.first().cloned().unwrap_or_default();
            chart.draw_series(pts.iter().map(|&q| Circle::new(q, 2, c.filled())))?;
            chart
                .draw_series(LineSeries::new(pts, c.stroke_width(2)))?
                .label(name)
                .legend(move |(a, b)| PathElement::new([(a, b), (a + 16, b)], c.stroke_width(2)));
        }
        Style::Outline => {
            for (k, part) in s.parts.iter().enumerate() {
                let drawn = chart.draw_series(LineSeries::new(part.clone(), c.stroke_width(1)))?;
                if k == 0 {
                    drawn
                        .label(name)
                        .legend(move |(a, b)| PathElement::new([(a, b), (a + 16, b)], c));
                }
            }
        }
        Style::Band(upper) => {
            let lower = s.parts.first().cloned().unwrap_or_default();
            let top = lower.iter().zip(upper).rev().map(|(&(x, _), &u)| (x, u));
            let outline: Vec<(f64, f64)> = lower.iter().copied().chain(top).collect();
            let fill = c.mix(0.25);
            chart
                .draw_series(std::iter::once(Polygon::new(outline, fill.filled())))?
                .label(name)
                .legend(move |(a, b)| Rectangle::new([(a, b - 5), (a + 16, b + 5)], fill.filled()));
        }
        Style::Colored(values) => {
            let scale = values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let scale = if scale > 0.0 { scale } else { 1.0 };
            let (lo, hi) = values
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                    (a.min(v), b.max(v))
                });
            let pts = s.parts.first().cloned().unwrap_or_default();
            let red = diverging(1.0);
            chart
                .draw_series(
                    pts.iter()
                        .zip(values)
                        .map(|(&q, &v)| Circle::new(q, 2, diverging(v / scale).filled())),
                )?
                .label(format!("{name}: {lo:.3e} (blue) to {hi:.3e} (red)"))
                .legend(move |(a, b)| Circle::new((a + 8, b), 3, red.filled()));
        }
    }
    Ok(())
}
