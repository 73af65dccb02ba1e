//! Physical ranges: what a tank, a block, the 2DOF model or a ground motion can be.
//!
//! The model readers ([`crate::model`], [`crate::excitation`]) check structure: a number where
//! a number belongs, positive masses, a damping ratio below 1. A value can pass them and
//! still describe nothing that exists: a 1e308 m tank, a 100 000 g shake. The ranges here
//! catch that; the command line turns each finding into an error, or into a warning with
//! `--allow-extreme` where a user may mean it (a thought experiment, a test of the tool).
//!
//! Every range states its source. They are wide on purpose: they are for values that are
//! wrong, not for values that are unusual.

use std::fmt;

use crate::excitation::{GroundMotion, Motion};
use crate::model::Model;

/// A physical range of one quantity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// What is bounded.
    pub what: &'static str,
    /// Unit of the bounds.
    pub unit: &'static str,
    /// Smallest physical value.
    pub lo: f64,
    /// Largest physical value.
    pub hi: f64,
    /// Why these bounds.
    pub source: &'static str,
}

/// Tank diameter.
pub const TANK_DIAMETER: Range = Range {
    what: "tank diameter",
    unit: "m",
    lo: 1.0,
    hi: 200.0,
    source: "the largest storage tanks built are about 100 m across (LNG, crude oil)",
};
/// Tank shell height.
pub const TANK_HEIGHT: Range = Range {
    what: "tank shell height",
    unit: "m",
    lo: 1.0,
    hi: 100.0,
    source: "storage tank shells stand up to about 50 m",
};
/// Liquid density.
pub const LIQUID_DENSITY: Range = Range {
    what: "liquid density",
    unit: "kg/m^3",
    lo: 300.0,
    hi: 2000.0,
    source: "stored liquids: LNG 420-470, oil 700-1000, water 1000, sulfuric acid 1830 kg/m^3",
};
/// Gravity.
pub const GRAVITY: Range = Range {
    what: "gravitational acceleration g",
    unit: "m/s^2",
    lo: 9.7,
    hi: 9.9,
    source: "9.78-9.83 m/s^2 over the Earth's surface",
};
/// A natural period of a structure or of the fluid's bulging mode, and a ground-motion period.
pub const PERIOD: Range = Range {
    what: "period",
    unit: "s",
    lo: 0.01,
    hi: 20.0,
    source: "the band of engineering response spectra (0.01-10 s) and of ground motion",
};
/// A structural damping ratio.
pub const DAMPING: Range = Range {
    what: "damping ratio",
    unit: "",
    lo: 0.0,
    hi: 0.3,
    source: "structural and sloshing damping is 0.5-10 %; 30 % is far beyond",
};
/// A block's dimension.
pub const BODY_SIZE: Range = Range {
    what: "body dimension",
    unit: "m",
    lo: 0.01,
    hi: 200.0,
    source: "from laboratory specimens to the largest tanks",
};
/// A block's density.
pub const SOLID_DENSITY: Range = Range {
    what: "density",
    unit: "kg/m^3",
    lo: 50.0,
    hi: 25000.0,
    source: "foams (50) to the densest metals (osmium, 22 600 kg/m^3)",
};
/// Peak ground acceleration.
pub const GROUND_ACCELERATION: Range = Range {
    what: "peak ground acceleration",
    unit: "m/s^2",
    lo: 0.0,
    hi: 50.0,
    source: "the largest recorded peaks are about 3-4 g (30-40 m/s^2)",
};
/// Length of a ground motion.
pub const MOTION_DURATION: Range = Range {
    what: "ground motion duration",
    unit: "s",
    lo: 0.0,
    hi: 600.0,
    source: "strong shaking of the longest earthquakes lasts a few minutes",
};

/// A value outside its physical range.
#[derive(Debug, Clone, PartialEq)]
pub struct OutOfRange {
    /// Where the value came from (a model key or a flag).
    pub key: String,
    /// The value.
    pub value: f64,
    /// Its range.
    pub range: Range,
}

impl fmt::Display for OutOfRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let r = &self.range;
        let v = self.value;
        let shown = if v != 0.0 && (v.abs() >= 1e6 || v.abs() < 1e-3) {
            format!("{v:e}")
        } else {
            format!("{v}")
        };
        write!(
            f,
            "{} = {shown} is outside the physical range of a {} [{}, {}] {} ({})",
            self.key, r.what, r.lo, r.hi, r.unit, r.source
        )
    }
}

/// `value` (named `key`) against `range`: `None` when it lies within.
pub fn check_value(key: &str, value: f64, range: Range) -> Option<OutOfRange> {
    (!(value >= range.lo && value <= range.hi)).then(|| OutOfRange {
        key: key.to_string(),
        value,
        range,
    })
}

fn check(out: &mut Vec<OutOfRange>, key: &str, value: f64, range: Range) {
    out.extend(check_value(key, value, range));
}

/// The model values outside their physical ranges (keys as in the model file).
pub fn check_model(model: &Model) -> Vec<OutOfRange> {
    let mut out = Vec::new();
    match model {
        Model::Tank(t) => {
            check(&mut out, "g", t.g, GRAVITY);
            check(&mut out, "tank.D", t.diameter, TANK_DIAMETER);
            check(&mut out, "tank.L", t.shell_height, TANK_HEIGHT);
            check(&mut out, "fluid.rho", t.fluid_density, LIQUID_DENSITY);
            check(&mut out, "bulging.T_b", t.bulging.period, PERIOD);
            check(&mut out, "bulging.h_b", t.bulging.damping, DAMPING);
            // Heights of the effective masses lie within the tank (a little above the
            // liquid for the shell and roof is fine, below the bottom is not).
            let top = 2.0 * t.shell_height;
            let height = Range {
                what: "height within the tank",
                unit: "m",
                lo: 0.0,
                hi: top,
                source:
                    "an effective mass or part sits between the bottom and twice the shell height",
            };
            check(&mut out, "bulging.H_b", t.bulging.height, height);
            check(&mut out, "shell.H_sh", t.shell.height, height);
            if let Some(r) = &t.roof {
                check(&mut out, "roof.H_rf", r.height, height);
            }
            for (i, u) in t.uplift.iter().enumerate() {
                check(&mut out, &format!("uplift[{i}].H_r"), u.h_r, height);
                check(&mut out, &format!("uplift[{i}].H_rb"), u.h_rb, height);
            }
        }
        Model::Block(b) => {
            check(&mut out, "g", b.g, GRAVITY);
            check(&mut out, "block.width", b.width, BODY_SIZE);
            check(&mut out, "block.height", b.height, BODY_SIZE);
            check(&mut out, "block.depth", b.depth, BODY_SIZE);
            check(&mut out, "block.density", b.density, SOLID_DENSITY);
        }
        Model::TwoDof(d) => {
            check(&mut out, "g", d.g, GRAVITY);
            check(&mut out, "body.B", d.width, BODY_SIZE);
            check(&mut out, "body.height", d.height, BODY_SIZE);
            check(&mut out, "body.depth", d.depth, BODY_SIZE);
            check(&mut out, "spring_mass.T_1", d.t_1, PERIOD);
            check(&mut out, "spring_mass.h_1", d.h_damping, DAMPING);
        }
    }
    out
}

/// A vertical ground acceleration: below `g` (at `g` a body on the ground is weightless).
pub const VERTICAL_ACCELERATION: Range = Range {
    what: "peak vertical ground acceleration",
    unit: "m/s^2",
    lo: 0.0,
    hi: 9.0,
    source: "recorded vertical peaks reach 1-2 g near a fault, but above g (9.81 m/s^2) the ground falls away under the body and the contact models here do not apply",
};

/// The values of one component outside their physical ranges; `flag` prefixes its flags
/// (`""` for the horizontal component's `--amplitude`, `"vertical-"` for
/// `--vertical-amplitude`).
fn check_motion(out: &mut Vec<OutOfRange>, motion: &Motion, flag: &str, peak: Range) {
    match motion {
        Motion::Harmonic {
            amplitude,
            period,
            duration,
            ..
        } => {
            check(out, &format!("--{flag}amplitude"), amplitude.abs(), peak);
            check(out, &format!("--{flag}period"), *period, PERIOD);
            check(out, "--duration", *duration, MOTION_DURATION);
        }
        Motion::Pulse {
            amplitude,
            duration,
            ..
        } => {
            check(out, &format!("--{flag}amplitude"), amplitude.abs(), peak);
            check(out, "--duration", *duration, MOTION_DURATION);
        }
        Motion::Record(r) => {
            let what = if flag.is_empty() {
                "record PGA (after --scale)".to_string()
            } else {
                "vertical record peak (after --scale)".to_string()
            };
            check(out, &what, r.pga(), peak);
            let length = r.times.last().copied().unwrap_or(0.0) - r.times[0];
            check(out, "record length", length, MOTION_DURATION);
        }
    }
}

/// The ground-motion values outside their physical ranges (keys as the flags that set them).
pub fn check_ground(ground: &GroundMotion) -> Vec<OutOfRange> {
    let mut out = Vec::new();
    check_motion(&mut out, &ground.horizontal, "", GROUND_ACCELERATION);
    match &ground.horizontal_y {
        Some(Motion::Harmonic { amplitude, .. } | Motion::Pulse { amplitude, .. }) => check(
            &mut out,
            "--amplitude-y",
            amplitude.abs(),
            GROUND_ACCELERATION,
        ),
        Some(Motion::Record(r)) => check(
            &mut out,
            "second horizontal record PGA (after --scale)",
            r.pga(),
            GROUND_ACCELERATION,
        ),
        None => {}
    }
    if let Some(v) = &ground.vertical {
        check_motion(&mut out, v, "vertical-", VERTICAL_ACCELERATION);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bundled_models_are_physical_and_absurd_ones_are_not() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
        for f in [
            "lng-51m.toml",
            "water-30m.toml",
            "slender-12m.toml",
            "housner-block.toml",
            "twodof.toml",
        ] {
            let m = crate::model::load(&dir.join(f)).unwrap();
            assert!(check_model(&m).is_empty(), "{f}: {:?}", check_model(&m));
        }
        let text = std::fs::read_to_string(dir.join("lng-51m.toml")).unwrap();
        let huge = text.replace("D = 51.5 ", "D = 1e308 ");
        let m = crate::model::parse(std::path::Path::new("x.toml"), &huge).unwrap();
        let found = check_model(&m);
        assert_eq!(found.len(), 1, "{found:?}");
        assert_eq!(found[0].key, "tank.D");
        assert!(found[0].to_string().contains("[1, 200] m"), "{}", found[0]);
        let shake = GroundMotion::harmonic(1e6, 0.4, 0.0, 4.0);
        assert_eq!(check_ground(&shake)[0].key, "--amplitude");
        assert!(check_ground(&GroundMotion::fe_protocol(10.0)).is_empty());
    }
}
