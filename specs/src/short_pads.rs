//! The calibrated brake with 0.20 m pads, abutments at the new pad end.

use model_macros::brake_model;

brake_model! {
    /// The calibrated brake with both pads shortened from 0.250 m to 0.200 m.
    ///
    /// A shorter pad changes which disc waves the lining couples (the pad length against the
    /// 6 and 8 nodal-diameter wavelengths). The abutment moves with the pad's end, to
    /// `x = +0.10` (docs/model.md section 6); the caliper and piston contacts, all within `|x| <= 0.0875`,
    /// stay on the pads.
    pub struct ShortPads: from "../examples/heavy_vehicle.toml";

    pad outer { length: 200 mm }
    pad inner { length: 200 mm }
    spring outer -- ground at 100 mm stiffness 4.0e8;
    spring inner -- ground at 100 mm stiffness 4.0e8;
}
