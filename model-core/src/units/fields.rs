//! The dimension table: which [`FieldKind`] (hence which dimension) each field of each
//! [`Section`] of a spec holds.

use super::dimension::Dimension;

/// The kind of quantity a spec field holds, which fixes its dimension.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FieldKind {
    /// Lengths and positions (`length`, `centre`, `at`, `span`), m.
    Length,
    /// Bending stiffness `EI`, N m^2.
    BendingStiffness,
    /// Mass per length of a disc or pad, kg/m.
    MassPerLength,
    /// Mass of a rigid body, kg.
    Mass,
    /// Pitch moment of inertia, kg m^2.
    PitchInertia,
    /// Disc thickness, m.
    Thickness,
    /// Pad offset from neutral axis to friction surface, m.
    Offset,
    /// Disc foundation stiffness per length, N/m^2.
    Foundation,
    /// Lining stiffness per length, N/m^2.
    LiningStiffness,
    /// Lining preload per length, N/m.
    Preload,
    /// Friction coefficient, dimensionless.
    Friction,
    /// Point spring stiffness, N/m.
    SpringStiffness,
    /// Rayleigh mass-proportional damping `alpha`, 1/s.
    DampingAlpha,
    /// Rayleigh stiffness-proportional damping `beta`, s.
    DampingBeta,
    /// Modal viscous damping ratio `zeta`, dimensionless.
    DampingRatio,
    /// Structural loss factor `eta`, dimensionless.
    LossFactor,
    /// Spring dashpot, N s/m.
    Dashpot,
    /// Lining dashpot per length, N s/m^2.
    LiningDashpot,
}

impl FieldKind {
    /// The dimension a value of this kind has.
    pub fn dimension(self) -> Dimension {
        use FieldKind::*;
        match self {
            Length | Thickness | Offset => Dimension::LENGTH,
            BendingStiffness => Dimension::new(1, 3, -2),
            MassPerLength => Dimension::new(1, -1, 0),
            Mass => Dimension::MASS,
            PitchInertia => Dimension::new(1, 2, 0),
            Foundation | LiningStiffness => Dimension::PRESSURE,
            Preload | SpringStiffness => Dimension::new(1, 0, -2),
            Friction | DampingRatio | LossFactor => Dimension::NONE,
            DampingAlpha => Dimension::FREQUENCY,
            DampingBeta => Dimension::TIME,
            Dashpot => Dimension::new(1, 0, -1),
            LiningDashpot => Dimension::new(1, -1, -1),
        }
    }

    /// What the field holds, with an article: `a length`, `a spring stiffness`.
    pub fn quantity(self) -> &'static str {
        use FieldKind::*;
        match self {
            Length => "a length",
            BendingStiffness => "a bending stiffness",
            MassPerLength => "a mass per length",
            Mass => "a mass",
            PitchInertia => "a moment of inertia",
            Thickness => "a thickness",
            Offset => "an offset",
            Foundation => "a foundation stiffness per length",
            LiningStiffness => "a lining stiffness per length",
            Preload => "a preload per length",
            Friction => "a friction coefficient",
            SpringStiffness => "a spring stiffness",
            DampingAlpha => "a mass-proportional damping rate",
            DampingBeta => "a stiffness-proportional damping time",
            DampingRatio => "a damping ratio",
            LossFactor => "a loss factor",
            Dashpot => "a dashpot",
            LiningDashpot => "a lining dashpot per length",
        }
    }

    /// `a length (m)`: the quantity and its SI unit, as messages name it.
    pub fn describe(self) -> String {
        format!("{} ({})", self.quantity(), self.dimension())
    }

    /// `Ok` when `got` is this kind's dimension, else `expects a length (m), got N/m`.
    pub fn check(self, got: Dimension) -> Result<(), String> {
        if got == self.dimension() {
            Ok(())
        } else {
            Err(format!("expects {}, got {got}", self.describe()))
        }
    }
}

/// A table of a spec document whose fields [`field_kind`] knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Section {
    /// The top level of a spec.
    Top,
    /// A `[[params]]` entry.
    Param,
    /// A body of kind `disc`.
    Disc,
    /// A body of kind `pad`.
    Pad,
    /// A body of kind `rigid`.
    Rigid,
    /// The `pitch` table of a rigid body.
    Pitch,
    /// A `[[linings]]` entry.
    Lining,
    /// A `[[springs]]` entry.
    Spring,
    /// The top-level `[damping]` table.
    Damping,
}

impl Section {
    /// The section of a body of the given `kind` (`disc`, `pad`, `rigid`).
    pub fn of_body(kind: &str) -> Option<Section> {
        match kind {
            "disc" => Some(Section::Disc),
            "pad" => Some(Section::Pad),
            "rigid" => Some(Section::Rigid),
            _ => None,
        }
    }
}

/// The dimension table: every field of every section, with its kind when it holds a quantity.
pub fn fields(section: Section) -> &'static [(&'static str, Option<FieldKind>)] {
    use FieldKind::*;
    match section {
        Section::Top => &[
            ("name", None),
            ("doc", None),
            ("params", None),
            ("bodies", None),
            ("linings", None),
            ("springs", None),
            ("damping", None),
        ],
        // A parameter's dimension comes from its own unit or from where it is used.
        Section::Param => &[("name", None), ("value", None)],
        Section::Disc => &[
            ("name", None),
            ("kind", None),
            ("length", Some(Length)),
            ("ei", Some(BendingStiffness)),
            ("mass", Some(MassPerLength)),
            ("thickness", Some(Thickness)),
            ("foundation", Some(Foundation)),
            ("functions", None),
            ("damping_ratio", Some(DampingRatio)),
            ("loss_factor", Some(LossFactor)),
        ],
        Section::Pad => &[
            ("name", None),
            ("kind", None),
            ("side", None),
            ("length", Some(Length)),
            ("centre", Some(Length)),
            ("ei", Some(BendingStiffness)),
            ("mass", Some(MassPerLength)),
            ("offset", Some(Offset)),
            ("functions", None),
            ("damping_ratio", Some(DampingRatio)),
            ("loss_factor", Some(LossFactor)),
        ],
        Section::Rigid => &[
            ("name", None),
            ("kind", None),
            ("mass", Some(Mass)),
            ("pitch", None),
            ("centre", Some(Length)),
        ],
        Section::Pitch => &[("length", Some(Length)), ("inertia", Some(PitchInertia))],
        Section::Lining => &[
            ("disc", None),
            ("pad", None),
            ("stiffness", Some(LiningStiffness)),
            ("friction", Some(Friction)),
            ("preload", Some(Preload)),
            ("span", Some(Length)),
            ("form", None),
            ("rotation", None),
            ("lining_deformation", None),
            ("follower_force", None),
            ("damping", Some(LiningDashpot)),
        ],
        Section::Spring => &[
            ("a", None),
            ("b", None),
            ("at", Some(Length)),
            ("at_b", Some(Length)),
            ("stiffness", Some(SpringStiffness)),
            ("damping", Some(Dashpot)),
        ],
        Section::Damping => &[("alpha", Some(DampingAlpha)), ("beta", Some(DampingBeta))],
    }
}

/// The kind of quantity `field` holds in `section`; `None` for non-quantity or unknown fields.
pub fn field_kind(section: Section, field: &str) -> Option<FieldKind> {
    fields(section)
        .iter()
        .find(|(f, _)| *f == field)
        .and_then(|(_, k)| *k)
}
