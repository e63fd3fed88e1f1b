//! The JSON keys the README documents as "null when ...", shared by the CLI tests that walk the
//! JSON: a pad mode has no disc wave, a model with differing linings no single `mu`, a norm ratio
//! without `K_LD` no value, a defective eigenvalue no finite error bound. Everywhere else a
//! `null` would be a documented number gone missing.

/// Keys whose value may be `null`.
pub const NULLABLE: [&str; 9] = [
    "mu",
    "error_bound",
    "nodal_diameters",
    "direction",
    "wave",
    "disc_share",
    "norm_ratio",
    "relative",
    "to_stabilize",
];
