//! Drawing 3-D positions on a Braille canvas: the three orthographic
//! projections of the thesis's figures and bounds that keep one metre the
//! same length across and up the screen.

use ratatui::layout::Rect;

use crate::model::geometry::Point;

/// An orthographic view of freestream (body) axes `x0` forward, `y0` to the
/// left wing, `z0` up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Projection {
    /// Side view, looking along `+y0` from the right: `x0` across, `z0` up.
    Side,
    /// Top view, looking along `−z0`: `x0` across, `y0` up.
    Top,
    /// Front view, looking along `−x0` (from ahead of the bird): `y0` across
    /// (the modelled left wing on the viewer's right), `z0` up.
    Front,
}

impl Projection {
    /// The views in the order the `v` key cycles them.
    pub const ALL: [Projection; 3] = [Projection::Side, Projection::Top, Projection::Front];

    /// Name on screen.
    pub fn name(self) -> &'static str {
        match self {
            Projection::Side => "side",
            Projection::Top => "top",
            Projection::Front => "front",
        }
    }

    /// Names of the horizontal and vertical screen axes.
    pub fn axis_names(self) -> (&'static str, &'static str) {
        match self {
            Projection::Side => ("x0", "z0"),
            Projection::Top => ("x0", "y0"),
            Projection::Front => ("y0", "z0"),
        }
    }

    /// Screen coordinates `(across, up)` of `p` (m).
    pub fn project(self, p: &Point) -> (f64, f64) {
        match self {
            Projection::Side => (p[0], p[2]),
            Projection::Top => (p[0], p[1]),
            Projection::Front => (p[1], p[2]),
        }
    }

    /// The next view.
    pub fn next(self) -> Projection {
        let i = Projection::ALL.iter().position(|&p| p == self).unwrap_or(0);
        Projection::ALL[(i + 1) % Projection::ALL.len()]
    }
}

/// Range `[min, max]` of the projected points, or `None` if there are none
/// (or none is finite).
pub fn extent<'a>(
    projection: Projection,
    points: impl IntoIterator<Item = &'a Point>,
) -> Option<([f64; 2], [f64; 2])> {
    let mut x = [f64::INFINITY, f64::NEG_INFINITY];
    let mut y = [f64::INFINITY, f64::NEG_INFINITY];
    for p in points {
        let (a, b) = projection.project(p);
        if !(a.is_finite() && b.is_finite()) {
            continue;
        }
        x = [x[0].min(a), x[1].max(a)];
        y = [y[0].min(b), y[1].max(b)];
    }
    (x[0] <= x[1]).then_some((x, y))
}

/// Canvas bounds that show `x` × `y` (m) in `area` with equal scaling.
///
/// A Braille cell is 2 × 4 dots and a terminal cell is about twice as tall
/// as it is wide, so one dot is square: the metres per dot are the larger
/// of `Δx / (2 w)` and `Δy / (4 h)`, and both bounds are widened about
/// their centres to that scale. A 5 % margin keeps lines off the border.
pub fn equal_bounds(area: Rect, x: [f64; 2], y: [f64; 2]) -> ([f64; 2], [f64; 2]) {
    let dots_x = (2 * area.width.max(1)) as f64;
    let dots_y = (4 * area.height.max(1)) as f64;
    let span_x = (x[1] - x[0]).max(1e-9);
    let span_y = (y[1] - y[0]).max(1e-9);
    let per_dot = 1.05 * (span_x / dots_x).max(span_y / dots_y);
    let half_x = 0.5 * per_dot * dots_x;
    let half_y = 0.5 * per_dot * dots_y;
    let cx = 0.5 * (x[0] + x[1]);
    let cy = 0.5 * (y[0] + y[1]);
    ([cx - half_x, cx + half_x], [cy - half_y, cy + half_y])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_bounds_give_one_scale_per_dot_both_ways() {
        let area = Rect::new(0, 0, 40, 10);
        let (x, y) = equal_bounds(area, [-1.0, 1.0], [0.0, 0.5]);
        let per_dot_x = (x[1] - x[0]) / 80.0;
        let per_dot_y = (y[1] - y[0]) / 40.0;
        assert!((per_dot_x - per_dot_y).abs() < 1e-12 * per_dot_x);
        assert!(x[0] <= -1.0 && x[1] >= 1.0 && y[0] <= 0.0 && y[1] >= 0.5);
    }

    #[test]
    fn front_view_puts_the_left_wing_on_the_viewers_right() {
        let left_tip = [0.0, 0.3, 0.1];
        assert_eq!(Projection::Front.project(&left_tip), (0.3, 0.1));
        assert_eq!(Projection::Side.project(&left_tip), (0.0, 0.1));
        assert_eq!(Projection::Top.project(&left_tip), (0.0, 0.3));
    }
}
