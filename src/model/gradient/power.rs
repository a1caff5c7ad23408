//! The power of step 3 of the exact gradient ([`super`]): the bird's mean
//! power, both wings (eqs 22–26), in dual numbers, with the derivative
//! conventions at the kinks of its `|·|` (module doc of [`super`]).

use super::{Pose, D, ELEVATION, EXTENSION, N, ROUNDING};
use crate::model::evaluate::WingModel;
use crate::model::kinematics::Kinematics;
use crate::model::variant::Variant;

impl WingModel {
    /// Mean power of the bird, both wings (eqs 22–26), in dual numbers; the
    /// kinks as the module doc says.
    pub(super) fn dual_power(
        &self,
        kin: &Kinematics,
        poses: &[Pose],
        torque: &[D],
        force_y2: &[D],
        variant: Variant,
    ) -> D {
        let bird = &self.bird;
        let n_t = poses.len();
        let zero = D::constant(0.0);
        let half_rate = if kin.frequency_hz > 0.0 {
            D::variable(kin.frequency_hz, 0) * (0.5 * n_t as f64)
        } else {
            zero
        };
        let wing_mass = if variant.has_inertia() {
            bird.wing_mass_kg
        } else {
            0.0
        };
        let aero = if variant.has_aerodynamics() { 1.0 } else { 0.0 };
        let y2 = |n: usize| poses[n % n_t].e * bird.radius_of_gyration_m;
        // Central differences (eq 39 and the second difference), and the
        // size of the terms a first difference subtracts (for "zero to
        // rounding").
        let rates = |q: &dyn Fn(usize) -> D, n: usize| {
            let (p, c, x) = (q(n + n_t - 1), q(n), q(n + 1));
            let inverse_dt2 = half_rate * half_rate * 4.0;
            let first = (x - p) * half_rate;
            let second = (x - c * 2.0 + p) * inverse_dt2;
            let (a, b, m) = (p.value.abs(), x.value.abs(), c.value.abs());
            let rounding = [
                ROUNDING * (a + b) * half_rate.value,
                ROUNDING * (a + 2.0 * m + b) * inverse_dt2.value,
            ];
            (first, second, rounding)
        };
        let phi = |n: usize| poses[n % n_t].phi;
        let mut total = zero;
        for n in 0..n_t {
            let (phi_dot, phi_ddot, phi_rounding) = rates(&phi, n);
            let (y_dot, y_ddot, y_rounding) = rates(&y2, n);
            let inertia = y2(n) * y2(n) * wing_mass; // eqs 17–18
            let muscle_torque = inertia * phi_ddot - torque[n] * aero;
            let muscle_force = y_ddot * wing_mass - force_y2[n] * aero;
            let torque_rounding =
                inertia.value * phi_rounding[1] + ROUNDING * torque[n].value.abs();
            let force_rounding = wing_mass * y_rounding[1] + ROUNDING * force_y2[n].value.abs();
            let on_bound = |at: bool, k: usize, side: f64| at.then_some((k, side));
            let rotation = magnitude(
                phi_dot,
                phi_rounding[0],
                on_bound(kin.elevation_deg == 0.0, ELEVATION, 1.0),
            ) * magnitude(muscle_torque, torque_rounding, None); // eqs 22–23
            let retraction = magnitude(muscle_force, force_rounding, None)
                * magnitude(
                    y_dot,
                    y_rounding[0],
                    on_bound(kin.extension == 1.0, EXTENSION, -1.0),
                ); // eq 25
            total = total + rotation + retraction;
        }
        total * (2.0 / n_t as f64)
    }
}

/// `|x|` with the derivative conventions of the module doc: `x` within
/// `rounding` of zero is a kink (mean of the one-sided derivatives, 0), or,
/// with `boundary = (k, s)`, the point is on the boundary of variable `k`'s
/// range with the range on side `s` (±1): the one-sided derivative from
/// inside, `s |∂x/∂x_k|`.
fn magnitude(x: D, rounding: f64, boundary: Option<(usize, f64)>) -> D {
    if x.value.abs() > rounding {
        return x.abs_with_sign(x.value.signum());
    }
    let mut tangent = [0.0; N];
    if let Some((k, side)) = boundary {
        tangent[k] = side * x.tangent[k].abs();
    }
    D {
        value: x.value.abs(),
        tangent,
    }
}
