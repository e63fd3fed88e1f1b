//! The paper's brake with the calibrated parameter set (docs/model.md section 6): the default model.

use model_macros::brake_model;

brake_model! {
    /// Heavy-vehicle air disc brake of Flint & Hulten (2002), calibrated set (docs/model.md section 6).
    ///
    /// 66 degrees of freedom: a 20-function disc, two 20-function pads, two pistons, and the
    /// caliper's housing and finger halves, which translate and pitch. `EI1` is fitted to the
    /// paper's Table 1; `k_m` and `t` to Table 1 and eq. 15. This is exactly
    /// `model_core::brakes::calibrated()`; a test holds the two equal.
    pub struct HeavyVehicleAirDisc;

    params { mu = 0.35, n0 = 1.0e5, k_l = 1.215e10, t = 0.0214711, k_p6 = 3.0e9 }

    disc disc { length: 1.301, ei: 6.5706e4, mass: 30.32, thickness: 0.045, foundation: 1.3653e9, functions: 20 }
    pad outer { side: +z, length: 0.250, ei: 1.179e3, mass: 7.873, offset: t, functions: 20 }
    pad inner { side: -z, length: 0.250, ei: 1.179e3, mass: 7.873, offset: t, functions: 20 }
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
    spring outer -- ground at 0.125 stiffness 4.0e8;
    spring inner -- ground at 0.125 stiffness 4.0e8;
    spring housing -- ground at [-0.15, 0.15] stiffness 5.0e8;
    spring housing -- finger at [-0.16, 0.16] stiffness 2.34e8;
    spring piston_a -- housing at -0.055 stiffness k_p6;
    spring piston_b -- housing at 0.055 stiffness k_p6;
}
