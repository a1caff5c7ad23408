//! The state of one SQP run between iterations and the named steps of
//! the iteration (module docs of [`super`]: steps 1–6 and the stopping rules).

use nalgebra::DVector;

use super::max_abs;
use crate::optimise::bfgs::{BfgsUpdate, DampedBfgs};
use crate::optimise::fallback::{compute_step, QpFailure, Step};
use crate::optimise::gradient::{derivatives, Derivatives};
use crate::optimise::kkt::{free_multipliers, kkt_residual};
use crate::optimise::line_search::{
    backtrack, directional_derivative, directional_derivative_linearised, merit, Accepted,
    LineSearch, Search,
};
use crate::optimise::problem::{Evaluation, Evaluator, Problem};
use crate::optimise::qp::QpInput;
use crate::optimise::result::{SqpDiagnostics, StopReason};
use crate::optimise::settings::SqpSettings;

/// The state of one run between iterations.
pub(super) struct Iterate<'s> {
    settings: &'s SqpSettings,
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// The iterate x_k and its evaluation.
    pub(super) x: Vec<f64>,
    pub(super) eval: Evaluation,
    bfgs: DampedBfgs,
    /// Penalty weights μ of the merit function.
    mu: DVector<f64>,
    /// QP multipliers λ_{k+1} (used in the BFGS y).
    lambda: DVector<f64>,
    /// The multipliers reported (λ or least squares, whichever certifies more).
    pub(super) reported: DVector<f64>,
    /// Bound multipliers ν implied by `reported`.
    pub(super) nu: DVector<f64>,
    /// KKT residual at x_k.
    pub(super) kkt: f64,
    /// The previous iterate and its derivatives, for the BFGS update.
    prev: Option<(Vec<f64>, Derivatives)>,
    /// The last accepted step barely moved without halving ‖c‖∞.
    stalled: bool,
    /// Best KKT residual and ‖c‖∞ so far, and iterations since progress.
    best_kkt: f64,
    best_feas: f64,
    idle: usize,
    /// The last accepted step was elastic.
    last_elastic: bool,
    pub(super) iterations: usize,
    pub(super) diag: SqpDiagnostics,
    /// While polishing ([`SqpSettings::polish`]): the last iterate that met
    /// the run's tolerances, and the iteration of the first.
    converged: Option<(Converged, usize)>,
}

/// An iterate that met the run's tolerances, with what it reports.
struct Converged {
    x: Vec<f64>,
    eval: Evaluation,
    reported: DVector<f64>,
    nu: DVector<f64>,
    kkt: f64,
}

impl<'s> Iterate<'s> {
    pub(super) fn new(
        settings: &'s SqpSettings,
        lower: Vec<f64>,
        upper: Vec<f64>,
        x: Vec<f64>,
        eval: Evaluation,
        m: usize,
    ) -> Self {
        let n = x.len();
        Iterate {
            settings,
            lower,
            upper,
            x,
            eval,
            bfgs: DampedBfgs::new(n),
            mu: DVector::zeros(m),
            lambda: DVector::zeros(m),
            reported: DVector::zeros(m),
            nu: DVector::zeros(n),
            kkt: f64::INFINITY,
            prev: None,
            stalled: false,
            best_kkt: f64::INFINITY,
            best_feas: f64::INFINITY,
            idle: 0,
            last_elastic: false,
            iterations: 0,
            diag: SqpDiagnostics::default(),
            converged: None,
        }
    }

    /// Step 1: g_k and J_k at x_k (`None` if the model failed).
    pub(super) fn derivatives<P: Problem + ?Sized>(
        &self,
        ev: &Evaluator<'_, P>,
    ) -> Option<Derivatives> {
        derivatives(
            ev,
            &self.x,
            &self.eval,
            &self.lower,
            &self.upper,
            self.settings.fd_step,
            self.settings.forward_differences,
        )
    }

    /// Step 2: damped BFGS with s = x_k − x_{k−1},
    /// y = g_k − g_{k−1} + (J_k − J_{k−1})ᵀλ_k.
    pub(super) fn update_hessian(&mut self, deriv: &Derivatives) {
        let Some((xp, dp)) = self.prev.take() else {
            return;
        };
        let n = self.x.len();
        let s = DVector::from_iterator(n, self.x.iter().zip(&xp).map(|(a, b)| a - b));
        let y = (&deriv.gradient - &dp.gradient)
            + (&deriv.jacobian - &dp.jacobian).transpose() * &self.lambda;
        match self.bfgs.update(&s, &y) {
            BfgsUpdate::Damped => self.diag.damped_updates += 1,
            BfgsUpdate::Reset => self.diag.hessian_resets += 1,
            BfgsUpdate::Updated | BfgsUpdate::Skipped => {}
        }
    }

    /// Steps 3–6 from x_k with ‖c(x_k)‖∞ = `feas`: the accepted step and
    /// whether it was elastic, or why the run stops (converged, a limit, a
    /// stall, a failed QP). A failed line search resets B and tries once more.
    pub(super) fn step<P: Problem + ?Sized>(
        &mut self,
        ev: &Evaluator<'_, P>,
        deriv: &Derivatives,
        feas: f64,
    ) -> Result<(Accepted, bool), StopReason> {
        let c = DVector::from_column_slice(&self.eval.constraints);
        let (d_lower, d_upper) = self.step_box();
        let mut reset_here = false;
        loop {
            let input = QpInput {
                hessian: self.bfgs.matrix(),
                gradient: &deriv.gradient,
                jacobian: &deriv.jacobian,
                constraints: &c,
                lower: &d_lower,
                upper: &d_upper,
                trust: None,
                method: self.settings.qp_method,
            };
            let mut step = match compute_step(input, &self.lambda, self.mu.amax(), &mut self.diag) {
                Ok(s) => s,
                Err(QpFailure::Retry(_)) if !reset_here => {
                    self.diag.qp_retries += 1;
                    self.reset_hessian();
                    reset_here = true;
                    continue;
                }
                Err(QpFailure::Retry(msg)) | Err(QpFailure::Final(msg)) => {
                    return Err(StopReason::QpFailed(msg));
                }
            };
            snap_to_bounds(&mut step.qp.d, &self.x, &self.lower, &self.upper);
            self.test_convergence(deriv, &step.qp.lambda, feas);
            self.check_stop(ev, &step, feas)?;
            self.update_penalty(&step);
            match self.line_search(ev, deriv, &c, &step) {
                Search::Accepted(a) => return Ok((a, step.rho.is_some())),
                Search::Failed { failed_evaluations } => {
                    self.diag.failed_evaluations += failed_evaluations;
                    if reset_here || self.bfgs.updates() == 0 {
                        return Err(self.stall(step.rho.is_some(), feas));
                    }
                    self.reset_hessian();
                    reset_here = true;
                }
            }
        }
    }

    /// The box of steps d: the bounds of x, capped at `max_step` each way.
    fn step_box(&self) -> (DVector<f64>, DVector<f64>) {
        let cap = self.settings.max_step;
        let n = self.x.len();
        let lower = self
            .lower
            .iter()
            .zip(&self.x)
            .map(|(l, x)| (l - x).max(-cap));
        let upper = self
            .upper
            .iter()
            .zip(&self.x)
            .map(|(u, x)| (u - x).min(cap));
        (
            DVector::from_iterator(n, lower),
            DVector::from_iterator(n, upper),
        )
    }

    fn reset_hessian(&mut self) {
        self.diag.hessian_resets += 1;
        self.bfgs.reset();
    }

    /// Step 4: the KKT residual at x_k (where ‖c‖∞ = `feas`) with the QP's
    /// multipliers, or with least-squares ones when they certify more (see
    /// the module docs). While polishing, a feasible iterate asks the second
    /// opinion up to the polishing tolerance: that changes the residual only
    /// at iterates that meet the run's tolerances either way.
    fn test_convergence(&mut self, deriv: &Derivatives, qp_lambda: &DVector<f64>, feas: f64) {
        let s = self.settings;
        let tol = match &s.polish {
            Some(p) if feas <= s.tol_feasibility => p.tol_optimality,
            _ => s.tol_optimality,
        };
        let (x, lower, upper) = (&self.x, &self.lower, &self.upper);
        self.lambda.clone_from(qp_lambda);
        let (mut res, mut implied) = kkt_residual(deriv, &self.lambda, x, lower, upper);
        self.reported.clone_from(&self.lambda);
        if res.amax() > tol {
            // second opinion, independent of the QP's accuracy
            if let Some(ls) = free_multipliers(deriv, x, lower, upper) {
                let (res_ls, implied_ls) = kkt_residual(deriv, &ls, x, lower, upper);
                if res_ls.amax() < res.amax() {
                    (res, implied, self.reported) = (res_ls, implied_ls, ls);
                }
            }
        }
        self.nu = implied;
        self.kkt = res.amax();
    }

    /// The stopping rules, in order: converged (or polished), stalled,
    /// idle, the iteration and evaluation limits, and a QP step too short
    /// to take.
    fn check_stop<P: Problem + ?Sized>(
        &mut self,
        ev: &Evaluator<'_, P>,
        step: &Step,
        feas: f64,
    ) -> Result<(), StopReason> {
        let s = self.settings;
        if self.kkt <= s.tol_optimality && feas <= s.tol_feasibility {
            self.polish(feas)?;
        }
        if let (Some(p), Some((_, first))) = (&s.polish, &self.converged) {
            if self.iterations - first >= p.max_iterations {
                return Err(StopReason::MaxIterations);
            }
        }
        if self.stalled {
            return Err(self.stall(self.last_elastic, feas));
        }
        if self.idle >= s.stall_iterations {
            return Err(StopReason::Stalled);
        }
        if self.iterations >= s.max_iterations {
            return Err(StopReason::MaxIterations);
        }
        if ev.count() >= s.max_evaluations {
            return Err(StopReason::MaxEvaluations);
        }
        // a tiny step is still worth taking while it corrects feasibility
        if step.qp.d.amax() <= s.tol_step && (step.rho.is_some() || feas <= s.tol_feasibility) {
            return Err(self.stall(step.rho.is_some(), feas));
        }
        Ok(())
    }

    /// At an iterate that meets the run's tolerances: stop `Converged`, or
    /// while polishing keep it and go on, unless it meets the polishing
    /// tolerances (the polishing budget is [`Self::check_stop`]'s).
    fn polish(&mut self, feas: f64) -> Result<(), StopReason> {
        let Some(p) = self.settings.polish else {
            return Err(StopReason::Converged);
        };
        let first = self.converged.as_ref().map_or(self.iterations, |c| c.1);
        self.converged = Some((
            Converged {
                x: self.x.clone(),
                eval: self.eval.clone(),
                reported: self.reported.clone(),
                nu: self.nu.clone(),
                kkt: self.kkt,
            },
            first,
        ));
        if self.kkt <= p.tol_optimality && feas <= p.tol_feasibility {
            return Err(StopReason::Converged);
        }
        Ok(())
    }

    /// The stop to report for a run that stopped with `stop`: a polishing
    /// run that stopped short of the polishing tolerances goes back to the
    /// last iterate that met its own and reports it `Converged`.
    pub(super) fn settle(&mut self, stop: StopReason) -> StopReason {
        let keep = matches!(
            stop,
            StopReason::Converged | StopReason::Cancelled | StopReason::Halted
        );
        match self.converged.take() {
            Some((c, _)) if !keep => {
                self.x = c.x;
                self.eval = c.eval;
                self.reported = c.reported;
                self.nu = c.nu;
                self.kkt = c.kkt;
                StopReason::Converged
            }
            _ => stop,
        }
    }

    /// Why a run that cannot move on stops.
    fn stall(&self, elastic: bool, feas: f64) -> StopReason {
        if elastic && feas > self.settings.tol_feasibility {
            StopReason::LocallyInfeasible
        } else {
            StopReason::StepTooSmall
        }
    }

    /// Step 5: μⱼ ← max(|λⱼ|, ½(μⱼ + |λⱼ|)), or all μⱼ ← ρ after an elastic QP.
    fn update_penalty(&mut self, step: &Step) {
        match step.rho {
            Some(rho) => self.mu.fill(rho),
            None => {
                for (w, l) in self.mu.iter_mut().zip(self.lambda.iter()) {
                    *w = l.abs().max(0.5 * (*w + l.abs()));
                }
            }
        }
    }

    /// Step 6: Armijo backtracking on φ(x; μ) along the QP step, when it
    /// descends (D(φ; d) < 0).
    fn line_search<P: Problem + ?Sized>(
        &self,
        ev: &Evaluator<'_, P>,
        deriv: &Derivatives,
        c: &DVector<f64>,
        step: &Step,
    ) -> Search {
        let d = &step.qp.d;
        let slope = match step.rho {
            Some(_) => directional_derivative(&deriv.gradient, &deriv.jacobian, c, d, &self.mu),
            None => directional_derivative_linearised(&deriv.gradient, c, d, &self.mu),
        };
        if slope >= 0.0 {
            return Search::Failed {
                failed_evaluations: 0,
            };
        }
        let ls = LineSearch {
            x: &self.x,
            d,
            jacobian: &deriv.jacobian,
            phi0: merit(&self.eval, &self.mu),
            slope,
            mu: &self.mu,
            lower: &self.lower,
            upper: &self.upper,
            max_backtracks: self.settings.max_backtracks,
            min_step: self.settings.tol_step,
        };
        backtrack(ev, &ls)
    }

    /// Move to the accepted point and keep the books: diagnostics, the
    /// stall test (moved ≤ tol_step without halving ‖c‖∞) and progress
    /// (KKT residual or ‖c‖∞ below half their best, or merit decrease).
    pub(super) fn accept(
        &mut self,
        accepted: Accepted,
        elastic: bool,
        deriv: Derivatives,
        feas: f64,
    ) {
        let diag = &mut self.diag;
        diag.failed_evaluations += accepted.failed_evaluations;
        diag.second_order_corrections += usize::from(accepted.second_order);
        diag.full_steps += usize::from(accepted.alpha == 1.0);
        diag.elastic_steps += usize::from(elastic);
        self.last_elastic = elastic;
        let moved = self
            .x
            .iter()
            .zip(&accepted.x)
            .fold(0.0_f64, |a, (p, q)| a.max((p - q).abs()));
        let new_feas = max_abs(&accepted.eval.constraints);
        self.stalled = moved <= self.settings.tol_step && new_feas > 0.5 * feas;
        let (phi0, phi1) = (merit(&self.eval, &self.mu), merit(&accepted.eval, &self.mu));
        let progress = self.kkt < 0.5 * self.best_kkt
            || feas < 0.5 * self.best_feas
            || phi1 < phi0 - 1e-8 * phi0.abs();
        self.idle = if progress { 0 } else { self.idle + 1 };
        self.best_kkt = self.best_kkt.min(self.kkt);
        self.best_feas = self.best_feas.min(feas);
        self.prev = Some((std::mem::replace(&mut self.x, accepted.x), deriv));
        self.eval = accepted.eval;
        self.iterations += 1;
    }
}

/// Distance (scaled units) within which a QP step's end point is moved
/// exactly onto a bound.
const SNAP: f64 = 1e-9;

/// Put x + d exactly on any bound it comes within [`SNAP`] of. The
/// interior-point QP leaves active bounds ≈ 1e-13 unsatisfied in either
/// direction; near a solution with a large bound multiplier ν that tiny
/// move off the bound costs ν·1e-13 in f, more than the step gains, and
/// makes the direction spuriously uphill.
fn snap_to_bounds(d: &mut DVector<f64>, x: &[f64], lower: &[f64], upper: &[f64]) {
    for i in 0..x.len() {
        let end = x[i] + d[i];
        if (end - lower[i]).abs() <= SNAP {
            d[i] = lower[i] - x[i];
        } else if (end - upper[i]).abs() <= SNAP {
            d[i] = upper[i] - x[i];
        }
    }
}
