//! Arbitrary bytes → UTF-8 → `parse_plans`; on success every printed plan
//! must reparse to one plan that prints identically.
#![no_main]
use libfuzzer_sys::fuzz_target;
use pddl::parse::parse_plans;
use pddl::print::plan_to_string;
use pddl::FileId;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(plans) = parse_plans(text, FileId(0)) {
        for p in plans {
            let printed = plan_to_string(&p);
            let again = parse_plans(&printed, FileId(0))
                .unwrap_or_else(|e| panic!("printed plan does not reparse: {e}\n{printed}"));
            assert_eq!(
                again.len(),
                1,
                "a printed plan reads back as {} plans",
                again.len()
            );
            assert_eq!(
                plan_to_string(&again[0]),
                printed,
                "print is not idempotent"
            );
        }
    }
});
