//! Usage errors: values that parse but make no sense together or are out of range. They exit
//! with status 2, as clap's own usage errors do; errors of the input exit with 1.

/// A usage error's message.
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}

/// A usage error with this message.
pub fn usage(message: impl Into<String>) -> anyhow::Error {
    UsageError(message.into()).into()
}

/// The exit status for an error: 2 for a usage error or an out-of-range parameter anywhere
/// in its chain, 1 otherwise.
pub fn exit_status(error: &anyhow::Error) -> u8 {
    let misused = error.chain().any(|cause| {
        cause.is::<UsageError>()
            || matches!(
                cause.downcast_ref::<deformseg::Error>(),
                Some(deformseg::Error::InvalidParameter { .. })
            )
    });
    if misused { 2 } else { 1 }
}
