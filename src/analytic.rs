//! The paper's closed form (Section 4): rocking onset, angular acceleration, bulging response,
//! base shear and reaction at the instant of maximum bulging.
//!
//! Every function takes a flat [`Parameters`] set keyed by the paper's symbols, so a row can be
//! recomputed by hand next to the paper. Build one from a [`TankModel`] with
//! [`Parameters::from_tank`].
//!
//! # Example
//! ```
//! use tankrock::analytic::{estimate, Parameters};
//! use tankrock::model::{self, Model};
//! # let text = include_str!("../models/lng-51m.toml");
//! let Model::Tank(tank) = model::parse("lng-51m.toml".as_ref(), text).unwrap() else { panic!() };
//! let p = Parameters::from_tank(&tank, 0.04, true).unwrap();
//! let e = estimate(&p, 10.0, 10.0);
//! // Table 2a of the paper: 3.238 rad/s^2 at S = 10, uplift width 4 %.
//! assert!((e.theta_ddot().unwrap() - 3.238).abs() < 1e-3);
//! ```

use std::f64::consts::PI;

use serde::Serialize;

use crate::model::TankModel;

/// The quantities that enter Eq. (12)-(19), keyed by the paper's symbols (SI units).
///
/// `R_i = sqrt((D/2)^2 + H_i^2)` is the distance of part *i*'s centre of gravity from the
/// pivot, with `R_i sin(alpha_i) = D/2` as the paper assumes after Eq. (14). When the dead
/// weight is excluded (Table 2b), `m_sh`, `m_rf`, `m_bp` and their inertias are zero.
#[allow(non_snake_case)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Parameters {
    /// Tank diameter, m.
    pub D: f64,
    /// Gravitational acceleration, m/s^2.
    pub g: f64,
    /// Natural period of the bulging motion, s.
    pub T_b: f64,
    /// Effective mass of fluid for bulging motion, kg.
    pub m_b: f64,
    /// Height of `m_b`, m.
    pub H_b: f64,
    /// Effective mass of fluid for rocking motion, kg.
    pub m_r: f64,
    /// Height of `m_r`, m.
    pub H_r: f64,
    /// Distance of `m_r` from the pivot, m.
    pub R_r: f64,
    /// Moment of inertia of `m_r` about its CG, kg m^2.
    pub I_r: f64,
    /// Effective mass of fluid for rocking-bulging interaction, kg.
    pub m_rb: f64,
    /// Height of `m_rb`, m.
    pub H_rb: f64,
    /// Shell mass, kg.
    pub m_sh: f64,
    /// Height of the shell's CG, m.
    pub H_sh: f64,
    /// Distance of the shell's CG from the pivot, m.
    pub R_sh: f64,
    /// Moment of inertia of the shell about its CG, kg m^2.
    pub I_sh: f64,
    /// Roof mass, kg.
    pub m_rf: f64,
    /// Height of the roof's CG, m.
    pub H_rf: f64,
    /// Distance of the roof's CG from the pivot, m.
    pub R_rf: f64,
    /// Moment of inertia of the roof about its CG, kg m^2.
    pub I_rf: f64,
    /// Bottom plate mass, kg.
    pub m_bp: f64,
    /// Mass of the fluid filling the tank, kg.
    pub m_l: f64,
}

impl Parameters {
    /// The parameters of `tank` for the tabulated uplift width `width_ratio`, with the dead
    /// weight of shell, roof and bottom plate included (Table 2a) or set to zero (Table 2b).
    ///
    /// Returns `None` when the model does not tabulate `width_ratio`.
    pub fn from_tank(tank: &TankModel, width_ratio: f64, dead_weight: bool) -> Option<Self> {
        let case = tank.uplift_case(width_ratio)?;
        let half = tank.diameter / 2.0;
        let r = |h: f64| half.hypot(h);
        let keep = if dead_weight { 1.0 } else { 0.0 };
        let roof = tank.roof.unwrap_or(crate::model::RigidPart {
            mass: 0.0,
            height: 0.0,
            inertia: 0.0,
        });
        Some(Parameters {
            D: tank.diameter,
            g: tank.g,
            T_b: tank.bulging.period,
            m_b: tank.bulging.mass,
            H_b: tank.bulging.height,
            m_r: case.m_r,
            H_r: case.h_r,
            R_r: r(case.h_r),
            I_r: case.i_r,
            m_rb: case.m_rb,
            H_rb: case.h_rb,
            m_sh: keep * tank.shell.mass,
            H_sh: tank.shell.height,
            R_sh: r(tank.shell.height),
            I_sh: keep * tank.shell.inertia,
            m_rf: keep * roof.mass,
            H_rf: roof.height,
            R_rf: r(roof.height),
            I_rf: keep * roof.inertia,
            m_bp: keep * tank.bottom_mass,
            m_l: tank.fluid_mass,
        })
    }

    /// Rotational inertia of the rocking body about the pivot,
    /// `(I_rf + I_sh + I_r) + (m_rf R_rf^2 + m_sh R_sh^2 + m_r R_r^2)` (Eq. 14), kg m^2.
    pub fn rocking_inertia(&self) -> f64 {
        (self.I_rf + self.I_sh + self.I_r)
            + (self.m_rf * self.R_rf.powi(2)
                + self.m_sh * self.R_sh.powi(2)
                + self.m_r * self.R_r.powi(2))
    }

    /// Restoring moment of the rocking body about the pivot, `(m_rf + m_sh + m_r) g D / 2`
    /// (the first term of `C_C` in Eq. 16), N m.
    pub fn restoring_moment(&self) -> f64 {
        (self.m_rf + self.m_sh + self.m_r) * self.g * self.D / 2.0
    }
}

/// Eq. (12): the maximum ground acceleration above which the tank starts to rock, m/s^2,
/// `(m_rf + m_sh) D g / (2 {m_b H_b S + m_rf H_rf + m_sh H_sh})`.
///
/// Note: the restoring moment of Eq. (8) counts only shell and roof, so with the dead weight
/// excluded this threshold is zero. Eq. (16) counts the rocking fluid `m_r` too; its own
/// threshold is [`eq16_threshold`].
pub fn onset_ground_acceleration(p: &Parameters, s_ratio: f64) -> f64 {
    (p.m_rf + p.m_sh) * p.D * p.g
        / (2.0 * (p.m_b * p.H_b * s_ratio + p.m_rf * p.H_rf + p.m_sh * p.H_sh))
}

/// The ground acceleration at which `C_C` of Eq. (16) changes sign, m/s^2:
/// `(m_rf + m_sh + m_r) g D / 2 / {m_b H_b S + m_rf H_rf + m_sh H_sh}`. Below it Eq. (16) has
/// no positive root ("no rocking").
pub fn eq16_threshold(p: &Parameters, s_ratio: f64) -> f64 {
    p.restoring_moment() / (p.m_b * p.H_b * s_ratio + p.m_rf * p.H_rf + p.m_sh * p.H_sh)
}

/// The three coefficients of the quadratic Eq. (15), `C_A theta''^2 + C_B theta'' + C_C = 0`,
/// as defined under Eq. (16).
#[allow(non_snake_case)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Coefficients {
    /// `C_A = D H_rb m_rb^2 T_b^2 / (4 pi^2 m_b)`, kg m^2 s^2.
    pub C_A: f64,
    /// `C_B = (I_rf + I_sh + I_r) + (m_rf R_rf^2 + m_sh R_sh^2 + m_r R_r^2)
    /// - D m_rb T_b^2 S zmax / (4 pi^2)`, kg m^2.
    pub C_B: f64,
    /// `C_C = (m_rf + m_sh + m_r) g D / 2 - {m_b H_b S + (m_rf H_rf + m_sh H_sh)} zmax`, N m.
    pub C_C: f64,
}

/// Eq. (16): the coefficients of the quadratic for `s_ratio` = `S_AH^ratio(T_b, h_b)` and the
/// maximum ground acceleration `zmax` (m/s^2).
pub fn coefficients(p: &Parameters, s_ratio: f64, zmax: f64) -> Coefficients {
    let four_pi2 = 4.0 * PI * PI;
    Coefficients {
        C_A: p.D * p.H_rb * p.m_rb.powi(2) * p.T_b.powi(2) / (four_pi2 * p.m_b),
        C_B: p.rocking_inertia() - p.D * p.m_rb * p.T_b.powi(2) / four_pi2 * s_ratio * zmax,
        C_C: p.restoring_moment()
            - (p.m_b * p.H_b * s_ratio + (p.m_rf * p.H_rf + p.m_sh * p.H_sh)) * zmax,
    }
}

/// The outcome of Eq. (16).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rocking {
    /// The tank rocks with this angular acceleration, rad/s^2 (the positive root of Eq. 15).
    Rocks(f64),
    /// `C_C >= 0`: the overturning moment does not beat the restoring moment; the tank does
    /// not rock.
    NoRocking,
    /// `C_B^2 - 4 C_A C_C < 0`: Eq. (15) has no real root.
    NoRealRoot,
}

impl Rocking {
    /// A short reason for the JSON output; `None` when the tank rocks.
    pub fn reason(&self) -> Option<&'static str> {
        match self {
            Rocking::Rocks(_) => None,
            Rocking::NoRocking => Some("no rocking: C_C >= 0 (restoring moment not exceeded)"),
            Rocking::NoRealRoot => Some("no real root: C_B^2 - 4 C_A C_C < 0"),
        }
    }
}

/// Eq. (16): the angular acceleration of the rocking tank,
/// `theta'' = (-C_B + sqrt(C_B^2 - 4 C_A C_C)) / (2 C_A)`.
///
/// Use for: the peak angular acceleration at the instant of maximum bulging.
///
/// Note: evaluated as `-2 C_C / (C_B + sqrt(C_B^2 - 4 C_A C_C))` when `C_B > 0`, the same root
/// without the cancellation of two nearly equal numbers (here `C_A` is about 1e-3 `C_B`).
/// The discriminant is checked first, then the sign of `C_C`.
pub fn angular_acceleration(c: &Coefficients) -> Rocking {
    let disc = c.C_B * c.C_B - 4.0 * c.C_A * c.C_C;
    if disc < 0.0 {
        return Rocking::NoRealRoot;
    }
    if c.C_C >= 0.0 {
        return Rocking::NoRocking;
    }
    let sq = disc.sqrt();
    let root = if c.C_B > 0.0 {
        -2.0 * c.C_C / (c.C_B + sq)
    } else {
        (-c.C_B + sq) / (2.0 * c.C_A)
    };
    Rocking::Rocks(root)
}

/// Eq. (18): the absolute acceleration of the bulging mass reduced by rocking,
/// `S zmax - (m_rb / m_b) H_rb theta''`, m/s^2 (`theta''` = 0 when the tank does not rock).
pub fn bulging_acceleration(p: &Parameters, s_ratio: f64, zmax: f64, theta_ddot: f64) -> f64 {
    s_ratio * zmax - p.m_rb / p.m_b * p.H_rb * theta_ddot
}

/// Eq. (19a): base shear,
/// `m_b (x1'' + z'') + (m_rf + m_sh + m_bp) zmax - (m_rb H_rb + m_rf H_rf + m_sh H_sh + m_r H_r)
/// theta''`, N.
pub fn base_shear(p: &Parameters, bulging_accel: f64, zmax: f64, theta_ddot: f64) -> f64 {
    p.m_b * bulging_accel + (p.m_rf + p.m_sh + p.m_bp) * zmax
        - (p.m_rb * p.H_rb + p.m_rf * p.H_rf + p.m_sh * p.H_sh + p.m_r * p.H_r) * theta_ddot
}

/// Eq. (19b): vertical reaction at the pivot,
/// `(m_l + m_rf + m_sh + m_bp) g + (m_rb + m_rf + m_sh + m_r) (D/2) theta''`, N.
pub fn reaction(p: &Parameters, theta_ddot: f64) -> f64 {
    (p.m_l + p.m_rf + p.m_sh + p.m_bp) * p.g
        + (p.m_rb + p.m_rf + p.m_sh + p.m_r) * p.D / 2.0 * theta_ddot
}

/// Everything the closed form gives for one `(S, zmax)` pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// `S_AH^ratio(T_b, h_b)`.
    pub s_ratio: f64,
    /// Maximum ground acceleration, m/s^2.
    pub zmax: f64,
    /// The coefficients of Eq. (15).
    pub coefficients: Coefficients,
    /// Eq. (16).
    pub rocking: Rocking,
    /// Eq. (18), m/s^2.
    pub bulging_accel: f64,
    /// Eq. (19a), N.
    pub base_shear: f64,
    /// Eq. (19b), N.
    pub reaction: f64,
    /// Eq. (12), m/s^2.
    pub onset_zmax: f64,
    /// The `C_C = 0` threshold of Eq. (16), m/s^2.
    pub eq16_threshold_zmax: f64,
}

impl Estimate {
    /// The angular acceleration if the tank rocks, rad/s^2.
    pub fn theta_ddot(&self) -> Option<f64> {
        match self.rocking {
            Rocking::Rocks(x) => Some(x),
            _ => None,
        }
    }
}

/// Evaluates Eq. (12), (16), (18), (19a) and (19b) for one `(S, zmax)` pair.
pub fn estimate(p: &Parameters, s_ratio: f64, zmax: f64) -> Estimate {
    let c = coefficients(p, s_ratio, zmax);
    let rocking = angular_acceleration(&c);
    let th = match rocking {
        Rocking::Rocks(x) => x,
        _ => 0.0,
    };
    let bulging_accel = bulging_acceleration(p, s_ratio, zmax, th);
    Estimate {
        s_ratio,
        zmax,
        coefficients: c,
        rocking,
        bulging_accel,
        base_shear: base_shear(p, bulging_accel, zmax, th),
        reaction: reaction(p, th),
        onset_zmax: onset_ground_acceleration(p, s_ratio),
        eq16_threshold_zmax: eq16_threshold(p, s_ratio),
    }
}

/// The closed form re-derived for the planar mechanism that is actually simulated, by the
/// paper's own steps (Eq. 13-16: `sin(theta) ~ 0`, `cos(theta) ~ 1`, centrifugal and Coriolis
/// terms dropped, the spring displacement from the bulging equation at the instant of
/// maximum bulging, `x1'' + z'' = S zmax` in the body's frame).
///
/// Use for: telling a difference between simulation and estimate that comes from the model
/// (the analogue's masses) from one that comes from the closed form itself.
///
/// - Horizontal oscillator (the tank analogue): the bulging equation reads
///   `m_b S zmax - m_b H_b theta'' + k x1 = 0` (Eq. 13 with `m_rb := m_b`, `H_rb := H_b`);
///   the rocking equation has no `m_rb x1 D` inertia (the horizontal spring force has the lever
///   `H_b` whatever `x1`), so `C_A = 0`, `C_B = J_O + m_b H_b^2` and
///   `C_C = M g b - (m_b H_b S + M_e H_e) zmax`, with the body's own `J_O`, `M` (shell, roof,
///   bottom and rocking fluid) and excited parts `M_e` at `H_e`.
/// - Riding oscillator (the 2DOF model): Eq. (16) with `m_rb := m_1`, `H_rb := H_1`, `D := 2b`,
///   the rider's weight in the restoring moment and its rigid inertia `I_1 + m_1 (b^2 + H_1^2)`
///   in `C_B`.
/// - No oscillator (a block): `theta'' = (M_e H_e zmax - M g b) / J_O`.
pub fn mechanism_coefficients(
    m: &crate::mechanism::Mechanism,
    s_ratio: f64,
    zmax: f64,
) -> Coefficients {
    use crate::mechanism::OscillatorMode;
    let b = m.half_width;
    let j_o = m.inertia_about_edge();
    let body_rm = m.body_mass * m.g * b;
    let excited = m.excited_mass * m.excited_cg_height * zmax;
    match &m.oscillator {
        None => Coefficients {
            C_A: 0.0,
            C_B: j_o,
            C_C: body_rm - excited,
        },
        Some(o) if o.mode == OscillatorMode::Horizontal => Coefficients {
            C_A: 0.0,
            C_B: j_o + o.mass * o.height.powi(2),
            C_C: body_rm - (o.mass * o.height * s_ratio * zmax + excited),
        },
        Some(o) => {
            let four_pi2 = 4.0 * PI * PI;
            let d = 2.0 * b;
            Coefficients {
                C_A: d * o.height * o.mass * o.period.powi(2) / four_pi2,
                C_B: j_o + o.inertia + o.mass * (b * b + o.height.powi(2))
                    - d * o.mass * o.period.powi(2) / four_pi2 * s_ratio * zmax,
                C_C: (m.body_mass + o.mass) * m.g * b
                    - (o.mass * o.height * s_ratio * zmax + excited),
            }
        }
    }
}

/// [`angular_acceleration`] of [`mechanism_coefficients`], accepting `C_A = 0` (then the root
/// of the linear equation `C_B theta'' + C_C = 0`).
pub fn mechanism_estimate(m: &crate::mechanism::Mechanism, s_ratio: f64, zmax: f64) -> Rocking {
    let c = mechanism_coefficients(m, s_ratio, zmax);
    if c.C_A == 0.0 {
        if c.C_C >= 0.0 {
            Rocking::NoRocking
        } else {
            Rocking::Rocks(-c.C_C / c.C_B)
        }
    } else {
        angular_acceleration(&c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> Parameters {
        Parameters {
            D: 10.0,
            g: 9.81,
            T_b: 0.4,
            m_b: 1000.0,
            H_b: 3.0,
            m_r: 500.0,
            H_r: 4.0,
            R_r: 5f64.hypot(4.0),
            I_r: 1000.0,
            m_rb: 200.0,
            H_rb: 3.0,
            m_sh: 0.0,
            H_sh: 5.0,
            R_sh: 5f64.hypot(5.0),
            I_sh: 0.0,
            m_rf: 0.0,
            H_rf: 0.0,
            R_rf: 5.0,
            I_rf: 0.0,
            m_bp: 0.0,
            m_l: 5000.0,
        }
    }

    #[test]
    fn root_satisfies_the_quadratic() {
        let p = params();
        let c = coefficients(&p, 10.0, 5.0);
        let Rocking::Rocks(x) = angular_acceleration(&c) else {
            panic!("expected rocking, C = {c:?}")
        };
        let residual = c.C_A * x * x + c.C_B * x + c.C_C;
        // The residual is rounding of terms of size |C_C|.
        assert!(residual.abs() < 1e-9 * c.C_C.abs(), "residual {residual}");
        assert!(x > 0.0);
    }

    #[test]
    fn small_ground_motion_does_not_rock() {
        let p = params();
        let e = estimate(&p, 1.0, 0.01);
        assert_eq!(e.rocking, Rocking::NoRocking);
        // Without rocking Eq. (18) is the spectral value itself.
        assert_eq!(e.bulging_accel, 0.01);
    }

    #[test]
    fn negative_discriminant_is_reported() {
        let c = Coefficients {
            C_A: 1.0,
            C_B: 1.0,
            C_C: 1.0,
        };
        assert_eq!(angular_acceleration(&c), Rocking::NoRealRoot);
    }

    #[test]
    fn thresholds_are_where_the_moments_balance() {
        let mut p = params();
        p.m_sh = 300.0;
        let z = eq16_threshold(&p, 8.0);
        let c = coefficients(&p, 8.0, z);
        assert!(c.C_C.abs() < 1e-9 * p.restoring_moment(), "C_C = {}", c.C_C);
        let z12 = onset_ground_acceleration(&p, 8.0);
        let om = (p.m_b * p.H_b * 8.0 + p.m_sh * p.H_sh) * z12;
        let rm = p.m_sh * p.D * p.g / 2.0;
        assert!((om - rm).abs() < 1e-9 * rm, "OM {om} RM {rm}");
    }
}
