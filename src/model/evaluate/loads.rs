//! After the momentum iteration has converged: the torque about x2 (eq 48)
//! and the spanwise force from the group sums of the last pass (step 5 of
//! [`super`]), and the angle of attack and local speed of every element,
//! recorded for the histories.

use super::WingModel;
use crate::model::variant::Variant;
use crate::model::workspace::Workspace;

/// Per element and time point `[n * N_j + j]`, recorded for the histories.
pub(in crate::model) struct ElementRecord {
    /// Angle of attack α (rad).
    pub(in crate::model) alpha_rad: Vec<f64>,
    /// Local speed |u4| (m/s).
    pub(in crate::model) speed_ms: Vec<f64>,
}

impl WingModel {
    /// Per-time-point torque about x2 (eq 48) and spanwise force from the
    /// group sums of the last pass (zero without aerodynamics).
    pub(super) fn finish_loads(&self, ws: &mut Workspace, aerodynamics: bool) {
        let n_t = ws.beat.len();
        let Workspace {
            beat,
            groups,
            loads,
            ..
        } = ws;
        for v in [&mut loads.torque, &mut loads.force_y2] {
            v.resize(n_t, 0.0);
        }
        if !aerodynamics {
            for v in loads
                .force1
                .iter_mut()
                .chain([&mut loads.torque, &mut loads.force_y2])
            {
                v.fill(0.0);
            }
            return;
        }
        // Group by group over the time points (loops that vectorise), the
        // same operations per time point as a sum starting from 0.
        let wrist = self.elements.wrist_m;
        let (torque, force_y2) = (&mut loads.torque[..n_t], &mut loads.force_y2[..n_t]);
        let e = &beat.extension[..n_t];
        for (g, field) in groups.iter().enumerate() {
            let [sfx, sfz, srfx, srfz] = field.sums.each_ref().map(|s| &s[..n_t]);
            // Elevation axes: F2 = Nᵀ F4, N = R_θ (arm) or R_σ R_θ (hand).
            let b = |row: usize, col: usize| &beat.elevation_to_blade[g].entry(row, col)[..n_t];
            let (b01, b21, b02, b22) = (b(0, 1), b(2, 1), b(0, 2), b(2, 2));
            if g == 0 {
                // Arm: p2 = (0, e r, 0).
                for n in 0..n_t {
                    force_y2[n] = 0.0 + (sfx[n] * b01[n] + sfz[n] * b21[n]);
                    torque[n] = 0.0 + e[n] * (srfx[n] * b02[n] + srfz[n] * b22[n]);
                }
                continue;
            }
            // Hand: p2 = (z3 sin θ, y3, z3 cos θ), y3 = e(λ cos σ + w), z3 = e λ sin σ.
            let (cs, ss) = (&beat.cos_sigma[..n_t], &beat.sin_sigma[..n_t]);
            let ct = &beat.cos_pronation[..n_t];
            for n in 0..n_t {
                force_y2[n] += sfx[n] * b01[n] + sfz[n] * b21[n];
                let r_f2z = srfx[n] * b02[n] + srfz[n] * b22[n];
                let f2z = sfx[n] * b02[n] + sfz[n] * b22[n];
                let r_f2y = srfx[n] * b01[n] + srfz[n] * b21[n];
                torque[n] +=
                    e[n] * cs[n] * r_f2z + e[n] * wrist * f2z - ct[n] * e[n] * ss[n] * r_f2y;
            }
        }
    }

    /// Angle of attack (eq 46) and local speed of every element at induced
    /// velocity `v`, for the histories.
    pub(super) fn record_elements(
        &self,
        ws: &mut Workspace,
        v: [f64; 2],
        variant: Variant,
    ) -> ElementRecord {
        let n_t = ws.beat.len();
        let n_j = self.elements.len();
        let mut record = ElementRecord {
            alpha_rad: vec![0.0; n_t * n_j],
            speed_ms: vec![0.0; n_t * n_j],
        };
        if !variant.has_aerodynamics() {
            return record;
        }
        Self::set_induced_velocity(ws, v);
        for j in 0..n_j {
            let (hand, lever) = self.lever(j);
            let field = &ws.groups[usize::from(hand)];
            for n in 0..n_t {
                let [ux, uy, uz] =
                    [0, 1, 2].map(|a| field.velocity[a][n] + lever * field.per_lever[a][n]);
                record.alpha_rad[n * n_j + j] = f64::atan2(-uz, ux);
                record.speed_ms[n * n_j + j] = (ux * ux + uy * uy + uz * uz).sqrt();
            }
        }
        record
    }
}
