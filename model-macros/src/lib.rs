//! The brake_model! proc-macro.
