//! Dormand-Prince 5(4) with adaptive steps, its 4th-order dense output and event location:
//! the integrator of the direct engines ([`crate::ode`], [`crate::paper`]).
//!
//! [`advance`] integrates `y' = f(t, y)` from `t` towards `t_limit` and stops at the first
//! event: an event function that is positive crosses to zero or below (located on the dense
//! output by bisection to 1e-13 s). Every accepted step is handed to a callback with its dense
//! output, so that the caller can sample the solution on its own grid.

/// Settings of the integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative error tolerance per step.
    pub rtol: f64,
    /// Absolute error tolerance per step (in the units of each state component).
    pub atol: f64,
    /// Largest step, s.
    pub max_step: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            rtol: 1e-10,
            atol: 1e-14,
            max_step: 2e-3,
        }
    }
}

/// An error of the integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Failure {
    /// The state became NaN or infinite at `t`.
    NotFinite {
        /// Time, s.
        t: f64,
    },
    /// The step size fell below 1e-12 s at `t`.
    StepTooSmall {
        /// Time, s.
        t: f64,
    },
}

// Dormand-Prince 5(4) coefficients.
const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
// Dense output coefficients (Hairer & Wanner, DOPRI5 "contd5").
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// One accepted step with its dense output.
#[derive(Debug, Clone, Copy)]
pub struct Step<const K: usize> {
    /// Start of the step, s.
    pub t0: f64,
    /// End of the step (or the event that cut it short), s.
    pub t1: f64,
    h: f64,
    rcont: [[f64; K]; 5],
}

impl<const K: usize> Step<K> {
    /// The solution at `t` in `[t0, t0 + h]` (4th order).
    pub fn eval(&self, t: f64) -> [f64; K] {
        let s = ((t - self.t0) / self.h).clamp(0.0, 1.0);
        let s1 = 1.0 - s;
        let r = &self.rcont;
        std::array::from_fn(|i| {
            r[0][i] + s * (r[1][i] + s1 * (r[2][i] + s * (r[3][i] + s1 * r[4][i])))
        })
    }
}

/// Where [`advance`] stopped.
#[derive(Debug, Clone, Copy)]
pub struct Stop<const K: usize> {
    /// Time, s.
    pub t: f64,
    /// State at `t`.
    pub y: [f64; K],
    /// The event that fired (its index), or `None` at `t_limit`.
    pub event: Option<usize>,
    /// A step size to continue with, s.
    pub h: f64,
}

/// Integrates from `(t, y)` towards `t_limit`, stopping at the first event.
///
/// `events(t, y)` returns `M` event functions; one that is positive at the start of a step
/// and zero or negative at its end (or zero at the start and negative at the end) fires.
/// `on_step` receives every accepted step, cut at the event if one fired.
#[allow(clippy::too_many_arguments)]
pub fn advance<const K: usize, const M: usize>(
    f: impl Fn(f64, &[f64; K]) -> [f64; K],
    events: impl Fn(f64, &[f64; K]) -> [f64; M],
    mut t: f64,
    mut y: [f64; K],
    t_limit: f64,
    mut h: f64,
    tol: &Tolerances,
    mut on_step: impl FnMut(&Step<K>),
) -> Result<Stop<K>, Failure> {
    let mut k1 = f(t, &y);
    let mut ev0 = events(t, &y);
    let mut guard = 0usize;
    while t < t_limit {
        guard += 1;
        if guard > 50_000_000 {
            return Err(Failure::StepTooSmall { t });
        }
        let mut hh = h.min(tol.max_step).min(t_limit - t);
        let at_limit = (t_limit - t) <= hh * (1.0 + 1e-12);
        if at_limit {
            hh = t_limit - t;
        }
        let (y_new, ks, err) = dopri_step(&f, t, &y, &k1, hh, tol);
        if !y_new.iter().all(|v| v.is_finite()) {
            if hh > 1e-12 {
                h = hh * 0.2;
                continue;
            }
            return Err(Failure::NotFinite { t });
        }
        if err > 1.0 {
            h = hh * (0.9 * err.powf(-0.2)).max(0.2);
            if h < 1e-12 {
                return Err(Failure::StepTooSmall { t });
            }
            continue;
        }
        let t_new = if at_limit { t_limit } else { t + hh };
        let mut step = Step {
            t0: t,
            t1: t_new,
            h: t_new - t,
            rcont: dense(&y, &y_new, &ks, hh),
        };
        let ev1 = events(t_new, &y_new);
        let mut fired: Option<(f64, usize)> = None;
        for i in 0..M {
            let crossed = (ev0[i] > 0.0 && ev1[i] <= 0.0) || (ev0[i] == 0.0 && ev1[i] < 0.0);
            if crossed && ev1[i].is_finite() {
                let te = bisect(|tt| events(tt, &step.eval(tt))[i], t, t_new, ev0[i] > 0.0);
                if fired.is_none_or(|(tb, _)| te < tb) {
                    fired = Some((te, i));
                }
            }
        }
        h = if err > 0.0 {
            hh * (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        } else {
            hh * 5.0
        };
        match fired {
            Some((te, i)) => {
                step.t1 = te;
                on_step(&step);
                return Ok(Stop {
                    t: te,
                    y: step.eval(te),
                    event: Some(i),
                    h,
                });
            }
            None => {
                on_step(&step);
                t = t_new;
                y = y_new;
                k1 = ks[6];
                ev0 = ev1;
            }
        }
    }
    Ok(Stop {
        t,
        y,
        event: None,
        h,
    })
}

fn dopri_step<const K: usize>(
    f: &impl Fn(f64, &[f64; K]) -> [f64; K],
    t: f64,
    y: &[f64; K],
    k1: &[f64; K],
    h: f64,
    tol: &Tolerances,
) -> ([f64; K], [[f64; K]; 7], f64) {
    let mut k = [[0.0; K]; 7];
    k[0] = *k1;
    for s in 1..7 {
        let mut ys = *y;
        for (i, v) in ys.iter_mut().enumerate() {
            for (j, kj) in k.iter().enumerate().take(s) {
                *v += h * A[s][j] * kj[i];
            }
        }
        k[s] = f(t + C[s] * h, &ys);
    }
    let mut y_new = *y;
    for (i, v) in y_new.iter_mut().enumerate() {
        for j in 0..6 {
            *v += h * A[6][j] * k[j][i];
        }
    }
    // Error estimate, scaled by the tolerances (<= 1 accepts).
    let mut err: f64 = 0.0;
    for i in 0..K {
        let mut e = 0.0;
        for j in 0..7 {
            e += h * E[j] * k[j][i];
        }
        let sc = tol.atol + tol.rtol * y[i].abs().max(y_new[i].abs());
        err = err.max((e / sc).abs());
    }
    (y_new, k, err)
}

fn dense<const K: usize>(y0: &[f64; K], y1: &[f64; K], k: &[[f64; K]; 7], h: f64) -> [[f64; K]; 5] {
    let mut r = [[0.0; K]; 5];
    for i in 0..K {
        let dy = y1[i] - y0[i];
        let bspl = h * k[0][i] - dy;
        r[0][i] = y0[i];
        r[1][i] = dy;
        r[2][i] = bspl;
        r[3][i] = dy - h * k[6][i] - bspl;
        let mut d = 0.0;
        for j in 0..7 {
            d += D[j] * k[j][i];
        }
        r[4][i] = h * d;
    }
    r
}

/// The first crossing of `g` from `before` (positive, or zero) to non-positive in `[a, b]`.
fn bisect(g: impl Fn(f64) -> f64, mut a: f64, mut b: f64, strictly_positive_start: bool) -> f64 {
    let before = |v: f64| {
        if strictly_positive_start {
            v > 0.0
        } else {
            v >= 0.0
        }
    };
    for _ in 0..200 {
        if b - a < 1e-13 {
            break;
        }
        let mid = 0.5 * (a + b);
        if before(g(mid)) {
            a = mid;
        } else {
            b = mid;
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A harmonic oscillator against its exact solution, and the time it crosses zero.
    #[test]
    fn oscillator_and_event() {
        let w = 2.0;
        let f = |_t: f64, y: &[f64; 2]| [y[1], -w * w * y[0]];
        let ev = |_t: f64, y: &[f64; 2]| [y[0]];
        let mut worst: f64 = 0.0;
        let stop = advance(
            f,
            ev,
            0.0,
            [1.0, 0.0],
            10.0,
            1e-3,
            &Tolerances::default(),
            |s| {
                let tm = 0.5 * (s.t0 + s.t1);
                worst = worst.max((s.eval(tm)[0] - (w * tm).cos()).abs());
            },
        )
        .unwrap();
        let exact = std::f64::consts::PI / (2.0 * w);
        assert_eq!(stop.event, Some(0));
        assert!((stop.t - exact).abs() < 1e-12, "{} vs {exact}", stop.t);
        assert!(worst < 1e-8, "dense output error {worst}");
    }
}
