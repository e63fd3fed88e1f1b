// A parameter used as a lining stiffness and as a spring stiffness.
use model_macros::brake_model;

brake_model! {
    /// A small rig.
    pub struct Rig;

    params { mu = 0.35, k = 4.0e9 }

    disc disc { length: 1.301 m, ei: 6.5706e4 N m^2, mass: 30.32 kg/m, thickness: 45 mm, functions: 4 }
    pad outer { side: +z, length: 250 mm, ei: 1.179e3 N m^2, mass: 7.873 kg/m, offset: 20 mm, functions: 4 }
    rigid finger { mass: 12 kg }

    lining disc ~ outer { stiffness: k, friction: mu, preload: 100 kN/m }
    spring outer -- finger at [-50 mm, 50 mm] stiffness k;
    spring finger -- ground at 0.0 m stiffness 5.0e8 N/m;
}

fn main() {}
