//! The paper's brake with the calibrated parameter set (docs/model.md section 6): the default
//! model, compiled from the one description of it, `examples/heavy_vehicle.toml`.

use model_macros::brake_model;

brake_model! {
    /// Heavy-vehicle air disc brake of Flint & Hulten (2002), calibrated set (docs/model.md section 6).
    ///
    /// 66 degrees of freedom: a 20-function disc, two 20-function pads, two pistons, and the
    /// caliper's housing and finger halves, which translate and pitch. `EI1` is fitted to the
    /// paper's Table 1; `k_m` and `t` to Table 1 and eq. 15. Compiled from
    /// `examples/heavy_vehicle.toml`, the file `model_core::brakes::calibrated()` reads.
    pub struct HeavyVehicleAirDisc: from "../examples/heavy_vehicle.toml";
}
