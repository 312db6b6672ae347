//! Campaign runner: plan a list of problems under limits, validate every plan, tabulate (being written).
