//! A single-pad rig: the disc, one pad and its lining, the pad held by a rigid fixture.

use model_macros::brake_model;

brake_model! {
    /// A single-pad test rig: the calibrated disc against one outboard pad (42 dofs).
    ///
    /// The pad's backplate bears on a fixture through the paper's pad-caliper contact profile
    /// (both seven-spring zones, now to ground), with the abutment at its `+x` end. A bench
    /// experiment separates one face's friction coupling from the two-pad caliper's.
    pub struct SinglePadRig;

    params { mu = 0.35, n0 = 1.0e5, k_l = 1.215e10, t = 0.0214711 }

    disc disc { length: 1.301, ei: 6.5706e4, mass: 30.32, thickness: 0.045, foundation: 1.3653e9, functions: 20 }
    pad outer { side: +z, length: 0.250, ei: 1.179e3, mass: 7.873, offset: t, functions: 20 }

    lining disc ~ outer { stiffness: k_l, friction: mu, preload: n0 }

    springs outer -- ground at [-0.0325, -0.0417, -0.0508, -0.0600, -0.0692, -0.0783, -0.0875]
        stiffness [4.09e9, 4.09e10, 4.09e11, 4.09e12, 4.09e11, 4.09e10, 4.09e9];
    springs outer -- ground at [0.0325, 0.0417, 0.0508, 0.0600, 0.0692, 0.0783, 0.0875]
        stiffness [4.09e9, 4.09e10, 4.09e11, 4.09e12, 4.09e11, 4.09e10, 4.09e9];
    spring outer -- ground at 0.125 stiffness 4.0e8;
}
