//! The paper's own equations of motion, Eq. (6)-(7), integrated: a check that the integration
//! is the printed equations, and that the closed form (Eq. 13-16) is recovered in its own
//! limit.

mod common;

use tankrock::analytic::{self, Parameters};
use tankrock::excitation::GroundMotion;
use tankrock::paper::{self, PaperSettings, PaperTank};
use tankrock::probe::Support;

fn tank() -> (tankrock::model::TankModel, PaperTank) {
    let t = common::tank();
    let p = PaperTank::from_tank(&t, 0.04).unwrap();
    (t, p)
}

/// Eq. (6) and (7) transcribed again, independently of `tankrock::paper`, straight from the
/// paper's printed text (left pivot), with the damping `c x1'` the engine adds to Eq. (6):
/// the residuals of the two equations at a state and its accelerations.
fn printed_residuals(
    p: &PaperTank,
    g: f64,
    z: f64,
    y: [f64; 4],
    thdd: f64,
    x1dd: f64,
) -> (f64, f64) {
    let (th, thd, x1, x1d) = (y[0], y[1], y[2], y[3]);
    // R_b sin a_b, R_b cos a_b etc. as the engine derives them (D/2 and the heights).
    let (rb_s, rb_c) = (p.a_b, p.h_b);
    let (rrb_s, rrb_c) = (p.a_rb, p.h_rb);
    let r_rb = rrb_s.hypot(rrb_c);
    let alpha_rb = rrb_s.atan2(rrb_c);
    // Eq. (6): m_b x1'' - m_rb R_rb theta'' cos a_rb + m_b g sin theta
    //          - m_rb (x1 + R_rb sin a_rb) theta'^2 + k x1 + m_b z'' cos theta = 0
    let eq6 = p.m_b * x1dd - p.m_rb * r_rb * thdd * alpha_rb.cos() + p.m_b * g * th.sin()
        - p.m_rb * (x1 + r_rb * alpha_rb.sin()) * thd * thd
        + p.k * x1
        + p.c * x1d
        + p.m_b * z * th.cos();
    // Eq. (7), term by term.
    let mut inertia = p.m_rb * (x1 * x1 + 2.0 * x1 * r_rb * alpha_rb.sin());
    let mut grav = 0.0;
    let mut exc = 0.0;
    for q in &p.parts {
        let r = q.a.hypot(q.h);
        let alpha = q.a.atan2(q.h);
        inertia += q.inertia + q.mass * r * r;
        grav += q.mass * r * (alpha - th).sin();
        if q.excited {
            exc += q.mass * r * (alpha - th).cos();
        }
    }
    let r_b = rb_s.hypot(rb_c);
    let alpha_b = rb_s.atan2(rb_c);
    let eq7 = inertia * thdd - p.m_b * x1dd * r_b * alpha_b.cos()
        + 2.0 * p.m_rb * x1d * thd * (x1 + r_rb * alpha_rb.sin())
        + grav * g
        - p.m_b * (r_b * (alpha_b - th).cos() + x1 * th.sin()) * z
        - exc * z;
    (eq6, eq7)
}

/// With the motion of a run fed back (the FE protocol at Table 1's 10 m/s^2, where the tank
/// rocks hard), every pivoting sample satisfies the printed Eq. (6) and (7) to round-off:
/// residuals below 1e-9 of the largest term (the terms are 1e8-1e10 N and N m; double
/// precision leaves ~1e-16 of each, and the transcription differs in the order of the
/// operations only). A wrong sign, factor or missing term shows at 1e-3 or more.
#[test]
fn the_integration_is_the_printed_equations() {
    let (_, p) = tank();
    let ground = GroundMotion::fe_protocol(10.0);
    let run = paper::simulate(
        &p,
        &ground,
        2.5,
        &PaperSettings {
            max_steps: None,
            output_dt: 1e-3,
            tol: Default::default(),
            restitution: 0.0,
        },
    )
    .unwrap();
    let s = &run.series;
    let mut checked = 0;
    let mut worst: (f64, f64) = (0.0, 0.0);
    let landing_sample = |k: usize| {
        run.events
            .landings
            .iter()
            .any(|l| (l.t - s.t[k]).abs() < 1.5e-3)
    };
    for k in 0..s.len() {
        // The raw angular acceleration carries each landing's impulse as a spike.
        if landing_sample(k) {
            continue;
        }
        let sign = match s.support[k] {
            Support::Left => 1.0,
            Support::Right => -1.0,
            _ => continue,
        };
        let t = s.t[k];
        let g = p.g * ground.gravity_scale(t);
        let z = sign * s.ground_accel[k];
        let y = [
            sign * s.theta[k],
            sign * s.omega[k],
            sign * s.bulging_disp[k],
            sign * s.bulging_vel[k],
        ];
        let x1dd = sign * (s.bulging_abs_accel[k] - s.ground_accel[k]);
        let (e6, e7) = printed_residuals(&p, g, z, y, sign * s.theta_ddot[k], x1dd);
        // Scales: the spring force and the gravity moment.
        let s6 = p.k * s.bulging_disp[k].abs() + p.m_b * g;
        let s7 = p.gravity_moment(g, 0.0);
        worst.0 = worst.0.max(e6.abs() / s6);
        worst.1 = worst.1.max(e7.abs() / s7);
        checked += 1;
    }
    eprintln!(
        "{checked} pivoting samples: worst relative residual Eq. (6) {:.2e}, Eq. (7) {:.2e}",
        worst.0, worst.1
    );
    assert!(checked > 500, "only {checked} pivoting samples");
    assert!(worst.0 < 1e-9 && worst.1 < 1e-9, "residuals {worst:?}");
}

/// The closed form in its own limit: at theta = theta' = 0, x1' = 0 (x1 at its peak) and
/// z'' = zmax, with the state x1 at which the instantaneous solve of Eq. (6)-(7) gives
/// x1'' + z'' = S zmax (Eq. 10), and with the two terms Section 4 drops that do not vanish
/// there (the uplifted plate, m_rb x1^2), Eq. (6)-(7) give the theta'' of Eq. (16) to 1e-9.
/// Tolerance: the root of x1 is found to 1e-15 relative and both sides are the same algebra
/// (Eq. 13 and 14 are Eq. 6 and 7 at that state), so only round-off separates them.
#[test]
fn eq16_is_recovered_in_its_limit() {
    let (t, p) = tank();
    let lim = p.closed_form_limit();
    let params = Parameters::from_tank(&t, 0.04, true).unwrap();
    for (s, zmax) in [
        (5.0, 10.0),
        (10.0, 10.0),
        (15.0, 10.0),
        (10.0, 1.0),
        (23.3, 1.0),
    ] {
        let solve = |x1: f64| lim.accelerations(p.g, zmax, &[0.0, 0.0, x1, 0.0]);
        // Secant iterations on x1 (x1'' + z'' is smooth and monotone in x1 here).
        let f = |x1: f64| solve(x1).1 + zmax - s * zmax;
        let (mut a, mut b) = (0.0, 0.1);
        for _ in 0..60 {
            let (fa, fb) = (f(a), f(b));
            if fb == fa {
                break;
            }
            let c = b - fb * (b - a) / (fb - fa);
            a = b;
            b = c;
            if (b - a).abs() < 1e-15 * b.abs().max(1e-12) {
                break;
            }
        }
        let x1 = b;
        let (thdd, x1dd) = solve(x1);
        assert!((x1dd + zmax - s * zmax).abs() < 1e-9 * s * zmax);
        let est = analytic::estimate(&params, s, zmax);
        match est.theta_ddot() {
            Some(closed) => {
                eprintln!(
                    "S {s} zmax {zmax}: Eq. (6)-(7) {thdd:.12} rad/s^2, Eq. (16) {closed:.12}"
                );
                assert!(
                    (thdd - closed).abs() < 1e-9 * closed.abs(),
                    "S {s} zmax {zmax}: {thdd} vs {closed}"
                );
            }
            None => {
                // No rocking in the closed form: the instantaneous solve pulls into the
                // ground (theta'' <= 0).
                eprintln!("S {s} zmax {zmax}: no rocking; Eq. (6)-(7) theta'' {thdd}");
                assert!(thdd <= 0.0, "{thdd}");
            }
        }
    }
}

/// The two onsets the paper's equations give: their own moment balance (the rocking fluid's
/// weight included) and Eq. (8)'s (shell and roof only), which comes first; the run lifts
/// later than Eq. (8) says under the FE protocol.
#[test]
fn eq8_onset_precedes_the_equations_own_balance() {
    let (_, p) = tank();
    let run = paper::simulate(
        &p,
        &GroundMotion::fe_protocol(1.0),
        3.0,
        &PaperSettings {
            max_steps: None,
            output_dt: 1e-3,
            tol: Default::default(),
            restitution: 0.0,
        },
    )
    .unwrap();
    let lift = run.events.onset.expect("the equations lift the tank").t;
    let eq8 = run.onset_eq8.expect("Eq. (8) is exceeded").0;
    eprintln!("Eq. (8) onset {eq8:.4} s, the equations' own {lift:.4} s");
    assert!(eq8 < lift);
}
