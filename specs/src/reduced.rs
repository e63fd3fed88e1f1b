//! The paper's brake with 10 test functions per beam instead of 20 (36 dofs).

use model_macros::brake_model;

brake_model! {
    /// The calibrated brake reduced to 10 + 10 + 10 test functions (36 dofs).
    ///
    /// For convergence checks (the paper's Figs. 4 and 5) and quick sweeps: the disc keeps
    /// nodal diameters 1 to 5 only, so the 6 and 8 nodal-diameter squeal of the full model is
    /// outside this basis; the pads keep 8 elastic modes each.
    pub struct HeavyVehicleAirDiscReduced: from "../examples/heavy_vehicle.toml";

    disc disc { functions: 10 }
    pad outer { functions: 10 }
    pad inner { functions: 10 }
}
