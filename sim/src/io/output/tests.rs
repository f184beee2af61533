//! Tests of the output safety rules.

use std::fs;
use std::io::Write;
use std::os::unix::fs::PermissionsExt;

use super::*;

#[test]
fn write_atomic_creates_parents_and_replaces_whole_files() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a/b/out.txt");
    write_atomic(&path, b"first").unwrap();
    write_atomic(&path, b"second").unwrap();
    assert_eq!(fs::read_to_string(&path).unwrap(), "second");
    let leftovers: Vec<_> = fs::read_dir(path.parent().unwrap()).unwrap().collect();
    assert_eq!(leftovers.len(), 1, "temporary files were left behind");
}

#[test]
fn an_uncommitted_file_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("x.csv");
    {
        let mut f = AtomicFile::create(&path).unwrap();
        f.write_all(b"partial").unwrap();
    }
    assert!(!path.exists());
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    // Renaming onto a directory fails, and the temporary file is cleaned up.
    let target = dir.path().join("sub");
    fs::create_dir(&target).unwrap();
    assert!(write_atomic(&target, b"x").is_err());
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn a_dead_process_temporary_file_is_removed_by_the_next_write() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.csv");
    // No process has pid 4194305 (above Linux's largest pid).
    let stale = dir.path().join(".run.csv.kanesim-4194305-0.tmp");
    let other = dir.path().join(".other.csv.kanesim-4194305-0.tmp");
    let mine = dir
        .path()
        .join(format!(".run.csv.kanesim-{}-999.tmp", std::process::id()));
    for p in [&stale, &other, &mine] {
        fs::write(p, b"left by a killed run").unwrap();
    }
    write_atomic(&path, b"new").unwrap();
    assert!(!stale.exists(), "a dead process's temporary file stays");
    assert!(other.exists(), "another file's temporary file was touched");
    assert!(mine.exists(), "a live process's temporary file was removed");
}

#[test]
fn the_output_is_refused_when_it_is_an_input_even_through_a_link() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("model.mdl");
    fs::write(&input, b"model m\n").unwrap();
    let link = dir.path().join("link.mdl");
    std::os::unix::fs::symlink(&input, &link).unwrap();
    let hard = dir.path().join("hard.mdl");
    fs::hard_link(&input, &hard).unwrap();
    for out in [&input, &link, &hard] {
        let e = Output::check("--out", Some(out), &[&input])
            .unwrap_err()
            .to_string();
        assert!(e.contains("--out") && e.contains("is the input"), "{e}");
    }
    let ok = Output::check("--out", Some(&dir.path().join("x.csv")), &[&input]).unwrap();
    assert!(!ok.is_stdout());
    assert_eq!(fs::read(&input).unwrap(), b"model m\n");
}

#[test]
fn read_only_files_directories_and_non_directories_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let ro = dir.path().join("ro.csv");
    fs::write(&ro, b"keep").unwrap();
    fs::set_permissions(&ro, fs::Permissions::from_mode(0o444)).unwrap();
    let e = Output::check("--out", Some(&ro), &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("read-only"), "{e}");
    let e = Output::check("--out", Some(dir.path()), &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("is a directory"), "{e}");
    let e = Output::check("--out", Some(&ro.join("x.csv")), &[])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("ro.csv/x.csv") && e.contains("Not a directory"),
        "{e}"
    );
    assert_eq!(fs::read(&ro).unwrap(), b"keep");
}

#[test]
fn a_symlink_is_written_through_and_stays_a_link() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("target.csv");
    fs::write(&target, b"old").unwrap();
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    Output::check("--out", Some(&link), &[])
        .unwrap()
        .write_all(b"new")
        .unwrap();
    assert!(
        fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(fs::read(&target).unwrap(), b"new");
}

#[test]
fn a_failed_run_keeps_the_old_file_and_puts_its_part_beside_it() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("good.csv");
    fs::write(&path, b"the good result").unwrap();
    let out = Output::check("--out", Some(&path), &[]).unwrap();
    let mut sink = out.open().unwrap();
    sink.write_all(b"t,x\n0,1\n").unwrap();
    let partial = sink.keep_partial().unwrap().unwrap();
    assert_eq!(partial, dir.path().join("good.partial.csv"));
    assert_eq!(fs::read(&path).unwrap(), b"the good result");
    assert_eq!(fs::read(&partial).unwrap(), b"t,x\n0,1\n");
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 2);
    assert_eq!(
        partial_path(Path::new("a/out")),
        PathBuf::from("a/out.partial")
    );
}

#[test]
fn devices_are_written_directly_and_their_errors_named() {
    let out = Output::check("--out", Some(Path::new("/dev/null")), &[]).unwrap();
    out.write_all(b"discarded").unwrap();
    assert!(Path::new("/dev/null").exists());
    let full = Output::check("--out", Some(Path::new("/dev/full")), &[]).unwrap();
    let e = full.write_all(&[b'x'; 100_000]).unwrap_err().to_string();
    assert!(e.contains("cannot write /dev/full"), "{e}");
    assert!(
        Output::check("--out", Some(Path::new("-")), &[])
            .unwrap()
            .is_stdout()
    );
    assert!(Output::check("--out", None, &[]).unwrap().is_stdout());
}

#[test]
fn a_refused_destination_names_the_option_the_path_and_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let e = Output::check("--table", Some(dir.path()), &[]).unwrap_err();
    match e {
        crate::io::OutputError::Refused {
            option,
            path,
            reason: crate::io::Refusal::IsDirectory,
        } => {
            assert_eq!(option, "--table");
            assert_eq!(path, dir.path());
        }
        other => panic!("not a refused directory: {other:?}"),
    }
}
