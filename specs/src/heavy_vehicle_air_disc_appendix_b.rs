//! The paper's brake with Appendix B as printed (docs/model.md section 6, `appendix-b` set).

use model_macros::brake_model;

brake_model! {
    /// The paper's brake with Appendix B as printed: `EI1 = 8.994e4`, `k_p6 = 1e9`, pistons 0.75 kg.
    ///
    /// For comparing with the paper's own numbers: with this `EI1` the bare disc is too stiff for
    /// Table 1 (docs/model.md section 6), so the paper's squeal frequencies cannot appear. This is exactly
    /// `model_core::brakes::appendix_b()`; a test holds the two equal.
    pub struct HeavyVehicleAirDiscAppendixB;

    params { mu = 0.35, n0 = 1.0e5, k_l = 1.215e10, t = 0.0214711, k_p6 = 1.0e9 }

    disc disc { length: 1.301, ei: 8.994e4, mass: 30.32, thickness: 0.045, foundation: 1.3653e9, functions: 20 }
    pad outer { side: +z, length: 0.250, ei: 1.179e3, mass: 7.873, offset: t, functions: 20 }
    pad inner { side: -z, length: 0.250, ei: 1.179e3, mass: 7.873, offset: t, functions: 20 }
    rigid piston_a { mass: 0.75 }
    rigid piston_b { mass: 0.75 }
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
