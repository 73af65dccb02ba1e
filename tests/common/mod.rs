//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::Path;

use tankrock::model::{self, Model, TankModel, TwoDofModel};

/// Loads a bundled model file.
pub fn load(name: &str) -> Model {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("models")
        .join(name);
    model::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// The paper's tank.
pub fn tank() -> TankModel {
    match load("lng-51m.toml") {
        Model::Tank(t) => t,
        _ => panic!("lng-51m.toml is not a tank"),
    }
}

/// The 2DOF model.
pub fn twodof() -> TwoDofModel {
    match load("twodof.toml") {
        Model::TwoDof(t) => t,
        _ => panic!("twodof.toml is not a twodof model"),
    }
}

/// Largest absolute value.
pub fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}
