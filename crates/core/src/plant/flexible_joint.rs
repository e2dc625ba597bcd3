//! A single-link arm driven through an elastic joint (Spong 1987), written in the coordinates
//! of its link angle and that angle's first three derivatives: the fourth-order companion form
//! of eq. (1) with a state-dependent f and a constant input gain.

use super::{strings, Plant};
use crate::error::check;
use alloc::{boxed::Box, string::String, vec::Vec};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// The physical model is
///
/// I q1'' + M g L sin q1 + K (q1 - q2) = 0,   J q2'' - K (q1 - q2) = u
///
/// (q1 the link angle, q2 the motor angle, u the motor torque in N m). With a = MgL / I,
/// k1 = K / I, k2 = K / J and z = [q1, q1', q1'', q1'''] the model is
///
/// z4' = a sin z1 z2^2 - (a cos z1 + k1 + k2) z3 - a k2 sin z1 + K / (I J) u + d
///
/// (z_i' = z_{i+1} below), d an angular snap added to z4'. The state is z; [`to_physical`]
/// and [`to_companion`] map it to and from [q1, q1', q2, q2']. Defaults: I = J = 1 kg m^2,
/// MgL = 5 N m, K = 40 N m/rad.
///
/// [`to_physical`]: FlexibleJoint::to_physical
/// [`to_companion`]: FlexibleJoint::to_companion
#[derive(Clone, Debug, PartialEq)]
pub struct FlexibleJoint {
    /// Link inertia I (kg m^2).
    pub i_link: f64,
    /// Motor inertia J (kg m^2).
    pub j_motor: f64,
    /// Gravity moment M g L of the link (N m).
    pub mgl: f64,
    /// Joint stiffness K (N m / rad).
    pub k: f64,
}

impl Default for FlexibleJoint {
    fn default() -> Self {
        FlexibleJoint { i_link: 1.0, j_motor: 1.0, mgl: 5.0, k: 40.0 }
    }
}

impl FlexibleJoint {
    /// The divergence bound on every state.
    pub const DEFAULT_BOUND: f64 = 1e6;

    pub fn new(i_link: f64, j_motor: f64, mgl: f64, k: f64) -> crate::Result<Self> {
        Ok(FlexibleJoint {
            i_link: check::positive("i_link", i_link)?,
            j_motor: check::positive("j_motor", j_motor)?,
            mgl: check::non_negative("mgl", mgl)?,
            k: check::positive("k", k)?,
        })
    }

    /// The constant input gain K / (I J) of the companion form.
    pub fn input_gain(&self) -> f64 {
        self.k / (self.i_link * self.j_motor)
    }

    /// [q1, q1', q2, q2'] at the companion state z.
    pub fn to_physical(&self, z: &[f64; 4]) -> [f64; 4] {
        let (a, k1) = (self.mgl / self.i_link, self.k / self.i_link);
        let (s, c) = z[0].sin_cos();
        [z[0], z[1], z[0] + (z[2] + a * s) / k1, z[1] + (z[3] + a * c * z[1]) / k1]
    }

    /// The companion state z at [q1, q1', q2, q2'].
    pub fn to_companion(&self, q: &[f64; 4]) -> [f64; 4] {
        let (a, k1) = (self.mgl / self.i_link, self.k / self.i_link);
        let (s, c) = q[0].sin_cos();
        [q[0], q[1], -a * s - k1 * (q[0] - q[2]), -a * c * q[1] - k1 * (q[1] - q[3])]
    }
}

impl Plant for FlexibleJoint {
    fn dim(&self) -> usize {
        4
    }

    #[inline]
    fn derivative(&self, _t: f64, z: &[f64], u: f64, d: f64, dx: &mut [f64]) {
        let (a, k1, k2) = (self.mgl / self.i_link, self.k / self.i_link, self.k / self.j_motor);
        let (s, c) = z[0].sin_cos();
        dx[0] = z[1];
        dx[1] = z[2];
        dx[2] = z[3];
        dx[3] = a * s * z[1] * z[1] - (a * c + k1 + k2) * z[2] - a * k2 * s + self.input_gain() * u + d;
    }

    fn state_names(&self) -> Vec<String> {
        strings(&["link angle", "link velocity", "link acceleration", "link jerk"])
    }
    fn state_units(&self) -> Vec<String> {
        strings(&["rad", "rad/s", "rad/s^2", "rad/s^3"])
    }
    /// The motor torque.
    fn input_name(&self) -> String {
        String::from("torque")
    }
    fn input_unit(&self) -> String {
        String::from("N m")
    }
    /// All four: the state is the companion form's.
    fn tracked_states(&self) -> Vec<usize> {
        alloc::vec![0, 1, 2, 3]
    }
    fn default_bounds(&self) -> Vec<(usize, f64)> {
        (0..4).map(|i| (i, Self::DEFAULT_BOUND)).collect()
    }
    /// No friction model: a copy.
    fn without_friction(&self) -> Box<dyn Plant> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The companion derivative is the physical one carried through the change of coordinates:
    /// z' = (dz/dq) q', checked by central differences of `to_companion`.
    #[test]
    fn companion_form_is_the_physical_model() {
        let p = FlexibleJoint { i_link: 0.8, j_motor: 1.3, mgl: 4.0, k: 30.0 };
        let q: [f64; 4] = [0.4, -0.7, 0.55, 0.2];
        let u = 1.7;
        let qdot = [q[1], -(p.mgl * q[0].sin() + p.k * (q[0] - q[2])) / p.i_link, q[3], (p.k * (q[0] - q[2]) + u) / p.j_motor];
        let z = p.to_companion(&q);
        let back = p.to_physical(&z);
        for i in 0..4 {
            assert!((back[i] - q[i]).abs() < 1e-12);
        }
        let mut dz = [0.0; 4];
        p.derivative(0.0, &z, u, 0.0, &mut dz);
        let h = 1e-6;
        for i in 0..4 {
            let mut want = 0.0;
            for j in 0..4 {
                let (mut a, mut b) = (q, q);
                a[j] += h;
                b[j] -= h;
                want += (p.to_companion(&a)[i] - p.to_companion(&b)[i]) / (2.0 * h) * qdot[j];
            }
            assert!((dz[i] - want).abs() < 1e-6 * (1.0 + want.abs()), "z{i}': {} vs {want}", dz[i]);
        }
    }
}
