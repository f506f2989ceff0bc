//! Every input that ever failed a fuzz target's checks (the fuzzers' finds and extremes tried by
//! hand), kept in `regressions/<target>/`, through those checks again: each must now pass.

use printready_fuzz_checks::TARGETS;
use std::path::Path;

#[test]
fn every_input_that_once_failed_now_passes() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("regressions");
    let mut checked = 0;
    for (target, check) in TARGETS {
        let Ok(entries) = std::fs::read_dir(folder.join(target)) else { continue };
        for entry in entries {
            let path = entry.expect("a readable folder").path();
            eprintln!("{target}: {}", path.display());
            check(&std::fs::read(&path).expect("a readable input"));
            checked += 1;
        }
    }
    assert!(checked > 0, "no regression inputs found in {}", folder.display());
}
