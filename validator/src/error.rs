//! Errors that stop validation before a verdict: unsupported features and
//! malformed input the checker would normally have caught.

use thiserror::Error;

/// Why a plan could not be validated at all (as opposed to being invalid).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ValidateError {
    /// The domain or problem uses something this validator does not implement.
    #[error("unsupported feature: {feature}")]
    Unsupported { feature: String },
    /// The domain or problem is malformed in a way that prevents evaluation
    /// (for example a free variable in a condition).
    #[error("malformed input: {message}")]
    Input { message: String },
}

impl ValidateError {
    pub fn unsupported(feature: impl Into<String>) -> ValidateError {
        ValidateError::Unsupported {
            feature: feature.into(),
        }
    }

    pub fn input(message: impl Into<String>) -> ValidateError {
        ValidateError::Input {
            message: message.into(),
        }
    }
}
