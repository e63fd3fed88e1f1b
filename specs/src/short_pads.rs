//! The calibrated brake with 0.20 m pads, abutments at the new pad end.

use model_macros::brake_model;

brake_model! {
    /// The calibrated brake with both pads shortened from 0.250 m to 0.200 m.
    ///
    /// A shorter pad changes which disc waves the lining couples (the pad length against the
    /// 6 and 8 nodal-diameter wavelengths). The abutment moves with the pad's end, to
    /// `x = +0.10` (docs/model.md section 6); the caliper and piston contacts, all within `|x| <= 0.0875`,
    /// stay on the pads.
    pub struct ShortPads;

    params { mu = 0.35, n0 = 1.0e5, k_l = 1.215e10, t = 0.0214711, k_p6 = 3.0e9 }

    disc disc { length: 1.301, ei: 6.5706e4, mass: 30.32, thickness: 0.045, foundation: 1.3653e9, functions: 20 }
    pad outer { side: +z, length: 0.200, ei: 1.179e3, mass: 7.873, offset: t, functions: 20 }
    pad inner { side: -z, length: 0.200, ei: 1.179e3, mass: 7.873, offset: t, functions: 20 }
    rigid piston_a { mass: 1.0 }
    rigid piston_b { mass: 1.0 }
    rigid housing { mass: 18.0, pitch: 0.36 }
    rigid finger { mass: 12.0, pitch: 0.36 }

    lining disc ~ outer { stiffness: k_l, friction: mu, preload: n0 }
    lining disc ~ inner { stiffness: k_l, friction: mu, preload: n0 }

    springs outer -- finger at [-0.0325, -0.0417, -0.0508, -0.0600, -0.0692, -0.0783, -0.0875]
        stiffness [4.09e9, 4.09e10, 4.09e11, 4.09e12, 4.09e11, 4.09e10, 4.09e9];
    springs outer -- finger at [0.0325, 0.0417, 0.0508, 0.0600, 0.0692, 0.0783, 0.0875]
        stiffness [4.09e9, 4.09e10, 4.09e11, 4.09e12, 4.09e11, 4.09e10, 4.09e9];
    springs inner -- piston_a at [-0.0825, -0.0733, -0.0642, -0.0550, -0.0458, -0.0367, -0.0275]
        stiffness [4.09e9, 4.09e10, 4.09e11, 4.09e12, 4.09e11, 4.09e10, 4.09e9];
    springs inner -- piston_b at [0.0825, 0.0733, 0.0642, 0.0550, 0.0458, 0.0367, 0.0275]
        stiffness [4.09e9, 4.09e10, 4.09e11, 4.09e12, 4.09e11, 4.09e10, 4.09e9];
    spring outer -- ground at 0.100 stiffness 4.0e8;
    spring inner -- ground at 0.100 stiffness 4.0e8;
    spring housing -- ground at [-0.15, 0.15] stiffness 5.0e8;
    spring housing -- finger at [-0.16, 0.16] stiffness 2.34e8;
    spring piston_a -- housing at -0.055 stiffness k_p6;
    spring piston_b -- housing at 0.055 stiffness k_p6;
}
