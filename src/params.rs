//! The model's physical and numerical parameters (SPEC §1). Per-cell activities live on
//! the tissue; everything here is shared by all cells.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Parameters of the vertex model and its integrator. `Default` is the paper's baseline.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ModelParams {
    /// k_A, area stiffness. Default 1.
    pub k_area: f64,
    /// k_P, perimeter stiffness. Default 0.02.
    pub k_perimeter: f64,
    /// p₀, target perimeter (preferred area is 1). Default 3.95, the fluid side of the
    /// passive rigidity transition.
    pub target_perimeter: f64,
    /// Δt, the explicit Euler time step. Default 0.01.
    pub dt: f64,
    /// ℓ_T1: a junction shorter than this after a move undergoes a T1. Default 0.01.
    pub t1_threshold: f64,
    /// ℓ'_T1: length of the junction a T1 creates. Default 0.011 (1.1 ℓ_T1).
    pub t1_new_length: f64,
}

impl Default for ModelParams {
    fn default() -> Self {
        ModelParams {
            k_area: 1.0,
            k_perimeter: 0.02,
            target_perimeter: 3.95,
            dt: 0.01,
            t1_threshold: 0.01,
            t1_new_length: 0.011,
        }
    }
}

impl ModelParams {
    /// Rejects values the model cannot run with, naming the parameter.
    pub fn validate(&self) -> Result<()> {
        let positive = [
            ("k_area", self.k_area),
            ("p0", self.target_perimeter),
            ("dt", self.dt),
            ("t1_threshold", self.t1_threshold),
            ("t1_new_length", self.t1_new_length),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(name, format!("{v} must be a positive number")));
            }
        }
        if !(self.k_perimeter.is_finite() && self.k_perimeter >= 0.0) {
            return Err(Error::invalid(
                "k_perimeter",
                format!("{} must be a non-negative number", self.k_perimeter),
            ));
        }
        if self.t1_new_length < self.t1_threshold {
            return Err(Error::invalid(
                "t1_new_length",
                format!(
                    "{} is shorter than t1_threshold = {}: the new junction would flip straight back",
                    self.t1_new_length, self.t1_threshold
                ),
            ));
        }
        if self.dt > 0.1 {
            return Err(Error::invalid(
                "dt",
                format!("{} is too large for explicit Euler here (the paper uses 0.01)", self.dt),
            ));
        }
        Ok(())
    }
}
