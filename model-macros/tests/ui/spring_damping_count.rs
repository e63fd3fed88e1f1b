// Three dashpots for two springs: an error naming both counts.
use model_macros::brake_model;

brake_model! {
    /// A small rig.
    pub struct Rig;

    params { mu = 0.35 }

    disc disc { length: 1.301, ei: 6.5706e4, mass: 30.32, thickness: 0.045, functions: 4 }
    pad outer { side: +z, length: 0.25, ei: 1.179e3, mass: 7.873, offset: 0.02, functions: 4 }
    rigid finger { mass: 12.0 }

    lining disc ~ outer { stiffness: 1.215e10, friction: mu, preload: 1.0e5 }
    spring outer -- finger at [-0.05, 0.05] stiffness 4.0e9 damping [1.0, 2.0, 3.0];
    spring finger -- ground at 0.0 stiffness 5.0e8;
}

fn main() {}
