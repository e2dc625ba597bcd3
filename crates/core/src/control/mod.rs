//! Controllers: the [`Controller`] trait the loop drives, the adaptive law shared by every
//! adaptive controller ([`AdaptiveLaw`]: Theta-hat, Gamma, E1 = B^T P E, the robust
//! modifications, the monitors; eq. 7 and 16), the adaptive controllers, which compute only their
//! regressor and output, the adaptive controllers of the literature (MRAC, L1, the Gaussian RBF
//! network, Wang's indirect and an observer-based output-feedback fuzzy controller) and the
//! baselines.

pub mod adaptation;
pub mod adaptive_fuzzy;
pub mod adaptive_general;
pub mod baselines;
pub mod estimator;
pub mod filtered_error;
pub mod gaussian_basis;
pub mod l1;
pub mod law;
pub(crate) mod law_controller;
pub mod linalg;
pub mod mrac;
pub mod observer_fuzzy;
pub mod rbf_nn;
pub mod real;
pub mod reference_model;
pub mod regressor_adaptive;
pub mod wang_indirect;

pub use adaptation::{Adaptation, Modification};
pub use adaptive_fuzzy::AdaptiveFuzzyController;
pub use adaptive_general::AdaptiveGeneralController;
pub use estimator::{ErrorEstimator, Estimator};
pub use filtered_error::FilteredError;
pub use gaussian_basis::GaussianGrid;
pub use l1::L1Controller;
pub use law::{AdaptiveLaw, Regressor};
pub use mrac::Mrac;
pub use observer_fuzzy::ObserverFuzzyController;
pub use rbf_nn::RbfNetworkController;
pub use real::Real;
pub use reference_model::ReferenceModel;
pub use wang_indirect::WangIndirectController;
pub use regressor_adaptive::RegressorAdaptiveController;

use alloc::{boxed::Box, vec::Vec};

/// What a controller sees at one evaluation.
#[derive(Clone, Copy, Debug)]
pub struct StepInput<'a> {
    /// Time (s).
    pub t: f64,
    /// Measured plant state (after noise and quantisation), length = plant dimension.
    pub y: &'a [f64],
    /// Reference x*_1 .. x*_n followed by x*_n' (length n + 1), n the tracked order.
    pub reference: &'a [f64],
    /// Tracking error e = x - x* on the tracked states (length n).
    pub e: &'a [f64],
}

/// A feedback controller, possibly adaptive, with its adaptive parameters Theta-hat exposed so
/// that the loop can either hold them (sampled-data mode, [`step`](Controller::step)) or
/// integrate them with the plant (continuous mode, [`evaluate`](Controller::evaluate)).
pub trait Controller: Send + ControllerClone {
    /// The adapted parameters Theta-hat (empty for a fixed controller). Required, as the other
    /// methods that an adaptive controller must get right are: with a silent default, a
    /// controller that forgot one would run and never adapt, leave its constraint set, or keep
    /// its state from one run to the next.
    fn params(&self) -> &[f64];
    fn params_mut(&mut self) -> &mut [f64];
    /// Control output at the current parameters, and the adaptation law's rate
    /// Theta-hat' into `theta_dot` (length `params().len()`). Updates the monitors.
    fn evaluate(&mut self, input: &StepInput<'_>, theta_dot: &mut [f64]) -> crate::Result<f64>;
    /// One control period of sampled-data operation (Algorithm 1, steps 3-6): the output at
    /// the current parameters, then Theta-hat <- Theta-hat + Ts Theta-hat'. Required: an adaptive
    /// controller that fell back on [`evaluate`](Controller::evaluate) would never adapt. A
    /// controller without parameters returns its output.
    fn step(&mut self, input: &StepInput<'_>, ts: f64) -> crate::Result<f64>;
    /// The number of tracking errors the controller takes (the order n of its error dynamics),
    /// or None when it reads only the first few and takes any number beyond them (PID, LQR).
    fn order(&self) -> Option<usize> {
        None
    }
    /// Check one step's input and period before the step: the period finite and > 0, the error
    /// of the controller's order and the reference of that order plus one. A step of the wrong
    /// length would otherwise index past the controller's matrices; a NaN, infinite, zero or
    /// negative period would silently corrupt Theta-hat.
    fn check_step(&self, input: &StepInput<'_>, ts: f64) -> crate::Result<()> {
        if !(ts.is_finite() && ts > 0.0) {
            return Err(crate::Error::new("ts", alloc::format!("must be a finite period > 0 s, got {ts}")));
        }
        if let Some(n) = self.order() {
            crate::error::check::len_of("e", input.e.len(), n, "one per tracked state of the controller's order")?;
            crate::error::check::len_of("reference", input.reference.len(), n + 1, "x*_1..x*_n and x*_n'")?;
        }
        Ok(())
    }
    /// E1 = B^T P E at the last evaluation (0, the default, for controllers without one).
    fn e1(&self) -> f64 {
        0.0
    }
    /// The controller's Lyapunov monitor at the last evaluation (0 by default).
    fn lyapunov(&self) -> f64 {
        0.0
    }
    /// The regressor Psi at the last evaluation, for the persistent-excitation monitor (Remark 1);
    /// empty for controllers that do not expose one (the loop then logs none).
    fn regressor(&self) -> &[f64] {
        &[]
    }
    /// Continuous mode: bring integrated parameters back onto the adaptation law's constraint set
    /// after each RK4 step (projection modifications; a no-op otherwise). The projected rate keeps
    /// Theta-hat on the set in exact arithmetic; this removes the integration error.
    fn constrain(&self, theta: &mut [f64]);
    /// Whether the controller can run in the continuous-time mode (a controller with a
    /// sampled-data-only part, e.g. the filtered dead zone, says why not: the loop refuses the run).
    fn check_continuous(&self) -> crate::Result<()>;
    /// Back to the initial parameters and internal state.
    fn reset(&mut self);
    /// The internal state beyond Theta-hat that later steps depend on (the filtered dead zone's
    /// low-pass E1, a swing-up's phase, ...), so that a copy with the same parameters and state
    /// continues exactly as the original; empty for a controller whose steps depend on its
    /// parameters and the input only. Monitors recomputed at every evaluation are not part of
    /// it. Required: a controller that left a state out would resume differently after a copy.
    fn state(&self) -> Vec<f64>;
    /// Restore a [`state`](Controller::state) (of the same length; the controller is unchanged
    /// on an error).
    fn set_state(&mut self, state: &[f64]) -> crate::Result<()>;
    /// The controller as [`Any`](core::any::Any) when the loop knows its concrete type, so that
    /// a run of it is compiled for that type (its step inlined into the loop); None (the
    /// default) runs the controller through its trait object.
    fn as_any_mut(&mut self) -> Option<&mut dyn core::any::Any> {
        None
    }
}

/// A boxed copy of a controller (a simulation works on a copy); implemented for every `Clone`
/// controller.
pub trait ControllerClone {
    fn box_clone(&self) -> Box<dyn Controller>;
}

impl<T: Controller + Clone + 'static> ControllerClone for T {
    fn box_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}
