//! The calibrated brake with the inner and outer pads offset circumferentially.

use model_macros::brake_model;

brake_model! {
    /// The calibrated brake with the outer pad moved 20 mm forward (`+x`, with the rotation) and
    /// the inner pad 20 mm backward.
    ///
    /// A brake engineer's countermeasure: offsetting the pads breaks the symmetry between the
    /// two faces' friction moments. The caliper, finger and piston contacts stay where they
    /// are (same global `x`), so they now sit off the pads' centres; each abutment stays at its
    /// pad's `+x` end (0.145 outer, 0.105 inner).
    pub struct OffsetPads: from "../examples/heavy_vehicle.toml";

    pad outer { centre: 20 mm }
    pad inner { centre: -20 mm }
    spring outer -- ground at 145 mm stiffness 4.0e8;
    spring inner -- ground at 105 mm stiffness 4.0e8;
}
