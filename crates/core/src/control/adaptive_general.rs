//! Any constant-consequent fuzzy system made adaptive: its rule consequents become Theta-hat.
//!
//! The regressor is the vector of normalised firing strengths of the general engine,
//! Psi-hat_l = w_l / sum_k w_k (eq. 13 for an arbitrary rule base), the output
//! u = Psi-hat^T Theta-hat (eq. 14) and the adaptation law the paper's
//! Theta-hat' = -Gamma Psi-hat E1 (eq. 16) with E1 = B^T P E, exactly as in
//! [`AdaptiveFuzzyController`](super::AdaptiveFuzzyController). At Theta-hat(0) = the rule
//! constants the controller's output equals the system's weighted-average output.
//! Where no rule fires, Psi-hat = 0: u = 0 and Theta-hat does not move. The robust
//! modifications of [`Modification`] apply as to the grid controller.

use super::adaptation::Modification;
use super::estimator::{set_state_with_memory, state_with_memory, step_with_estimate, ErrorEstimator, Estimator};
use super::filtered_error::FilteredError;
use super::law::{AdaptiveLaw, Regressor};
use super::{Controller, StepInput};
use crate::fuzzy::bridge::rule_constants;
use crate::fuzzy::{Engine, Workspace};
use crate::Error;
use alloc::vec::Vec;

#[derive(Clone, Debug)]
pub struct AdaptiveGeneralController {
    engine: Engine,
    ws: Workspace,
    /// Theta-hat (one consequent per rule), Gamma, P, b_hat, the modification.
    law: AdaptiveLaw,
    /// Psi-hat at the last evaluation (normalised firing strengths).
    psi: Vec<f64>,
    /// Position-only measurement: e_2 .. e_n estimated from e_1 (None: the error as given).
    estimator: Option<ErrorEstimator>,
}

impl AdaptiveGeneralController {
    /// `engine`: a single-output, constant-consequent system whose inputs are the tracking
    /// errors e_1..e_n; `p` (n x n, row-major) and `b_hat` as in eq. (16); `gamma` one value or
    /// one per rule; `theta0` None for the system's own rule constants.
    pub fn new(engine: Engine, p: Vec<f64>, b_hat: f64, gamma: Vec<f64>, theta0: Option<Vec<f64>>) -> crate::Result<Self> {
        let constants = rule_constants(&engine)?;
        let n = engine.n_inputs();
        let r = engine.n_rules();
        if r == 0 {
            return Err(Error::new("system", "has no rules"));
        }
        let filter = FilteredError::new(p, n, b_hat)?;
        let law = AdaptiveLaw::new(filter, r, gamma, "rule", theta0.unwrap_or(constants), None)?;
        let ws = engine.workspace();
        Ok(AdaptiveGeneralController { ws, law, psi: alloc::vec![0.0; r], engine, estimator: None })
    }

    /// A robust modification of eq. (16) (validated against Theta-hat(0)); see [`Modification`].
    pub fn with_modification(mut self, m: Modification) -> crate::Result<Self> {
        self.law.set_modification(m)?;
        Ok(self)
    }

    pub fn modification(&self) -> &Modification {
        self.law.modification()
    }

    /// Estimate e_2 .. e_n from e_1 inside the controller, as
    /// [`AdaptiveFuzzyController::with_estimator`](super::AdaptiveFuzzyController::with_estimator).
    pub fn with_estimator(mut self, kind: Estimator) -> crate::Result<Self> {
        self.estimator = Some(ErrorEstimator::for_controller(kind, self.engine.n_inputs())?);
        Ok(self)
    }

    /// The error estimator, when the controller measures e_1 only.
    pub fn estimator(&self) -> Option<&ErrorEstimator> {
        self.estimator.as_ref()
    }
    /// The error estimator, to save or restore its memory with the controller's state.
    pub fn estimator_mut(&mut self) -> Option<&mut ErrorEstimator> {
        self.estimator.as_mut()
    }

    /// The adaptive law (Theta-hat, Gamma, the modification, the monitors).
    pub fn law(&self) -> &AdaptiveLaw {
        &self.law
    }
    pub fn engine(&self) -> &Engine {
        &self.engine
    }
    pub fn theta0(&self) -> &[f64] {
        self.law.theta0()
    }

    /// Psi-hat at `e` into `out` (length n_rules).
    pub fn regressor_at(&mut self, e: &[f64], out: &mut [f64]) -> crate::Result<()> {
        self.update_psi(e)?;
        out.copy_from_slice(&self.psi);
        Ok(())
    }

    fn update_psi(&mut self, e: &[f64]) -> crate::Result<()> {
        self.engine.firing(e, &mut self.ws, &mut self.psi)?;
        let total: f64 = self.psi.iter().sum();
        if total > 0.0 {
            let inv = 1.0 / total;
            self.psi.iter_mut().for_each(|v| *v *= inv);
        }
        Ok(())
    }

    fn step_on(&mut self, e: &[f64], ts: f64) -> crate::Result<f64> {
        self.update_psi(e)?;
        let e1 = self.law.observe_with_error_energy(e);
        let u: f64 = self.psi.iter().zip(self.law.theta()).map(|(a, b)| a * b).sum();
        self.law.step(Regressor::Dense(&self.psi), e1, ts);
        Ok(u)
    }
}

impl Controller for AdaptiveGeneralController {
    fn order(&self) -> Option<usize> {
        Some(self.law.filter().order())
    }
    fn params(&self) -> &[f64] {
        self.law.theta()
    }
    fn params_mut(&mut self) -> &mut [f64] {
        self.law.theta_mut()
    }
    fn evaluate(&mut self, input: &StepInput<'_>, theta_dot: &mut [f64]) -> crate::Result<f64> {
        self.update_psi(input.e)?;
        let e1 = self.law.observe_with_error_energy(input.e);
        let mut u = 0.0;
        for (p, t) in self.psi.iter().zip(self.law.theta()) {
            u += p * t;
        }
        self.law.rate(Regressor::Dense(&self.psi), e1, theta_dot);
        Ok(u)
    }
    fn step(&mut self, input: &StepInput<'_>, ts: f64) -> crate::Result<f64> {
        step_with_estimate(self, |c| &mut c.estimator, input.e, ts, Self::step_on)
    }
    fn regressor(&self) -> &[f64] {
        &self.psi
    }
    fn check_continuous(&self) -> crate::Result<()> {
        if self.estimator.is_some() {
            return Err(Error::new("estimator", "estimates the error once per control period: sampled-data mode only"));
        }
        self.law.check_continuous()
    }
    fn constrain(&self, theta: &mut [f64]) {
        self.law.constrain(theta);
    }
    fn e1(&self) -> f64 {
        self.law.e1()
    }
    fn lyapunov(&self) -> f64 {
        self.law.lyapunov()
    }
    fn reset(&mut self) {
        self.law.reset();
        self.ws = self.engine.workspace();
        if let Some(est) = self.estimator.as_mut() {
            est.reset();
        }
    }
    /// The adaptive law's state (the filtered dead zone's E1), then the estimator's memory.
    fn state(&self) -> Vec<f64> {
        state_with_memory(&self.law, self.estimator.as_ref())
    }
    fn set_state(&mut self, state: &[f64]) -> crate::Result<()> {
        set_state_with_memory(&mut self.law, self.estimator.as_mut(), state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::AdaptiveFuzzyController;
    use crate::fuzzy::bridge::to_grid;
    use crate::fuzzy::defuzzifier::WeightedKind;
    use crate::fuzzy::engine::{Activation, EngineSpec, InputSpec, OutputSpec, RuleBlockSpec, TermSpec};
    use crate::fuzzy::{Defuzzifier, TNorm};
    use alloc::{string::String, vec, vec::Vec};

    fn paper_engine() -> Engine {
        let labels = ["NL", "NS", "Z", "PS", "PL"];
        let input = |name: &str, span: f64| {
            let b: Vec<f64> = (0..5).map(|i| -span + span * 0.5 * i as f64).collect();
            let terms = (0..5).map(|i| TermSpec::new(labels[i], "Triangle", &[if i == 0 { b[0] } else { b[i - 1] }, b[i], if i == 4 { b[4] } else { b[i + 1] }])).collect();
            InputSpec::new(name, -span, span, terms)
        };
        let table = "e2\\e1 NL NS Z PS PL\nPL Z PL PL PL PL\nPS NL Z PS PL PL\nZ NL NS Z PS PL\nNS NL NL NS Z PL\nNL NL NL NL NL Z\n";
        let rules = crate::fuzzy::rule::table_rules(table, "u").unwrap();
        let out_terms = (0..5).map(|i| TermSpec::new(labels[i], "Constant", &[(i as f64 - 2.0) * 5.0])).collect();
        Engine::new(EngineSpec {
            name: "paper".into(),
            inputs: vec![input("e1", 0.5), input("e2", 2.0)],
            outputs: vec![OutputSpec::new("u", -10.0, 10.0, Defuzzifier::WeightedAverage(WeightedKind::TakagiSugeno), None, out_terms)],
            blocks: vec![RuleBlockSpec { name: String::new(), enabled: true, conjunction: Some(TNorm::AlgebraicProduct), disjunction: None, implication: None, activation: Activation::General, rules }],
            firing_threshold: 0.0,
            remainder: Default::default(),
            hedges: Vec::new(),
        })
        .unwrap()
    }

    /// On the paper's grid system the general adaptive controller follows the same trajectory
    /// of Theta-hat as the grid controller (rules renumbered by the bridge).
    #[test]
    fn matches_the_grid_controller() {
        let e = paper_engine();
        let (grid, theta_grid) = to_grid(&e).unwrap();
        let p = vec![2.0, 0.5, 0.5, 1.0];
        let mut general = AdaptiveGeneralController::new(e.clone(), p.clone(), 1.5, vec![10.0], None).unwrap();
        let mut fast = AdaptiveFuzzyController::new(grid.clone(), p, 1.5, vec![10.0], theta_grid).unwrap();
        // map general rule index -> grid cell: evaluate one-hot regressors
        let mut psi = vec![0.0; 25];
        let mut map = [0usize; 25];
        for l in 0..25 {
            let r = &e.rules()[l];
            let mut cell = 0;
            for prop in &r.propositions {
                let crate::fuzzy::rule::VarRef::Input(i) = prop.var else { unreachable!() };
                cell += prop.term.unwrap() * if i == 0 { 5 } else { 1 };
            }
            map[l] = cell;
        }
        let mut rng_state = 7u64;
        let mut next = || {
            rng_state = rng_state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (rng_state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..200 {
            let err = [0.5 * next(), 2.0 * next()];
            let input = StepInput { t: 0.0, y: &[0.0, 0.0], reference: &[0.0; 3], e: &err };
            let u1 = general.step(&input, 1e-2).unwrap();
            let u2 = fast.step(&input, 1e-2).unwrap();
            assert!((u1 - u2).abs() < 1e-9, "{u1} vs {u2}");
        }
        for l in 0..25 {
            assert!((general.params()[l] - fast.params()[map[l]]).abs() < 1e-9);
        }
        general.regressor_at(&[0.1, -0.3], &mut psi).unwrap();
        assert!((psi.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        let mut rate = vec![0.0; 25];
        general.reset();
        let input = StepInput { t: 0.0, y: &[0.0, 0.0], reference: &[0.0; 3], e: &[0.1, -0.3] };
        general.evaluate(&input, &mut rate).unwrap();
        let e1 = 1.5 * (0.5 * 0.1 + 1.0 * -0.3);
        for l in 0..25 {
            assert!((rate[l] + 10.0 * psi[l] * e1).abs() < 1e-12);
        }
    }

    /// With the same estimator both controllers read e_1 only and still agree.
    #[test]
    fn estimator_matches_the_grid_controllers() {
        let e = paper_engine();
        let (grid, theta_grid) = to_grid(&e).unwrap();
        let p = vec![2.0, 0.5, 0.5, 1.0];
        let kind = Estimator::HighGain { epsilon: 0.02, alpha: vec![] };
        let mut general = AdaptiveGeneralController::new(e, p.clone(), 1.5, vec![10.0], None).unwrap().with_estimator(kind.clone()).unwrap();
        let mut fast = AdaptiveFuzzyController::new(grid, p, 1.5, vec![10.0], theta_grid).unwrap().with_estimator(kind).unwrap();
        for k in 0..300 {
            let err = [0.1 * (0.01 * k as f64).sin(), f64::NAN]; // e_2 up to 1 rad/s, inside both systems' span
            let input = StepInput { t: 0.0, y: &[0.0, 0.0], reference: &[0.0; 3], e: &err };
            let u1 = general.step(&input, 1e-3).unwrap();
            let u2 = fast.step(&input, 1e-3).unwrap();
            assert!((u1 - u2).abs() < 1e-9, "{u1} vs {u2}");
        }
        assert!(general.check_continuous().is_err());
        assert_eq!(general.estimator().unwrap().order(), 2);
    }

    #[test]
    fn initial_output_is_the_system_output_and_errors_are_named() {
        let e = paper_engine();
        let mut c = AdaptiveGeneralController::new(e.clone(), vec![1.0, 0.0, 0.0, 1.0], 1.0, vec![1.0], None).unwrap();
        let mut ws = e.workspace();
        let mut y = [0.0];
        e.evaluate(&[0.2, -1.1], &mut y, &mut ws).unwrap();
        let input = StepInput { t: 0.0, y: &[0.0, 0.0], reference: &[0.0; 3], e: &[0.2, -1.1] };
        assert!((c.step(&input, 0.0).unwrap() - y[0]).abs() < 1e-12);
        let err = AdaptiveGeneralController::new(e.clone(), vec![1.0], 1.0, vec![1.0], None).unwrap_err();
        assert_eq!(err.to_string(), "p: must be 2x2 (4 values), got 1");
        let err = AdaptiveGeneralController::new(e.clone(), vec![1.0, 0.0, 0.0, 1.0], 1.0, vec![1.0, 2.0], None).unwrap_err();
        assert!(err.to_string().starts_with("gamma: must have 1 or 25"), "{err}");
        // a modification applies as to the grid controller: sigma leakage pulls Theta-hat to 0
        let mut c = AdaptiveGeneralController::new(e.clone(), vec![1.0, 0.0, 0.0, 1.0], 1.0, vec![1.0], None)
            .unwrap()
            .with_modification(Modification::Sigma { sigma: 0.5 })
            .unwrap();
        let input = StepInput { t: 0.0, y: &[0.0, 0.0], reference: &[0.0; 3], e: &[0.0, 0.0] };
        let before: Vec<f64> = c.params().to_vec();
        c.step(&input, 0.1).unwrap();
        for (a, b) in c.params().iter().zip(&before) {
            assert!((a - b * (1.0 - 0.5 * 0.1)).abs() < 1e-12, "{a} vs {b}");
        }
        let err = AdaptiveGeneralController::new(e, vec![1.0, 0.0, 0.0, 1.0], 1.0, vec![1.0], Some(vec![0.0; 3])).unwrap_err();
        assert_eq!(err.to_string(), "theta0: must have 25 elements, got 3");
    }
}
