//! What can be wrong with a brake given as matrices, its manifest or its Matrix Market files:
//! one error type, each message one line naming the file (and the line, entry or part).

/// What is wrong with a matrix model or its files. `file` is the path as given (or, for
/// matrices built in memory, which matrix it is).
#[derive(Debug, thiserror::Error)]
pub enum MatrixModelError {
    /// A file could not be opened or read.
    #[error("{file}: cannot read: {message}")]
    Read {
        /// The file.
        file: String,
        /// The operating system's reason.
        message: String,
    },
    /// A path that is not a regular file (a folder, a device such as /dev/zero, a pipe).
    #[error("{file}: not a regular file")]
    NotRegular {
        /// The file.
        file: String,
    },
    /// A file above the size limit.
    #[error("{file}: {size} bytes, more than the limit of {limit} bytes")]
    TooLarge {
        /// The file.
        file: String,
        /// Its size.
        size: u64,
        /// The limit.
        limit: u64,
    },
    /// The manifest is not valid TOML or has a wrong, missing or unknown field.
    #[error("{file}: {message}")]
    Manifest {
        /// The manifest.
        file: String,
        /// The TOML reader's message (names the key, line and column).
        message: String,
    },
    /// A coefficient named twice in the manifest.
    #[error("{file}: coefficient `{name}` is given by more than one part")]
    DuplicateCoefficient {
        /// The manifest.
        file: String,
        /// The name.
        name: String,
    },
    /// A coefficient name that studies could not take (empty, or with `:`, `,` or spaces).
    #[error("{file}: coefficient name `{name}` {reason}")]
    BadCoefficientName {
        /// The manifest.
        file: String,
        /// The name.
        name: String,
        /// Why.
        reason: &'static str,
    },
    /// A coefficient value that is NaN or infinite.
    #[error("{file}: coefficient `{name}` has value {value}, which is not finite")]
    NonFiniteValue {
        /// The manifest.
        file: String,
        /// The coefficient.
        name: String,
        /// The value.
        value: f64,
    },
    /// A coefficient value its rule refuses (`mu` below 0).
    #[error("{file}: coefficient `{name}`: {why}")]
    BadValue {
        /// The manifest.
        file: String,
        /// The coefficient.
        name: String,
        /// The rule's reason.
        why: String,
    },
    /// More parts than [`super::MAX_PARTS`].
    #[error("{file}: {count} parts, more than the limit of {limit}")]
    TooManyParts {
        /// The manifest.
        file: String,
        /// Parts given.
        count: usize,
        /// The limit.
        limit: usize,
    },
    /// A part with neither a stiffness nor a damping matrix.
    #[error("{file}: part `{name}` gives neither `stiffness` nor `damping`")]
    EmptyPart {
        /// The manifest.
        file: String,
        /// Its coefficient.
        name: String,
    },
    /// The file breaks the Matrix Market format (one line, 1-based `line` when known).
    #[error("{file}{}: not a valid Matrix Market file: {message}", line.map(|l| format!(", line {l}")).unwrap_or_default())]
    MatrixMarket {
        /// The file.
        file: String,
        /// 1-based line, when known.
        line: Option<usize>,
        /// What is wrong, on one line.
        message: String,
    },
    /// A size line or an index that is not a number or is too large to hold.
    #[error("{file}, line {line}: {message}")]
    BadLine {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A matrix with more rows or columns than the model takes.
    #[error("{file}: {rows} x {cols} is larger than the limit of {limit} dofs")]
    TooManyDofs {
        /// The file.
        file: String,
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
        /// The limit.
        limit: usize,
    },
    /// A matrix with no rows or no columns.
    #[error("{file}: the matrix is empty ({rows} x {cols})")]
    Empty {
        /// The file.
        file: String,
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
    },
    /// A matrix that is not square.
    #[error("{file}: the matrix is {rows} x {cols}, not square")]
    NotSquare {
        /// The file.
        file: String,
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
    },
    /// A matrix whose size differs from the mass matrix's.
    #[error(
        "{file}: the matrix is {size} x {size}, but the mass matrix {} is {expected} x {expected}",
        beside(mass_file, file)
    )]
    SizeMismatch {
        /// The file.
        file: String,
        /// Its size.
        size: usize,
        /// The mass matrix's file.
        mass_file: String,
        /// The mass matrix's size.
        expected: usize,
    },
    /// A NaN or infinite entry (`line` when it was read from a file line as such).
    #[error("{file}{}: entry ({row}, {col}) is {value}, which is not finite", line.map(|l| format!(", line {l}")).unwrap_or_default())]
    NonFinite {
        /// The file.
        file: String,
        /// 1-based line, when known.
        line: Option<usize>,
        /// 1-based row.
        row: usize,
        /// 1-based column.
        col: usize,
        /// The value.
        value: f64,
    },
    /// A mass matrix that is not symmetric.
    #[error("{file}: the mass matrix is not symmetric: entry ({row}, {col}) is {a} but ({col}, {row}) is {b}")]
    MassNotSymmetric {
        /// The file.
        file: String,
        /// 1-based row.
        row: usize,
        /// 1-based column.
        col: usize,
        /// `M_row,col`.
        a: f64,
        /// `M_col,row`.
        b: f64,
    },
    /// A mass matrix that is not positive definite.
    #[error("{file}: the mass matrix is not positive definite ({detail})")]
    MassNotPositive {
        /// The file.
        file: String,
        /// Which entry or why.
        detail: String,
    },
    /// A part's factor that cannot be read, or that names a coefficient the manifest does not
    /// declare (the message names the token).
    #[error("{file}: part `{part}`: factor `{factor}`: {message}")]
    BadFactor {
        /// The manifest.
        file: String,
        /// The part (its `name`, its coefficient or its 1-based number).
        part: String,
        /// The factor as written.
        factor: String,
        /// What is wrong, naming the token.
        message: String,
    },
    /// A part that mixes the two ways of giving its coefficient, or a value without a name.
    #[error("{file}: part `{part}`: {message}")]
    BadPart {
        /// The manifest.
        file: String,
        /// The part.
        part: String,
        /// What is wrong.
        message: String,
    },
    /// A declared coefficient that no part's factor uses.
    #[error("{file}: coefficient `{name}` is used by no part's factor")]
    UnusedCoefficient {
        /// The manifest.
        file: String,
        /// The coefficient.
        name: String,
    },
}

/// `other` as a message names it after `file`: its file name alone when both are in one folder
/// (the folder is already on the line), else as it is.
pub(super) fn beside<'a>(other: &'a str, file: &str) -> &'a str {
    match (other.rsplit_once('/'), file.rsplit_once('/')) {
        (Some((d1, name)), Some((d2, _))) if d1 == d2 => name,
        _ => other,
    }
}
