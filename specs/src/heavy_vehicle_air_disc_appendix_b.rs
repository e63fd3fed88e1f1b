//! The paper's brake with Appendix B as printed (docs/model.md section 6, `appendix-b` set).

use model_macros::brake_model;

brake_model! {
    /// The paper's brake with Appendix B as printed: `EI1 = 8.994e4`, `k_p6 = 1e9`, pistons 0.75 kg.
    ///
    /// For comparing with the paper's own numbers: with this `EI1` the bare disc is too stiff for
    /// Table 1 (docs/model.md section 6), so the paper's squeal frequencies cannot appear.
    /// Compiled from `examples/heavy_vehicle_appendix_b.toml` (the calibrated file and these
    /// three changes), the file `model_core::brakes::appendix_b()` reads.
    pub struct HeavyVehicleAirDiscAppendixB: from "../examples/heavy_vehicle_appendix_b.toml";
}
