//! Replays every kept input of the fuzz campaign (the minimised corpus and every finding,
//! see `FUZZING.md`) through the targets' bodies: a regression test on the stable
//! toolchain.

use std::path::Path;

#[test]
fn the_corpus_and_the_findings_replay_cleanly() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for kanesim_fuzz::Target { name, run } in kanesim_fuzz::TARGETS {
        let mut count = 0;
        for folder in ["corpus", "regressions"] {
            let dir = root.join(folder).join(name);
            let mut files: Vec<_> = std::fs::read_dir(&dir)
                .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
                .map(|e| e.unwrap().path())
                .filter(|p| p.is_file() && p.file_name().is_some_and(|n| n != ".gitkeep"))
                .collect();
            files.sort();
            for file in files {
                let data = std::fs::read(&file).unwrap();
                let result = std::panic::catch_unwind(|| run(&data));
                assert!(result.is_ok(), "{name}: {} fails", file.display());
                count += 1;
            }
        }
        assert!(count > 0, "{name}: nothing to replay");
    }
}
