//! The JSON printer: one object per plan, the report's own serde form plus
//! the plan's name.

use crate::report::PlanReport;
use serde::Serialize;

#[derive(Serialize)]
struct Named<'r> {
    plan: &'r str,
    #[serde(flatten)]
    report: &'r PlanReport,
}

/// One plan as a JSON value.
pub fn to_value(r: &PlanReport, name: &str) -> serde_json::Value {
    serde_json::to_value(Named {
        plan: name,
        report: r,
    })
    .unwrap_or(serde_json::Value::Null)
}
