//! The paper's brake (calibrated set) with damping of every kind the model knows.

use model_macros::brake_model;

brake_model! {
    /// The calibrated heavy-vehicle brake with damping (docs/model.md, damping): global Rayleigh
    /// damping, modal ratios and loss factors on the disc and pads, lining dashpots, and
    /// dashpots beside the caliper and abutment springs.
    ///
    /// The values are illustrative (small, uneven between disc and pads), not fitted: the
    /// declaration exercises every damping field on both roads. They are the difference
    /// `specs/brakes/heavy_vehicle_damped.toml` (a TOML file because it adds a parameter,
    /// `zeta_pad`, which a declaration's statements cannot).
    pub struct HeavyVehicleAirDiscDamped: from "brakes/heavy_vehicle_damped.toml";
}
