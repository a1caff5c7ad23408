//! The wake view of a session that holds free wakes: the vortex markers of
//! the selected case on a Braille canvas (side, top or front view, equal
//! axis scaling) and a heat map of the streamwise vorticity `ω_x` (eq 77) on
//! one of its field planes. Everything drawn was stored by the worker.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Line as CanvasLine};
use ratatui::widgets::{Block, Borders, Paragraph, Widget, Wrap};
use ratatui::Frame;

use super::ResultsScreen;
use crate::tui::canvas::{equal_bounds, extent, Projection};
use crate::tui::theme::Theme;
use crate::tui::wake_data::WakeCase;
use crate::wake::field::FieldGrid;
use crate::wake::Wing;

/// Glyphs of `ω_x > 0`, weakest to strongest (a blank below the first level).
pub const POSITIVE_GLYPHS: [char; 4] = ['░', '▒', '▓', '█'];
/// Glyphs of `ω_x < 0`, weakest to strongest.
pub const NEGATIVE_GLYPHS: [char; 4] = ['·', '∘', '○', '●'];

/// Draws the view.
pub fn render(s: &ResultsScreen, frame: &mut Frame, area: Rect, theme: &Theme) {
    let block = Block::default()
        .borders(Borders::ALL)
        .title(" Wake ")
        .border_style(theme.accent());
    let cases = match &s.wake {
        Some(Ok(c)) if !c.is_empty() => c,
        Some(Err(e)) => {
            let text = vec![
                Line::styled("cannot read the stored wake", theme.error()),
                Line::raw(e.clone()),
            ];
            frame.render_widget(
                Paragraph::new(text).block(block).wrap(Wrap { trim: true }),
                area,
            );
            return;
        }
        _ => {
            let text = vec![
                Line::raw(""),
                Line::styled("no wake in this session", theme.header()),
                Line::raw(""),
                Line::styled(
                    "Wake studies (wake-min-power-cruise, wake-glide, …; see the Presets tab) store their vortex markers and field planes; this view draws them. This session holds no wake.",
                    theme.dim(),
                ),
            ];
            frame.render_widget(
                Paragraph::new(text).block(block).wrap(Wrap { trim: true }),
                area,
            );
            return;
        }
    };
    let case_index = s.wake_case.min(cases.len() - 1);
    let case = &cases[case_index];
    let [info, body] = Layout::vertical([Constraint::Length(1), Constraint::Fill(1)]).areas(area);
    frame.render_widget(
        Paragraph::new(info_line(case, case_index, cases.len(), theme)),
        info,
    );
    let [left, right] =
        Layout::horizontal([Constraint::Percentage(58), Constraint::Fill(1)]).areas(body);
    markers(case, s.wake_projection, frame, left, theme);
    field(case, s.wake_plane, frame, right, theme);
}

fn info_line<'a>(case: &WakeCase, index: usize, count: usize, theme: &Theme) -> Line<'a> {
    Line::from(vec![
        Span::styled(format!("case {}/{count} ", index + 1), theme.header()),
        Span::raw(case.label.clone()),
        Span::styled(
            format!(
                " · {} markers · {} beat{} · t {:.3} s · V {:.1} m/s",
                case.markers,
                case.beats,
                if case.beats == 1 { "" } else { "s" },
                case.time_s,
                case.speed_ms
            ),
            theme.dim(),
        ),
    ])
}

fn color_of(style: Style) -> Color {
    style.fg.unwrap_or(Color::Reset)
}

fn markers(case: &WakeCase, projection: Projection, frame: &mut Frame, area: Rect, theme: &Theme) {
    let (across, up) = projection.axis_names();
    let block = Block::default()
        .borders(Borders::ALL)
        .title(format!(
            " markers · {} view: {across} →, {up} ↑ ",
            projection.name()
        ))
        .border_style(theme.dim());
    let inner = block.inner(area);
    let points = case.filaments.iter().flat_map(|f| f.points.iter());
    let Some((x, y)) = extent(projection, points.chain(std::iter::once(&[0.0; 3]))) else {
        frame.render_widget(
            Paragraph::new(Line::styled("no markers", theme.dim())).block(block),
            area,
        );
        return;
    };
    let (x_bounds, y_bounds) = equal_bounds(inner, x, y);
    let left_colour = color_of(theme.accent());
    let right_colour = color_of(theme.accent2());
    let canvas = Canvas::default()
        .block(block)
        .marker(Marker::Braille)
        .x_bounds(x_bounds)
        .y_bounds(y_bounds)
        .paint(|ctx| {
            for f in &case.filaments {
                let color = match f.wing {
                    Wing::Left => left_colour,
                    Wing::Right => right_colour,
                };
                for pair in f.points.windows(2) {
                    let (x1, y1) = projection.project(&pair[0]);
                    let (x2, y2) = projection.project(&pair[1]);
                    ctx.draw(&CanvasLine {
                        x1,
                        y1,
                        x2,
                        y2,
                        color,
                    });
                }
            }
            ctx.layer();
            ctx.print(0.0, 0.0, Span::styled("◆", theme.key()));
        });
    frame.render_widget(canvas, area);
}

fn field(case: &WakeCase, plane: usize, frame: &mut Frame, area: Rect, theme: &Theme) {
    let Some(grid) = case
        .fields
        .get(plane.min(case.fields.len().saturating_sub(1)))
    else {
        frame.render_widget(
            Paragraph::new(Line::styled("no field planes stored", theme.dim())).block(
                Block::default()
                    .borders(Borders::ALL)
                    .title(" ω_x ")
                    .border_style(theme.dim()),
            ),
            area,
        );
        return;
    };
    let number = plane.min(case.fields.len() - 1) + 1;
    let block = Block::default()
        .borders(Borders::ALL)
        .title(format!(
            " ω_x · x0 {:.2} m · t/T {:.2} · {number}/{} ",
            grid.plane.x_m,
            grid.phase,
            case.fields.len()
        ))
        .border_style(theme.dim());
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let [map, legend] = Layout::vertical([Constraint::Fill(1), Constraint::Length(2)]).areas(inner);
    let peak = peak_vorticity(grid);
    HeatMap { grid, peak, theme }.render(map, frame.buffer_mut());
    let lines = vec![
        Line::from(vec![
            Span::styled("y0→ z0↑ ", theme.dim()),
            Span::styled(POSITIVE_GLYPHS.iter().collect::<String>(), positive(theme)),
            Span::styled(" ω_x>0 ", theme.dim()),
            Span::styled(NEGATIVE_GLYPHS.iter().collect::<String>(), negative(theme)),
            Span::styled(" <0", theme.dim()),
        ]),
        Line::styled(format!("max |ω_x| {peak:.3e} 1/s"), theme.dim()),
    ];
    frame.render_widget(Paragraph::new(lines), legend);
}

fn positive(theme: &Theme) -> Style {
    if theme.color {
        Style::default().fg(Color::Red)
    } else {
        Style::default()
    }
}

fn negative(theme: &Theme) -> Style {
    if theme.color {
        Style::default().fg(Color::Blue)
    } else {
        Style::default()
    }
}

/// The largest `|ω_x|` on the plane (0 for an empty or all-zero plane).
pub fn peak_vorticity(grid: &FieldGrid) -> f64 {
    grid.vorticity_x_per_s
        .iter()
        .filter(|w| w.is_finite())
        .fold(0.0_f64, |a, w| a.max(w.abs()))
}

/// The glyph of vorticity `w` on a scale whose strongest level is `peak`:
/// a blank below an eighth of the peak, then four levels per sign.
pub fn glyph(w: f64, peak: f64) -> char {
    if peak.is_nan() || peak <= 0.0 || !w.is_finite() {
        return ' ';
    }
    let level = (w.abs() / peak * 4.0 + 0.5).floor() as usize;
    if level == 0 {
        return ' ';
    }
    let level = level.min(4) - 1;
    if w > 0.0 {
        POSITIVE_GLYPHS[level]
    } else {
        NEGATIVE_GLYPHS[level]
    }
}

/// The plane drawn one node per terminal cell, nearest node, square cells
/// (a terminal cell is about twice as tall as wide, so a row spans twice the
/// height a column spans in width).
struct HeatMap<'a> {
    grid: &'a FieldGrid,
    peak: f64,
    theme: &'a Theme,
}

impl Widget for HeatMap<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let g = self.grid;
        let (ny, nz) = (g.y_m.len(), g.z_m.len());
        if ny == 0 || nz == 0 || area.width == 0 || area.height == 0 {
            return;
        }
        let (y0, y1) = (g.y_m[0], g.y_m[ny - 1]);
        let (z0, z1) = (g.z_m[0], g.z_m[nz - 1]);
        let span_y = (y1 - y0).abs().max(1e-12);
        let span_z = (z1 - z0).abs().max(1e-12);
        // Metres per column: the plane fills the area in its tighter direction.
        let per_col = (span_y / area.width as f64).max(span_z / (2.0 * area.height as f64));
        let cols = ((span_y / per_col).round() as u16).clamp(1, area.width);
        let rows = ((span_z / (2.0 * per_col)).round() as u16).clamp(1, area.height);
        let left = area.x + (area.width - cols) / 2;
        let top = area.y + (area.height - rows) / 2;
        let nearest = |v: f64, lo: f64, hi: f64, n: usize| {
            (((v - lo) / (hi - lo)) * (n - 1) as f64)
                .round()
                .clamp(0.0, (n - 1) as f64) as usize
        };
        for r in 0..rows {
            let z = z1 - (r as f64 + 0.5) / rows as f64 * (z1 - z0);
            let iz = nearest(z, z0, z1, nz);
            for c in 0..cols {
                let y = y0 + (c as f64 + 0.5) / cols as f64 * (y1 - y0);
                let iy = nearest(y, y0, y1, ny);
                let w = g.vorticity_at(iy, iz);
                let ch = glyph(w, self.peak);
                let style = if w > 0.0 {
                    positive(self.theme)
                } else {
                    negative(self.theme)
                };
                buf[(left + c, top + r)].set_char(ch).set_style(style);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glyphs_grow_with_magnitude_and_show_the_sign() {
        assert_eq!(glyph(0.0, 1.0), ' ');
        assert_eq!(glyph(0.1, 1.0), ' ');
        assert_eq!(glyph(1.0, 1.0), '█');
        assert_eq!(glyph(-1.0, 1.0), '●');
        assert_eq!(glyph(0.3, 1.0), '░');
        assert_eq!(glyph(-0.7, 1.0), '○');
        assert_eq!(glyph(-0.6, 1.0), '∘');
        assert_eq!(glyph(1.0, 0.0), ' ');
        assert_eq!(glyph(f64::NAN, 1.0), ' ');
    }
}
