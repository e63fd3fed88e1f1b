//! The error collector every stage adds to: all of a model's problems come out together, each
//! a `syn::Error` on its own token.

/// Compile errors collected across stages.
#[derive(Default)]
pub struct Errors(Option<syn::Error>);

impl Errors {
    /// Adds an error.
    pub fn push(&mut self, e: syn::Error) {
        match &mut self.0 {
            Some(all) => all.combine(e),
            None => self.0 = Some(e),
        }
    }

    /// `Err` with every error so far, if there is any.
    pub fn into_result(self) -> syn::Result<()> {
        match self.0 {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// `Err` with every error so far, or with `fallback` when none was added (a stage that
    /// failed without saying why still fails on a token rather than panicking).
    pub fn into_error(self, fallback: syn::Error) -> syn::Error {
        self.0.unwrap_or(fallback)
    }
}
