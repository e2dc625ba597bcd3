//! Plant models. A plant is a state-space system x' = f(t, x, u, d) with a scalar control u and
//! a scalar disturbance d whose entry point each model documents.

pub mod cartpole;
pub mod companion;
pub mod dc_motor;
pub mod duffing;
pub mod flexible_joint;
pub mod friction;
pub mod maglev;
pub mod pendulum;
pub mod rohrs;
pub mod van_der_pol;

pub use cartpole::CartPole;
pub use companion::{CompanionPlant, Nonlinearity};
pub use dc_motor::DcMotor;
pub use duffing::Duffing;
pub use flexible_joint::FlexibleJoint;
pub use friction::{Friction, LuGreFriction, StribeckFriction, TanhFriction};
pub use maglev::Maglev;
pub use pendulum::Pendulum;
pub use rohrs::Rohrs;
pub use van_der_pol::VanDerPol;

use alloc::{boxed::Box, format, string::String, vec::Vec};

/// The largest state dimension of a plant defined outside the core (a Python callable, an FMU):
/// a run holds about ten vectors of the state per RK4 step and one row of it per log row, sized
/// before the run, so a larger dimension is refused when the plant is built.
pub const MAX_DIM: usize = 100_000;

/// A continuous-time plant driven by one control input, with the facts that the loop, the plots
/// and the comparisons need about it (names, units, tracked states, bounds, angles).
///
/// The facts are set-up time queries (they may allocate); only [`derivative`](Self::derivative)
/// runs inside a step. The defaults of the descriptive facts suit a plant known only by its
/// equations: generic names, unknown units, no bounds, nothing wrapped. What the loop and the
/// design cannot guess, the states tracked and the frictionless copy, every plant states.
pub trait Plant: Send + Sync + PlantClone {
    /// State dimension.
    fn dim(&self) -> usize;
    /// x' at (t, x, u, d) into `dx` (length [`dim`](Self::dim)). Never allocates.
    fn derivative(&self, t: f64, x: &[f64], u: f64, d: f64, dx: &mut [f64]);

    /// One name per state (length [`dim`](Self::dim)), as figures label them; "x1" .. "xn" by
    /// default.
    fn state_names(&self) -> Vec<String> {
        (1..=self.dim()).map(|i| format!("x{i}")).collect()
    }
    /// One SI unit per state (length [`dim`](Self::dim)); "" (unknown or dimensionless) by default.
    fn state_units(&self) -> Vec<String> {
        alloc::vec![String::new(); self.dim()]
    }
    /// The control input's name ("u" by default).
    fn input_name(&self) -> String {
        String::from("u")
    }
    /// The control input's SI unit ("" by default: unknown).
    fn input_unit(&self) -> String {
        String::new()
    }
    /// The states x_1 .. x_n that the controller tracks, in order: x_n is the one whose
    /// derivative the input drives (eq. 1, eq. 24), x_1 .. x_{n-1} its integrals.
    fn tracked_states(&self) -> Vec<usize>;
    /// Divergence bounds (state index, bound): the run stops when |x_i| exceeds a bound. An
    /// experiment may replace them; none by default.
    fn default_bounds(&self) -> Vec<(usize, f64)> {
        Vec::new()
    }
    /// The states that are angles whose tracking error is wrapped into (-pi, pi] (a full turn
    /// off is no error); none by default.
    fn wrapped_states(&self) -> Vec<usize> {
        Vec::new()
    }
    /// A copy with every friction model removed, the nominal plant that model-based baselines
    /// are designed on (a plant without a friction model returns a copy of itself).
    fn without_friction(&self) -> Box<dyn Plant>;
    /// The plant as [`Any`](core::any::Any) when the loop knows its concrete type (each core
    /// model), so that a run of it is compiled for that type, the derivative inlined into the
    /// integrator; None (the default) runs the plant through its trait object.
    fn as_any(&self) -> Option<&dyn core::any::Any> {
        None
    }

    /// Sampled-data mode: advance `x` in place from `t` over one control period `h` with `u` and
    /// `d` held (zero-order hold, `d` sampled at `t`), for a plant that steps itself, such as a
    /// co-simulation unit with its own solver; returns true when it did. The default returns
    /// false and leaves `x` alone: the loop then integrates [`derivative`](Self::derivative) with
    /// its fixed-step RK4, as it does for every core model. A plant that fails leaves a
    /// non-finite `x`, which ends the run. The continuous mode never calls it.
    fn advance(&self, _t: f64, _x: &mut [f64], _u: f64, _d: f64, _h: f64) -> bool {
        false
    }
}

/// The names and units of the internal states that friction models append to a plant's state
/// (one per LuGre model, in the order of `models`), each named "`prefix`bristle z".
pub(crate) fn friction_states(models: &[(&Option<Friction>, &str, &str)], names: &mut Vec<String>, units: &mut Vec<String>) {
    for (model, prefix, unit) in models {
        for _ in 0..model.as_ref().map_or(0, Friction::states) {
            names.push(format!("{prefix}bristle z"));
            units.push(String::from(*unit));
        }
    }
}

/// Owned strings from string literals.
pub(crate) fn strings(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| String::from(*s)).collect()
}

/// A boxed copy of a plant, so that a simulation can own its plant while the caller keeps one;
/// implemented for every `Clone` plant.
pub trait PlantClone {
    fn box_clone(&self) -> Box<dyn Plant>;
}

impl<T: Plant + Clone + 'static> PlantClone for T {
    fn box_clone(&self) -> Box<dyn Plant> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plant known only by its equations and the states it tracks: the defaults.
    #[derive(Clone)]
    struct Equations(usize);

    impl Plant for Equations {
        fn dim(&self) -> usize {
            self.0
        }
        fn derivative(&self, _t: f64, x: &[f64], u: f64, _d: f64, dx: &mut [f64]) {
            dx.copy_from_slice(x);
            dx[0] += u;
        }
        fn tracked_states(&self) -> Vec<usize> {
            (0..self.0.min(2)).collect()
        }
        fn without_friction(&self) -> Box<dyn Plant> {
            self.box_clone()
        }
    }

    /// x' = u stepped exactly over each period by the plant itself: x(t + h) = x + u h.
    #[derive(Clone)]
    struct Stepping;

    impl Plant for Stepping {
        fn dim(&self) -> usize {
            2
        }
        fn derivative(&self, _t: f64, _x: &[f64], _u: f64, _d: f64, dx: &mut [f64]) {
            dx.fill(f64::NAN); // never called in the sampled-data mode
        }
        fn tracked_states(&self) -> Vec<usize> {
            alloc::vec![0, 1]
        }
        fn without_friction(&self) -> Box<dyn Plant> {
            self.box_clone()
        }
        fn advance(&self, _t: f64, x: &mut [f64], u: f64, d: f64, h: f64) -> bool {
            x[0] += x[1] * h + 0.5 * (u + d) * h * h;
            x[1] += (u + d) * h;
            true
        }
    }

    #[test]
    fn the_sampled_data_loop_lets_a_plant_advance_itself() {
        use crate::control::baselines::Lqr;
        use crate::sim::{simulate, Actuator, Sensor, Settings, Signal};
        // a double integrator under u = -x1 - 2 x2, d = 0.5 held from t_k; the loop's substeps
        // do not apply to a plant that steps itself
        let mut c = Lqr::new(alloc::vec![1.0, 2.0], alloc::vec![], alloc::vec![], 0.0, alloc::vec![]).unwrap();
        let s = Settings::new(0.01, 4, 0.05, alloc::vec![0, 1]).unwrap();
        let (zero, d) = (Signal::Constant(0.0), Signal::Constant(0.5));
        let x0 = [0.2, -0.1];
        let (logs, status) = simulate(&Stepping, &mut c, &zero, &d, &x0, &s, &Sensor::default(), &Actuator::default()).unwrap();
        assert_eq!(status, crate::sim::Status::Ok);
        let mut x = x0;
        for k in 0..5 {
            assert_eq!(logs.x[2 * k..2 * k + 2], x);
            let u = -x[0] - 2.0 * x[1];
            assert_eq!(logs.u[k], u);
            Stepping.advance(0.0, &mut x, u, 0.5, 0.01);
        }
        // every core model is integrated by the loop
        assert!(!Pendulum::default().advance(0.0, &mut [0.1, 0.0], 1.0, 0.0, 0.01));
    }

    #[test]
    fn defaults_of_a_plant_known_by_its_equations() {
        let p: Box<dyn Plant> = Box::new(Equations(3));
        assert_eq!(p.state_names(), ["x1", "x2", "x3"]);
        assert_eq!(p.state_units(), ["", "", ""]);
        assert_eq!((p.input_name().as_str(), p.input_unit().as_str()), ("u", ""));
        assert_eq!(p.tracked_states(), [0, 1]);
        assert_eq!(Equations(1).tracked_states(), [0]);
        assert!(p.default_bounds().is_empty() && p.wrapped_states().is_empty());
        assert_eq!(p.without_friction().dim(), 3);
    }

    /// Every model's facts have one entry per state and name states that exist.
    #[test]
    fn facts_are_consistent_for_every_model() {
        let lugre = || Some(Friction::from(LuGreFriction::new(StribeckFriction::new(0.5, 0.2, 0.3, 0.05).unwrap(), 1e3, 1.0).unwrap()));
        let plants: [Box<dyn Plant>; 12] = [
            Box::new(Pendulum::default()),
            Box::new(Pendulum { friction: lugre(), ..Pendulum::default() }),
            Box::new(CartPole { wheel_friction: lugre(), ..CartPole::default() }),
            Box::new(DcMotor { friction: lugre(), ..DcMotor::default() }),
            Box::new(DcMotor { la: 0.0, ..DcMotor::default() }),
            Box::new(CompanionPlant::new(alloc::vec![1.0; 4], alloc::vec![Nonlinearity::Identity; 4], 1.0).unwrap()),
            Box::new(Rohrs::default()),
            Box::new(Rohrs { unmodelled: false, ..Rohrs::default() }),
            Box::new(Duffing::default()),
            Box::new(VanDerPol::default()),
            Box::new(Maglev::default()),
            Box::new(FlexibleJoint::default()),
        ];
        for p in &plants {
            let n = p.dim();
            assert_eq!((p.state_names().len(), p.state_units().len()), (n, n));
            assert!(p.tracked_states().iter().chain(&p.wrapped_states()).all(|&i| i < n));
            assert!(p.default_bounds().iter().all(|&(i, b)| i < n && b > 0.0));
            assert!(p.wrapped_states().iter().all(|i| p.tracked_states().contains(i)));
        }
    }
}
