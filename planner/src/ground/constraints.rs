//! PDDL3 hard trajectory constraints (`:constraints` of the domain and the
//! problem), ground into [`Constraint`]s: quantifiers expanded, conjunctions
//! split, conditions ground like action conditions.

use super::instantiate::Inst;
use super::lifted::Lifted;
use super::GroundError;
use crate::task::Constraint;

/// Grounds the lifted constraints. Normalisation still refuses
/// `:constraints` by name, so the lifted task carries none yet and the list
/// is empty.
pub fn ground(_l: &Lifted, _inst: &mut Inst<'_>) -> Result<Vec<Constraint>, GroundError> {
    Ok(Vec::new())
}
