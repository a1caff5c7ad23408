//! What one inverse dynamic evaluation returns.

use serde::Serialize;

use super::momentum::Convergence;

/// Means and metrics of one wingbeat (docs/model.md#bird-balance, docs/model.md#metrics).
///
/// `fx_n` and `fz_n` are the mean forces on both wings in freestream axes;
/// `fy_n` is the mean lateral force on the modelled (left) wing only (it
/// cancels between the mirror pair).
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Evaluation {
    /// Mean axial force on both wings `F̄x0` (N).
    pub fx_n: f64,
    /// Mean lateral force on one wing `F̄y0` (N).
    pub fy_n: f64,
    /// Mean normal force on both wings `F̄z0` (N).
    pub fz_n: f64,
    /// Mean mechanical power of the bird, both wings (W).
    pub power_w: f64,
    /// Mean mechanical power of one wing (W); the thesis tabulates this.
    pub power_per_wing_w: f64,
    /// Mean rotation (shoulder) power of one wing (W).
    pub rotation_power_per_wing_w: f64,
    /// Mean retraction power of one wing (W).
    pub retraction_power_per_wing_w: f64,
    /// Body drag `D0 = ½ρV²S_b C_Db` (N, eq 9).
    pub body_drag_n: f64,
    /// Weight `m g` (N).
    pub weight_n: f64,
    /// Axial force the balance requires, `D0 + m a − m g sin β` (N, eq 5).
    pub fx_required_n: f64,
    /// Normal force the balance requires, `m g cos β` (N, eq 6).
    pub fz_required_n: f64,
    /// Advance ratio `V∞ / V_ref` (eq 66); infinite for a non-flapping wing in flight.
    pub advance_ratio: f64,
    /// Maximum tip flapping speed over the beat `V_ref` (m/s).
    pub tip_speed_ms: f64,
    /// Induced velocity `(v_x1, v_z1)` in stroke-plane axes (m/s).
    pub induced_velocity_ms: [f64; 2],
    /// Power loading `|F̄0| / P` (N/W, eq 68).
    pub power_loading_n_per_w: f64,
    /// Actuator-disk area of both wings `A_d` (m²).
    pub disk_area_m2: f64,
    /// Whether the blade-element ↔ momentum iteration converged.
    pub converged: bool,
    /// Blade-element passes used by the momentum iteration.
    pub momentum_passes: usize,
    /// Final momentum residual `|G(v) − v|` (m/s).
    pub momentum_residual_ms: f64,
    /// Time histories, when requested.
    #[serde(skip)]
    pub histories: Option<Histories>,
}

impl Evaluation {
    /// Axial balance residual `F̄x0 − (D0 + m a − m g sin β)` (N).
    pub fn fx_residual_n(&self) -> f64 {
        self.fx_n - self.fx_required_n
    }

    /// Normal balance residual `F̄z0 − m g cos β` (N).
    pub fn fz_residual_n(&self) -> f64 {
        self.fz_n - self.fz_required_n
    }

    pub(crate) fn set_convergence(&mut self, c: Convergence) {
        self.converged = c.converged;
        self.momentum_passes = c.passes;
        self.momentum_residual_ms = c.residual_ms;
    }
}

/// Time histories of one wingbeat for one wing, at the `N_t` time points.
///
/// Coefficients use `V_ref` (the maximum tip flapping speed) and the
/// outstretched area of one wing `S*` (eqs 61–65); where `V_ref = 0` (a
/// non-flapping wing) the flight speed is the reference instead.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Histories {
    /// Time since the top of the stroke (s).
    pub time_s: Vec<f64>,
    /// Wingbeat phase `t/T`.
    pub phase: Vec<f64>,
    /// Elevation angle φ (degrees).
    pub elevation_deg: Vec<f64>,
    /// Pronation angle θ (degrees).
    pub pronation_deg: Vec<f64>,
    /// Extension parameter e.
    pub extension: Vec<f64>,
    /// Axial force coefficient `C_Fx` (eq 61).
    pub cfx: Vec<f64>,
    /// Lateral force coefficient `C_Fy` (eq 62).
    pub cfy: Vec<f64>,
    /// Normal force coefficient `C_Fz` (eq 63).
    pub cfz: Vec<f64>,
    /// Shoulder (muscle) torque coefficient `C_T` (eq 64).
    pub ct: Vec<f64>,
    /// Mechanical power coefficient `C_P` (eq 65).
    pub cp: Vec<f64>,
    /// Instantaneous mechanical power of one wing (W).
    pub power_w: Vec<f64>,
    /// Aerodynamic force on one wing in freestream axes (N): x0, y0, z0.
    pub force_n: [Vec<f64>; 3],
    /// Aerodynamic torque about the elevation axis `T_a` (N m).
    pub aero_torque_nm: Vec<f64>,
    /// Muscle torque `I φ̈ − T_a` (N m).
    pub muscle_torque_nm: Vec<f64>,
    /// Spanwise position of each element on the outstretched wing (m).
    pub element_span_m: Vec<f64>,
    /// Chord of each element (m).
    pub element_chord_m: Vec<f64>,
    /// Local blade-axis speed |u4| per time point and element, `[n * N_j + j]` (m/s).
    pub element_speed_ms: Vec<f64>,
    /// Angle of attack per time point and element, `[n * N_j + j]` (degrees).
    pub alpha_deg: Vec<f64>,
    /// Section lift coefficient per time point and element, `[n * N_j + j]`.
    pub lift_coefficient: Vec<f64>,
    /// Reference speed used for the coefficients (m/s).
    pub reference_speed_ms: f64,
}

impl Histories {
    /// Number of time points.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// True when there are no time points.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Number of elements.
    pub fn element_count(&self) -> usize {
        self.element_span_m.len()
    }

    /// Angle of attack of element `j` at time point `n` (degrees).
    pub fn alpha_at(&self, n: usize, j: usize) -> f64 {
        self.alpha_deg[n * self.element_count() + j]
    }

    /// Section lift coefficient of element `j` at time point `n`.
    pub fn lift_coefficient_at(&self, n: usize, j: usize) -> f64 {
        self.lift_coefficient[n * self.element_count() + j]
    }
}
