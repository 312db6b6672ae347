//! Snap actions: the choices a forward temporal search makes in a state.
//! Shared by the search (which applies them) and the heuristic (whose
//! helpful actions name them), so that neither imports the other for it.

use crate::task::ActionId;

/// A choice of snap action in a state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Snap {
    Instant(ActionId),
    Start(ActionId),
    End(ActionId),
    /// Let the next timeline event happen.
    Event,
}
