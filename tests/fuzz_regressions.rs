//! The fuzz targets without cargo-fuzz: every committed crash input replays through the
//! same body (`powerpack::stress::fuzz`), then each target gets a short run on random
//! and mutated bytes. Inputs live in `tests/fixtures/fuzz/<target>/`, one file each.

use powerpack::stress::fuzz::TARGETS;
use proptest::prelude::*;
use std::path::Path;

fn body(name: &str) -> fn(&[u8]) {
    TARGETS
        .iter()
        .find(|(n, _)| *n == name)
        .unwrap_or_else(|| panic!("no fuzz target {name}"))
        .1
}

#[test]
fn committed_crash_inputs_replay_cleanly() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/fuzz");
    let mut replayed = 0;
    for (name, run) in TARGETS {
        let dir = root.join(name);
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        let mut files: Vec<_> = entries.map(|e| e.unwrap().path()).collect();
        files.sort();
        for f in files {
            let data = std::fs::read(&f).unwrap();
            let r = std::panic::catch_unwind(|| run(&data));
            assert!(r.is_ok(), "{name}: {} fails again", f.display());
            replayed += 1;
        }
    }
    assert!(
        replayed > 0,
        "no committed inputs found under {}",
        root.display()
    );
}

/// Seeds close to what each parser accepts, so that mutations reach past the syntax.
fn seed(name: &str) -> &'static [u8] {
    match name {
        "shape_parse" => {
            br#"{"outer":[[0,0],[10,0],[10,10],[0,10]],"holes":[[[2,2],[2,3],[3,3]]]}"#
        }
        "points_parse" => b"0 0 0\n1 0 0.5\n0 1\n1 1 1e-3\n0.5 0.5 -2\n",
        "psd_parse" => b"0.5:20-30,0.4:30-80,0.1:80-150",
        _ => &[
            7, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
        ],
    }
}

fn mutate(base: &[u8], edits: &[(u16, u8, u8)]) -> Vec<u8> {
    let mut v = base.to_vec();
    for &(at, byte, op) in edits {
        let i = at as usize % (v.len() + 1);
        match op % 3 {
            0 if i < v.len() => v[i] = byte,
            1 => v.insert(i, byte),
            _ if i < v.len() => {
                v.remove(i);
            }
            _ => v.push(byte),
        }
    }
    v
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn random_bytes_never_fail_a_check(
        target in 0..TARGETS.len(),
        data in proptest::collection::vec(any::<u8>(), 0..256),
    ) {
        (TARGETS[target].1)(&data);
    }

    #[test]
    fn mutated_seeds_never_fail_a_check(
        target in 0..TARGETS.len(),
        edits in proptest::collection::vec((any::<u16>(), any::<u8>(), any::<u8>()), 0..12),
    ) {
        let (name, _) = TARGETS[target];
        body(name)(&mutate(seed(name), &edits));
    }
}
