//! Drawing the Wingbeat view: Braille canvases with equal scaling on both
//! axes ([`equal_bounds`]: one dot is square, one metre the same length
//! across and up the screen).
//!
//! Downstroke and upstroke differ without colour: the downstroke is drawn
//! with lines, the upstroke with dots spaced three dots apart; in colour the
//! downstroke is cyan and the upstroke magenta. The current posture is
//! yellow and carries a `●` at the tip; the eight faint postures carry
//! their numbers 1–8 at the tip.

use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Color;
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Context, Line as Segment, Points};
use ratatui::widgets::{Block, Borders, Paragraph, Wrap};
use ratatui::Frame;

use super::{Loaded, Picture, WingLayout, WingbeatState, FRAMES, POSTURES};
use crate::model::geometry::{mirror, Point, Posture, Stroke};
use crate::tui::canvas::{equal_bounds, Projection};
use crate::tui::fmt::truncate;
use crate::tui::screens::results::ResultsScreen;
use crate::tui::theme::Theme;

/// Title of a view: its name and screen axes (`side x0→ z0↑`).
fn title(view: Projection) -> String {
    let (across, up) = view.axis_names();
    format!("{} {across}→ {up}↑", view.name())
}

/// Screen coordinates of `p`.
fn project(view: Projection, p: Point) -> (f64, f64) {
    view.project(&p)
}

/// Draws the view.
pub fn render(s: &ResultsScreen, frame: &mut Frame, area: Rect, theme: &Theme) {
    let w = &s.wingbeat;
    let [info, legend, body] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Length(1),
        Constraint::Fill(1),
    ])
    .areas(area);
    frame.render_widget(Paragraph::new(status_line(w, theme)), info);
    frame.render_widget(Paragraph::new(legend_line(w, theme)), legend);
    let pictures: Vec<&Loaded> = w.shown.iter().chain(w.compared.iter()).collect();
    if pictures.is_empty() {
        frame.render_widget(
            Paragraph::new(Line::styled(
                "no solution to show (select one in the solutions view)",
                theme.dim(),
            ))
            .block(panel(" Wingbeat ", theme)),
            body,
        );
        return;
    }
    let ok: Vec<&Picture> = pictures
        .iter()
        .filter_map(|(_, p)| p.as_ref().ok())
        .collect();
    let extent = union(&ok);
    let columns = Layout::horizontal(pictures.iter().map(|_| Constraint::Fill(1))).split(body);
    for (column, (id, picture)) in columns.iter().zip(&pictures) {
        match picture {
            Ok(p) => picture_column(w, p, &extent, pictures.len() > 1, frame, *column, theme),
            Err(e) => frame.render_widget(
                Paragraph::new(Line::styled(e.clone(), theme.error()))
                    .wrap(Wrap { trim: true })
                    .block(panel(&format!(" Wingbeat · {id} "), theme)),
                *column,
            ),
        }
    }
}

fn panel<'a>(title: &str, theme: &Theme) -> Block<'a> {
    Block::default()
        .borders(Borders::ALL)
        .title(title.to_string())
        .border_style(theme.accent())
}

fn status_line(w: &WingbeatState, theme: &Theme) -> Line<'static> {
    let phase = w.frame as f64 / FRAMES as f64;
    let stroke = w
        .shown
        .as_ref()
        .and_then(|(_, p)| p.as_ref().ok())
        .map_or(Stroke::Held, |p| p.stroke(w.frame));
    let play = if w.playing {
        "▶ playing"
    } else {
        "❚❚ paused"
    };
    let axes = if w.still_air {
        "still-air axes"
    } else {
        "body axes"
    };
    let mut spans = vec![
        Span::styled(format!("phase {phase:.3} "), theme.header()),
        Span::styled(format!("{} ", stroke.name()), theme.text()),
        Span::styled(format!("· {play} · {axes}"), theme.dim()),
    ];
    match (&w.compare, &w.compared) {
        (Some(c), Some(_)) => spans.push(Span::styled(format!(" · vs {c}"), theme.dim())),
        (Some(c), None) => spans.push(Span::styled(format!(" · {c} marked"), theme.dim())),
        _ => {}
    }
    Line::from(spans)
}

fn legend_line(w: &WingbeatState, theme: &Theme) -> Line<'static> {
    let c = colours(theme);
    let style = |col: Color| theme.text().fg(col);
    let _ = w;
    Line::from(vec![
        Span::styled("── downstroke", style(c.down)),
        Span::raw("  "),
        Span::styled("··· upstroke", style(c.up)),
        Span::raw("  "),
        Span::styled("● now", style(c.now)),
        Span::raw("  "),
        Span::styled(
            format!("1–{POSTURES} postures by phase, tip + wrist paths"),
            theme.dim(),
        ),
    ])
}

/// Colours of the picture (plain `Reset` under `NO_COLOR`).
struct Colours {
    down: Color,
    up: Color,
    now: Color,
    wrist: Color,
}

fn colours(theme: &Theme) -> Colours {
    let pick = |c: Color| if theme.color { c } else { Color::Reset };
    Colours {
        down: pick(Color::Cyan),
        up: pick(Color::Magenta),
        now: pick(Color::Yellow),
        wrist: pick(Color::DarkGray),
    }
}

fn union(pictures: &[&Picture]) -> [[f64; 2]; 3] {
    let mut e = [[f64::INFINITY, f64::NEG_INFINITY]; 3];
    for p in pictures {
        for (axis, range) in e.iter_mut().enumerate() {
            range[0] = range[0].min(p.extent[axis][0]);
            range[1] = range[1].max(p.extent[axis][1]);
        }
    }
    e
}

fn picture_column(
    w: &WingbeatState,
    p: &Picture,
    extent: &[[f64; 2]; 3],
    compact: bool,
    frame: &mut Frame,
    area: Rect,
    theme: &Theme,
) {
    let draw = |view: Projection, frame: &mut Frame, r: Rect| {
        let title = format!(" {} · {} · {} ", p.id, title(view), p.summary);
        let title = truncate(&title, r.width.saturating_sub(2) as usize);
        canvas(w, p, extent, view, &title, frame, r, theme);
    };
    match w.layout {
        WingLayout::Side => draw(Projection::Side, frame, area),
        WingLayout::Top => draw(Projection::Top, frame, area),
        WingLayout::Front => draw(Projection::Front, frame, area),
        // In still-air axes the beat stretches along x0: side and top view
        // stacked, full width. In body axes the three views side by side.
        WingLayout::All if w.still_air => {
            let [left, right] = if compact {
                [area, Rect::default()]
            } else {
                Layout::horizontal([Constraint::Fill(2), Constraint::Fill(1)]).areas(area)
            };
            let [side, top] =
                Layout::vertical([Constraint::Fill(1), Constraint::Fill(1)]).areas(left);
            draw(Projection::Side, frame, side);
            draw(Projection::Top, frame, top);
            if right.width > 0 {
                draw(Projection::Front, frame, right);
            }
        }
        WingLayout::All => {
            let views: &[Projection] = if compact {
                &[Projection::Side, Projection::Top]
            } else {
                &[Projection::Side, Projection::Top, Projection::Front]
            };
            let cells = Layout::horizontal(views.iter().map(|_| Constraint::Fill(1))).split(area);
            for (view, cell) in views.iter().zip(cells.iter()) {
                draw(*view, frame, *cell);
            }
        }
    }
}

/// Equal-scale canvas bounds of the box `extent` seen in `view`.
fn bounds(extent: &[[f64; 2]; 3], view: Projection, area: Rect) -> ([f64; 2], [f64; 2]) {
    let lo = project(view, [extent[0][0], extent[1][0], extent[2][0]]);
    let hi = project(view, [extent[0][1], extent[1][1], extent[2][1]]);
    equal_bounds(area, [lo.0, hi.0], [lo.1, hi.1])
}

/// Points every `step` along the polyline `pts` (a dotted line).
fn dotted(pts: &[(f64, f64)], step: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut carry = 0.0;
    for pair in pts.windows(2) {
        let ((x0, y0), (x1, y1)) = (pair[0], pair[1]);
        let len = ((x1 - x0).powi(2) + (y1 - y0).powi(2)).sqrt();
        let mut t = carry;
        while t <= len {
            let f = if len > 0.0 { t / len } else { 0.0 };
            out.push((x0 + f * (x1 - x0), y0 + f * (y1 - y0)));
            t += step;
        }
        carry = t - len;
    }
    out
}

/// Draws `pts` as lines (solid) or dots three dots apart (dotted).
fn stroke_line(ctx: &mut Context, pts: &[(f64, f64)], solid: bool, dot: f64, color: Color) {
    if solid {
        for pair in pts.windows(2) {
            let ((x1, y1), (x2, y2)) = (pair[0], pair[1]);
            ctx.draw(&Segment::new(x1, y1, x2, y2, color));
        }
    } else {
        ctx.draw(&Points {
            coords: &dotted(pts, 3.0 * dot),
            color,
        });
    }
}

#[allow(clippy::too_many_arguments)]
fn canvas(
    w: &WingbeatState,
    p: &Picture,
    extent: &[[f64; 2]; 3],
    view: Projection,
    title: &str,
    frame: &mut Frame,
    area: Rect,
    theme: &Theme,
) {
    let block = panel(title, theme);
    let inner = block.inner(area);
    let (xb, yb) = bounds(extent, view, inner);
    let sides: &[fn(Point) -> Point] = if view != Projection::Side {
        &[|q| q, mirror]
    } else {
        &[|q| q]
    };
    let painting = Painting {
        w,
        p,
        view,
        sides,
        // Data units per Braille dot (two dots per cell width).
        dot: (xb[1] - xb[0]) / (2.0 * f64::from(inner.width.max(1))),
        c: colours(theme),
        theme,
    };
    frame.render_widget(
        Canvas::default()
            .block(block)
            .marker(Marker::Braille)
            .x_bounds(xb)
            .y_bounds(yb)
            .paint(|ctx| painting.paint(ctx)),
        area,
    );
}

/// What one canvas paints: picture `p` of `w` in `view`, on every one of
/// `sides` (both wings, or the left one alone in the side view), `dot`
/// data units a Braille dot.
struct Painting<'a> {
    w: &'a WingbeatState,
    p: &'a Picture,
    view: Projection,
    sides: &'a [fn(Point) -> Point],
    dot: f64,
    c: Colours,
    theme: &'a Theme,
}

impl Painting<'_> {
    /// The faint postures, then a layer above the paths, then a layer above
    /// the current posture and the numbers.
    fn paint(&self, ctx: &mut Context) {
        self.faint_postures(ctx);
        ctx.layer();
        self.paths(ctx);
        ctx.layer();
        self.current_posture(ctx);
    }

    /// Lines for the downstroke, dots for the upstroke, and their colours.
    fn style_of(&self, s: Stroke) -> (bool, Color) {
        match s {
            Stroke::Upstroke => (false, self.c.up),
            _ => (true, self.c.down),
        }
    }

    /// The outline of `posture` on every side.
    fn outline(&self, ctx: &mut Context, posture: &Posture, solid: bool, color: Color) {
        for side in self.sides {
            let outline: Vec<(f64, f64)> = posture
                .outline()
                .into_iter()
                .map(|q| project(self.view, side(q)))
                .collect();
            stroke_line(ctx, &outline, solid, self.dot, color);
        }
    }

    /// Faint numbered postures.
    fn faint_postures(&self, ctx: &mut Context) {
        for n in 0..POSTURES {
            let f = &self.p.frames[n * FRAMES / POSTURES];
            let (solid, color) = self.style_of(f.stroke);
            self.outline(ctx, f, solid, color);
        }
    }

    /// Tip and wrist paths, split where the half-stroke changes.
    fn paths(&self, ctx: &mut Context) {
        let (p, view) = (self.p, self.view);
        for side in self.sides {
            for (pick, wrist) in [(0usize, false), (1, true)] {
                let at = |i: usize| {
                    let s = &p.paths[i % p.paths.len()];
                    project(view, side(if pick == 0 { s.tip } else { s.wrist }))
                };
                let n = p.paths.len();
                let last = if p.flapping && !self.w.still_air {
                    n
                } else {
                    n - 1
                };
                for i in 0..last {
                    let (solid, color) = self.style_of(p.paths[i].stroke);
                    let color = if wrist { self.c.wrist } else { color };
                    stroke_line(ctx, &[at(i), at(i + 1)], solid, self.dot, color);
                }
            }
        }
    }

    /// The current posture, and the numbers of the faint ones.
    fn current_posture(&self, ctx: &mut Context) {
        let (p, view, theme) = (self.p, self.view, self.theme);
        let now = &p.frames[self.w.frame % p.frames.len()];
        self.outline(ctx, now, true, self.c.now);
        for n in 0..POSTURES {
            let (x, y) = project(view, p.frames[n * FRAMES / POSTURES].pose.tip);
            ctx.print(x, y, Span::styled((n + 1).to_string(), theme.dim()));
        }
        let (x, y) = project(view, now.pose.tip);
        ctx.print(x, y, Span::styled("●", theme.key()));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_contain_the_box_in_every_view() {
        let extent = [[-0.1, 0.3], [0.0, 0.32], [-0.2, 0.2]];
        for view in Projection::ALL {
            let (xb, yb) = bounds(&extent, view, Rect::new(0, 0, 40, 12));
            let (lo, hi) = (
                project(view, [-0.1, 0.0, -0.2]),
                project(view, [0.3, 0.32, 0.2]),
            );
            assert!(xb[0] <= lo.0 && xb[1] >= hi.0, "{view:?}");
            assert!(yb[0] <= lo.1 && yb[1] >= hi.1, "{view:?}");
        }
    }

    #[test]
    fn dotted_lines_are_evenly_spaced() {
        let pts = dotted(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)], 0.25);
        assert_eq!(pts.len(), 9);
        assert_eq!(pts[4], (1.0, 0.0));
        assert_eq!(pts[8], (1.0, 1.0));
    }
}
