//! Friction models, eq. (25).

use crate::error::check;
#[cfg(not(feature = "std"))]
use num_traits::Float;

/// Stribeck friction, eq. (25): F = Fc sign(v) + Fv v + Fs sign(v) exp(-(v/vs)^2).
///
/// sign(0) = 0: at exactly zero velocity the model gives no force. This is the plain
/// discontinuous model (the paper's); it is evaluated at RK4 stages as written, so a state
/// crossing v = 0 sees the jump between stages. Units follow the joint: N and m/s at a wheel,
/// N m and rad/s at a hinge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StribeckFriction {
    /// Coulomb level Fc (>= 0).
    pub fc: f64,
    /// Viscous coefficient Fv (>= 0).
    pub fv: f64,
    /// Static (breakaway excess) level Fs (>= 0).
    pub fs: f64,
    /// Stribeck velocity vs (> 0), the decay rate of the static term (eta_s in eq. 25).
    pub vs: f64,
}

impl StribeckFriction {
    pub fn new(fc: f64, fv: f64, fs: f64, vs: f64) -> crate::Result<Self> {
        Ok(StribeckFriction {
            fc: check::non_negative("fc", fc)?,
            fv: check::non_negative("fv", fv)?,
            fs: check::non_negative("fs", fs)?,
            vs: check::positive("vs", vs)?,
        })
    }

    /// Friction force (or torque) opposing motion at velocity `v`.
    #[inline]
    pub fn force(&self, v: f64) -> f64 {
        let s = if v > 0.0 {
            1.0
        } else if v < 0.0 {
            -1.0
        } else {
            0.0
        };
        let r = v / self.vs;
        self.fc * s + self.fv * v + self.fs * s * (-(r * r)).exp()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shape() {
        let f = StribeckFriction::new(1.0, 0.5, 0.5, 0.1).unwrap();
        assert_eq!(f.force(0.0), 0.0);
        assert!((f.force(1e-9) - 1.5).abs() < 1e-6);
        assert!((f.force(-1e-9) + 1.5).abs() < 1e-6);
        assert!((f.force(10.0) - (1.0 + 5.0)).abs() < 1e-12);
        assert_eq!(f.force(-2.0), -f.force(2.0));
        assert!(StribeckFriction::new(-1.0, 0.0, 0.0, 1.0).unwrap_err().to_string().contains("fc: must be >= 0, got -1"));
        assert!(StribeckFriction::new(0.0, 0.0, 0.0, 0.0).unwrap_err().to_string().contains("vs: must be > 0"));
    }
}
