//! The calibrated brake with each pad's abutment at its other end (`x = -0.125`).

use model_macros::brake_model;

brake_model! {
    /// The calibrated brake with both abutments moved to the pads' `-x` ends (`x = -0.125`).
    ///
    /// The paper puts the abutment at `x = +0.125`, the end the friction drags the pad towards
    /// (the disc moves in `+x`): the pad is pushed onto it. Here the pad is pulled from an
    /// abutment at its leading end instead, as in a brake mounted the other way round (or the
    /// same brake reversing).
    pub struct AbutmentOtherEnd: from "../examples/heavy_vehicle.toml";

    spring outer -- ground at -0.125 stiffness 4.0e8;
    spring inner -- ground at -0.125 stiffness 4.0e8;
}
