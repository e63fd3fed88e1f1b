//! The simple disc instability model of the paper's section 2.1 (eq. 3).

use model_macros::brake_model;

brake_model! {
    /// The paper's simple beam model (section 2.1, eq. 3): the disc sliding between two
    /// linings held fixed (no pads), over the pad length `l = 0.25` m.
    ///
    /// `EI w'''' + mu k_l h w' + 2 mu N0 w' + 2 k_l w + m w_tt = 0` under the linings: one
    /// ground lining per disc face gives the `2 k_l`, `mu k_l h` and `2 mu N0` of eq. 3. As in
    /// the paper, the disc's mounting is neglected (no foundation). The calibrated disc, 20
    /// functions: the smallest model that shows the lining-deformation flutter.
    pub struct SimpleBeam;

    params { mu = 0.35, n0 = 1.0e5, k_l = 1.215e10 }

    disc disc { length: 1.301, ei: 6.5706e4, mass: 30.32, thickness: 0.045, functions: 20 }

    lining disc ~ ground { span: [-0.125, 0.125], stiffness: k_l, friction: mu, preload: n0 }
    lining disc ~ ground { span: [-0.125, 0.125], stiffness: k_l, friction: mu, preload: n0 }
}
