//! Friction models: Stribeck eq. (25), a smooth (tanh) Stribeck variant and the dynamic LuGre
//! model, and the [`Friction`] enum that plants hold.
//!
//! Units follow the joint: N and m/s at a wheel, N m and rad/s at a hinge. Every model gives the
//! force *opposing* motion (a plant subtracts it).

use crate::error::check;
use crate::Error;
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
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
        // 1 - 0, 0 - 1 or 0 - 0 (a NaN too): sign(v) with sign(0) = +0, without branches
        let s = f64::from(u8::from(v > 0.0)) - f64::from(u8::from(v < 0.0));
        self.with_sign(s, v)
    }

    /// eq. (25) with `s` standing for sign(v).
    #[inline]
    fn with_sign(&self, s: f64, v: f64) -> f64 {
        let r = v * (1.0 / self.vs);   // the reciprocal is the model's, off the state's chain
        self.fc * s + self.fv * v + self.fs * s * (-(r * r)).exp()
    }

    /// The Coulomb-plus-Stribeck level g(v) = Fc + Fs exp(-(v/vs)^2) (the steady-state
    /// magnitude without the viscous term).
    #[inline]
    fn level(&self, v: f64) -> f64 {
        let r = v * (1.0 / self.vs);
        self.fc + self.fs * (-(r * r)).exp()
    }

    /// The same model scaled by `k` (every level and the viscous coefficient; vs unchanged).
    pub fn scaled(&self, k: f64) -> Self {
        StribeckFriction { fc: k * self.fc, fv: k * self.fv, fs: k * self.fs, vs: self.vs }
    }
}

/// Smooth Stribeck friction: eq. (25) with sign(v) replaced by tanh(v / eps).
///
/// Continuous and differentiable at v = 0 (no jump for the integrator to straddle); it deviates
/// from eq. (25) only for |v| of a few eps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TanhFriction {
    /// The levels of eq. (25).
    pub stribeck: StribeckFriction,
    /// Smoothing velocity eps (> 0).
    pub eps: f64,
}

impl TanhFriction {
    pub fn new(stribeck: StribeckFriction, eps: f64) -> crate::Result<Self> {
        Ok(TanhFriction { stribeck, eps: check::positive("eps", eps)? })
    }

    #[inline]
    pub fn force(&self, v: f64) -> f64 {
        self.stribeck.with_sign((v / self.eps).tanh(), v)
    }
}

/// LuGre friction (Canudas de Wit et al., 1995), a dynamic model with one internal state z (the
/// mean bristle deflection):
///
/// z' = v - sigma0 |v| z / g(v),  F = sigma0 z + sigma1 z' + Fv v,  g(v) = Fc + Fs exp(-(v/vs)^2),
///
/// with Fc, Fs, vs, Fv those of eq. (25): at constant velocity z settles to g(v) sign(v) / sigma0
/// and F to eq. (25). A plant holding a LuGre model appends z to its state vector. The bristle
/// dynamics are stiff (rate sigma0 |v| / g(v)): the integration step must resolve them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LuGreFriction {
    pub stribeck: StribeckFriction,
    /// Bristle stiffness sigma0 (> 0).
    pub sigma0: f64,
    /// Bristle damping sigma1 (>= 0).
    pub sigma1: f64,
}

impl LuGreFriction {
    pub fn new(stribeck: StribeckFriction, sigma0: f64, sigma1: f64) -> crate::Result<Self> {
        if !(stribeck.fc + stribeck.fs > 0.0) {
            return Err(Error::new("fc", "fc + fs must be > 0 for LuGre friction (g(v) divides the bristle rate)"));
        }
        Ok(LuGreFriction { stribeck, sigma0: check::positive("sigma0", sigma0)?, sigma1: check::non_negative("sigma1", sigma1)? })
    }

    /// z' at velocity v and bristle state z.
    #[inline]
    pub fn z_rate(&self, v: f64, z: f64) -> f64 {
        v - self.sigma0 * v.abs() * z / self.stribeck.level(v)
    }

    /// Force at velocity v and bristle state z.
    #[inline]
    pub fn force(&self, v: f64, z: f64) -> f64 {
        self.sigma0 * z + self.sigma1 * self.z_rate(v, z) + self.stribeck.fv * v
    }

    /// The bristle state of steady sliding at velocity v: g(v) sign(v) / sigma0.
    pub fn z_steady(&self, v: f64) -> f64 {
        let s = if v > 0.0 {
            1.0
        } else if v < 0.0 {
            -1.0
        } else {
            0.0
        };
        self.stribeck.level(v) * s / self.sigma0
    }
}

/// A friction model as plants hold it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Friction {
    /// eq. (25), sign(0) = 0.
    Stribeck(StribeckFriction),
    /// eq. (25) with tanh(v / eps) for sign(v).
    Tanh(TanhFriction),
    /// LuGre: one internal state.
    LuGre(LuGreFriction),
}

impl From<StribeckFriction> for Friction {
    fn from(f: StribeckFriction) -> Self {
        Friction::Stribeck(f)
    }
}
impl From<TanhFriction> for Friction {
    fn from(f: TanhFriction) -> Self {
        Friction::Tanh(f)
    }
}
impl From<LuGreFriction> for Friction {
    fn from(f: LuGreFriction) -> Self {
        Friction::LuGre(f)
    }
}

impl Friction {
    /// Internal states the model adds to its plant's state vector (1 for LuGre, else 0).
    #[inline]
    pub fn states(&self) -> usize {
        match self {
            Friction::LuGre(_) => 1,
            _ => 0,
        }
    }

    /// Force opposing motion at velocity `v`, with `z` the internal state (ignored by the static
    /// models), and z' into the return's second element (0 for the static models).
    #[inline]
    pub fn force_and_rate(&self, v: f64, z: f64) -> (f64, f64) {
        match self {
            Friction::Stribeck(f) => (f.force(v), 0.0),
            Friction::Tanh(f) => (f.force(v), 0.0),
            Friction::LuGre(f) => {
                let zd = f.z_rate(v, z);
                (f.sigma0 * z + f.sigma1 * zd + f.stribeck.fv * v, zd)
            }
        }
    }

    /// The eq. (25) levels the model is built on.
    pub fn stribeck(&self) -> &StribeckFriction {
        match self {
            Friction::Stribeck(f) => f,
            Friction::Tanh(f) => &f.stribeck,
            Friction::LuGre(f) => &f.stribeck,
        }
    }

    /// The same model with its eq. (25) levels scaled by `k` (e.g. "friction x3").
    pub fn scaled(&self, k: f64) -> Self {
        match *self {
            Friction::Stribeck(f) => Friction::Stribeck(f.scaled(k)),
            Friction::Tanh(f) => Friction::Tanh(TanhFriction { stribeck: f.stribeck.scaled(k), ..f }),
            Friction::LuGre(f) => Friction::LuGre(LuGreFriction { stribeck: f.stribeck.scaled(k), ..f }),
        }
    }

    /// Force and rate for an optional model whose state (if it has one) is `x[zi]`.
    #[inline(always)]
    pub(crate) fn eval_opt(f: &Option<Friction>, v: f64, x: &[f64], zi: usize) -> (f64, f64) {
        match f {
            None => (0.0, 0.0),
            // the static models read no state: one dispatch on the model, no state index
            Some(Friction::Stribeck(m)) => (m.force(v), 0.0),
            Some(Friction::Tanh(m)) => (m.force(v), 0.0),
            Some(m) => m.force_and_rate(v, x[zi]),
        }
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

    #[test]
    fn tanh_is_smooth_and_approaches_stribeck() {
        let s = StribeckFriction::new(1.0, 0.5, 0.5, 0.1).unwrap();
        let t = TanhFriction::new(s, 1e-3).unwrap();
        assert_eq!(t.force(0.0), 0.0);
        // continuous at 0: small force for |v| << eps
        assert!(t.force(1e-7).abs() < 1e-3);
        // odd
        assert_eq!(t.force(-0.3), -t.force(0.3));
        // equal to eq. (25) away from zero (tanh(v/eps) = 1 to double precision for v > 20 eps)
        for v in [0.05, 0.2, 1.0, 5.0] {
            assert!((t.force(v) - s.force(v)).abs() < 1e-12, "v = {v}");
        }
        assert_eq!(TanhFriction::new(s, 0.0).unwrap_err().to_string(), "eps: must be > 0, got 0");
        assert_eq!(Friction::from(t).states(), 0);
    }

    #[test]
    fn lugre_steady_state_is_stribeck() {
        let s = StribeckFriction::new(1.0, 0.5, 0.5, 0.1).unwrap();
        let l = LuGreFriction::new(s, 1e4, 50.0).unwrap();
        for v in [-2.0, -0.1, 0.03, 0.5, 3.0] {
            let z = l.z_steady(v);
            assert!(l.z_rate(v, z).abs() < 1e-12, "v = {v}");
            assert!((l.force(v, z) - s.force(v)).abs() < 1e-12, "v = {v}");
        }
        // integrating z at constant v converges to the steady state (explicit Euler, fine step)
        let v = 0.2;
        let mut z = 0.0;
        for _ in 0..20000 {
            z += 1e-6 * l.z_rate(v, z);
        }
        assert!((l.force(v, z) - s.force(v)).abs() < 1e-6);
        // presliding: at rest, a deflection gives a spring force sigma0 z
        let fr = Friction::from(l);
        assert_eq!(fr.states(), 1);
        assert_eq!(fr.force_and_rate(0.0, 1e-5), (1e4 * 1e-5, 0.0));
        assert!(LuGreFriction::new(StribeckFriction::new(0.0, 1.0, 0.0, 1.0).unwrap(), 1.0, 0.0)
            .unwrap_err()
            .to_string()
            .starts_with("fc: fc + fs must be > 0"));
        assert_eq!(LuGreFriction::new(s, -1.0, 0.0).unwrap_err().to_string(), "sigma0: must be > 0, got -1");
        assert_eq!(LuGreFriction::new(s, 1.0, -1.0).unwrap_err().to_string(), "sigma1: must be >= 0, got -1");
    }

    #[test]
    fn scaled_triples_levels() {
        let s = StribeckFriction::new(1.0, 0.5, 0.5, 0.1).unwrap();
        let f3 = Friction::from(s).scaled(3.0);
        for v in [-1.0, 0.05, 2.0] {
            assert!((f3.force_and_rate(v, 0.0).0 - 3.0 * s.force(v)).abs() < 1e-12);
        }
    }
}
