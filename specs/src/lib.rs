//! Declared brake variants.
