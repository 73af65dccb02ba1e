//! # tankrock
//!
//! A rigid-body cross-check of the closed-form estimate of tank rocking in T. Taniguchi et al.,
//! *Analysis of tank rocking motion based on a spring-mass-rigid-body combined model and
//! magnification factor*.
//!
//! The data flow follows the module names:
//! model file -> [`model`] (validated description) -> [`analytic`] (the paper's closed form,
//! Section 4) with `S` from [`magnification`] (paper Fig. 9).

pub mod analytic;
pub mod error;
pub mod magnification;
pub mod model;
