//! The serialised form of a mode (feature `serde`): the one declaration of the keys a mode has
//! in every output (the CLI's JSON is this form whole, its CSV a selection of its scalar keys).
//!
//! Keys, in order: `index`, `s` (`{re, im}`), `frequency_hz`, `growth_rate`, `damping_ratio`,
//! `unstable`, `nodal_diameters`, `direction`, `wave` (`forward`, `backward`, `standing`),
//! `disc_share` (the last four `null` when the mode does not move the disc), `residual`,
//! `error_bound` (`null` when infinite), `class` (`unstable`, `stable`, `unresolved`). The shape
//! vector is not serialised. No `-0.0`: the record holds none ([`super::ComplexMode`]), and
//! `s` and `growth_rate` are written with a zero's sign dropped.

use super::{wave_name, ComplexMode, Modes};
use serde::ser::{Serialize, SerializeStruct, Serializer};

/// `x` with the sign of a zero dropped (`-0.0` to `0.0`; every other value unchanged).
fn unsigned(x: f64) -> f64 {
    x + 0.0
}

/// `s` as `{re, im}`.
struct ReIm(num_complex::Complex64);

impl Serialize for ReIm {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut st = serializer.serialize_struct("Complex", 2)?;
        st.serialize_field("re", &unsigned(self.0.re))?;
        st.serialize_field("im", &unsigned(self.0.im))?;
        st.end()
    }
}

impl Serialize for ComplexMode {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut st = serializer.serialize_struct("ComplexMode", 13)?;
        st.serialize_field("index", &self.index)?;
        st.serialize_field("s", &ReIm(self.s))?;
        st.serialize_field("frequency_hz", &unsigned(self.frequency_hz))?;
        st.serialize_field("growth_rate", &unsigned(self.growth_rate))?;
        st.serialize_field("damping_ratio", &unsigned(self.damping_ratio))?;
        st.serialize_field("unstable", &self.unstable)?;
        st.serialize_field("nodal_diameters", &self.nodal_diameters())?;
        st.serialize_field("direction", &self.direction().map(unsigned))?;
        st.serialize_field("wave", &self.direction().map(wave_name))?;
        st.serialize_field("disc_share", &self.wave.map(|w| w.share))?;
        st.serialize_field("residual", &self.residual)?;
        st.serialize_field("error_bound", &self.error_bound)?;
        st.serialize_field("class", &self.class)?;
        st.end()
    }
}

impl Serialize for Modes {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(&self.modes)
    }
}
