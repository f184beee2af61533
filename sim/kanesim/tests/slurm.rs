//! The Slurm side of the sharded isolation table (`sim/slurm/`): brings up a throwaway
//! single-node cluster with `local_cluster.sh` and runs `isolation_table.sh` end to end
//! on it — a job array of N shards, the `afterok` merge job, `--wait`, and a failing
//! shard turning into a non-zero exit that shows that shard's log.
//!
//! Needs root and Debian's `slurm-wlm` (`.ci/run` installs it). Under `CI=true` a missing
//! `sbatch`/`slurmctld` fails the test; elsewhere it is ignored (the build script probes
//! for Slurm, see `kanesim-test-tools`).
//!
//! The plumbing is checked first with a fake kanesim written by the test (`table` writes
//! `{"shard": "K/N"}`, `merge` concatenates the parts, a shard can be told to fail); then
//! the real binary computes a small table in three shards on the cluster, and the merged
//! table must be byte-identical to an unsharded `kanesim isolation table`.

use std::fs;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// The fake kanesim: `isolation table --shard K/N --out PART [--note "two words"]
/// [--fail-shard K]` and `isolation merge PART... --out TABLE`.
const FAKE_KANESIM: &str = r#"#!/bin/sh
set -eu
[ "$1" = isolation ] || { echo "fake kanesim: not an isolation command: $*" >&2; exit 64; }
sub=$2
shift 2
case $sub in
table)
    [ "$1" = --shard ] && [ "$3" = --out ] || { echo "fake kanesim: bad table args: $*" >&2; exit 64; }
    shard=$2
    out=$4
    shift 4
    while [ $# -gt 0 ]; do
        case $1 in
        --fail-shard)
            if [ "${shard%/*}" = "$2" ]; then
                echo "fake kanesim: shard $shard fails as asked" >&2
                exit 1
            fi
            shift 2 ;;
        --note)
            [ "$2" = "two words" ] || { echo "fake kanesim: note arrived as '$2'" >&2; exit 64; }
            shift 2 ;;
        *) echo "fake kanesim: unexpected argument '$1'" >&2; exit 64 ;;
        esac
    done
    printf '{"shard": "%s"}\n' "$shard" >"$out" ;;
merge)
    : >"$0.merged"
    while [ "$1" != --out ]; do
        cat "$1" >>"$0.merged"
        shift
    done
    mv "$0.merged" "$2" ;;
*) echo "fake kanesim: unknown subcommand $sub" >&2; exit 64 ;;
esac
"#;

/// How long one `isolation_table.sh --wait` may take on the local cluster (it takes ~5 s).
const DRIVER_TIMEOUT: Duration = Duration::from_secs(40);

fn slurm_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../slurm")
}

/// PATH with the sbin folders, where Debian puts slurmctld, slurmd and munged.
fn search_path() -> String {
    let mut path = std::env::var("PATH").unwrap_or_default();
    for sbin in ["/usr/local/sbin", "/usr/sbin", "/sbin"] {
        if !path.split(':').any(|p| p == sbin) {
            path = format!("{path}:{sbin}");
        }
    }
    path
}

/// A command for one of the scripts, with this test's cluster as the only Slurm it sees.
fn script(name: &str, slurm_conf: Option<&Path>) -> Command {
    let mut cmd = Command::new("bash");
    cmd.arg(slurm_dir().join(name)).env("PATH", search_path());
    // A test run inside a Slurm job must not hand that job's settings on.
    for (key, _) in std::env::vars_os() {
        let key = key.to_string_lossy().into_owned();
        if key.starts_with("SLURM_") || key.starts_with("SBATCH_") {
            cmd.env_remove(key);
        }
    }
    if let Some(conf) = slurm_conf {
        cmd.env("SLURM_CONF", conf);
    }
    cmd.stdin(Stdio::null());
    cmd
}

struct Finished {
    status: ExitStatus,
    stdout: String,
    stderr: String,
}

/// Runs `cmd` with its output in files under `dir`, killing it after `timeout`.
fn run(mut cmd: Command, dir: &Path, tag: &str, timeout: Duration) -> Finished {
    let out_path = dir.join(format!("{tag}.stdout"));
    let err_path = dir.join(format!("{tag}.stderr"));
    cmd.stdout(fs::File::create(&out_path).unwrap())
        .stderr(fs::File::create(&err_path).unwrap());
    let mut child = cmd.spawn().expect("bash runs");
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > timeout {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "{tag} still running after {timeout:?}; stderr so far:\n{}",
                fs::read_to_string(&err_path).unwrap_or_default()
            );
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    Finished {
        status,
        stdout: fs::read_to_string(&out_path).unwrap(),
        stderr: fs::read_to_string(&err_path).unwrap(),
    }
}

/// A running local cluster; stopped on drop, before its temp dir goes.
struct Cluster {
    root: PathBuf,
    conf: PathBuf,
    // Dropped after `drop` has stopped the daemons.
    tmp: tempfile::TempDir,
}

impl Cluster {
    fn start() -> Cluster {
        let tmp = tempfile::tempdir().unwrap();
        let root = tmp.path().join("cluster");
        let conf = root.join("etc/slurm.conf");
        // The guard exists before the start, so a half-started cluster is stopped too.
        let cluster = Cluster { root, conf, tmp };
        let mut cmd = script("local_cluster.sh", None);
        cmd.arg("start").arg(&cluster.root);
        let t0 = Instant::now();
        let done = run(cmd, cluster.tmp.path(), "start", Duration::from_secs(90));
        assert!(
            done.status.success(),
            "local_cluster.sh start failed ({}):\n{}{}",
            done.status,
            done.stdout,
            done.stderr
        );
        eprintln!("slurm test: local cluster up in {:.1?}", t0.elapsed());
        cluster
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let stopped = script("local_cluster.sh", None)
            .arg("stop")
            .arg(&self.root)
            .stdout(Stdio::null())
            .status();
        if !matches!(stopped, Ok(s) if s.success()) {
            eprintln!("slurm test: local_cluster.sh stop failed: {stopped:?}");
        }
    }
}

fn write_fake(dir: &Path) -> PathBuf {
    let fake = dir.join("fake-kanesim");
    fs::write(&fake, FAKE_KANESIM).unwrap();
    fs::set_permissions(&fake, fs::Permissions::from_mode(0o755)).unwrap();
    fake
}

/// `isolation_table.sh --shards N --out OUT --kanesim KANESIM --wait -- EXTRA...`, with
/// the fake kanesim unless `kanesim` names one.
fn isolation_table(
    cluster: &Cluster,
    tag: &str,
    shards: u32,
    kanesim: Option<&Path>,
    extra: &[&str],
) -> Finished {
    let dir = cluster.tmp.path().join(tag);
    fs::create_dir_all(&dir).unwrap();
    let fake = kanesim.map_or_else(|| write_fake(&dir), Path::to_path_buf);
    let mut cmd = script("isolation_table.sh", Some(&cluster.conf));
    cmd.arg("--shards")
        .arg(shards.to_string())
        .arg("--out")
        .arg(dir.join("table.json"))
        .arg("--kanesim")
        .arg(&fake)
        .arg("--workdir")
        .arg(dir.join("work"))
        .arg("--wait")
        .arg("--")
        .args(extra);
    let t0 = Instant::now();
    let done = run(cmd, &dir, "driver", DRIVER_TIMEOUT);
    eprintln!(
        "slurm test: {tag}: {shards} shards, {} in {:.1?}",
        done.status,
        t0.elapsed()
    );
    done
}

/// Fails the test, saying why, when the cluster cannot run here. The test is ignored
/// when the build script found no Slurm (outside CI), so this fails only under CI or when
/// Slurm went missing since the build.
fn require_slurm() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    if let Some(why) = kanesim_test_tools::missing(kanesim_test_tools::Tool::Slurm, &root) {
        panic!("the Slurm test cannot run: {why}");
    }
}

#[test]
#[cfg_attr(
    kanesim_missing_slurm,
    ignore = "needs a local Slurm cluster: root and Debian's slurm-wlm"
)]
fn isolation_table_runs_as_job_array_then_merge_on_local_cluster() {
    require_slurm();
    let cluster = Cluster::start();

    // Every shard succeeds: N parts, merged in shard order; the extra argument arrives
    // in one piece.
    let ok = isolation_table(&cluster, "ok", 3, None, &["--note", "two words"]);
    assert!(
        ok.status.success(),
        "driver failed:\n{}{}",
        ok.stdout,
        ok.stderr
    );
    let dir = cluster.tmp.path().join("ok");
    let table = fs::read_to_string(dir.join("table.json")).unwrap();
    assert_eq!(
        table,
        "{\"shard\": \"1/3\"}\n{\"shard\": \"2/3\"}\n{\"shard\": \"3/3\"}\n"
    );
    for k in 1..=3 {
        let part = dir.join(format!("work/parts/part_{k}.json"));
        assert!(part.is_file(), "{} missing", part.display());
        let rc = fs::read_to_string(dir.join(format!("work/status/part_{k}.rc"))).unwrap();
        assert_eq!(rc.trim(), "0");
    }
    for script in ["table_task.sbatch", "merge.sbatch"] {
        assert!(dir.join("work").join(script).is_file(), "{script} not kept");
    }

    // Shard 2 of 3 exits 1: the merge never runs, the driver exits non-zero and shows
    // shard 2's log.
    let bad = isolation_table(&cluster, "bad", 3, None, &["--fail-shard", "2"]);
    assert!(
        !bad.status.success(),
        "driver succeeded with a failing shard:\n{}{}",
        bad.stdout,
        bad.stderr
    );
    assert!(
        bad.stderr.contains("shard 2/3 exited 1")
            && bad
                .stderr
                .contains("fake kanesim: shard 2/3 fails as asked"),
        "driver did not show the failing shard's log:\n{}",
        bad.stderr
    );
    assert!(
        !bad.stderr.contains("shard 1/3 exited") && !bad.stderr.contains("shard 3/3 exited"),
        "driver blamed a shard that succeeded:\n{}",
        bad.stderr
    );
    let bad_dir = cluster.tmp.path().join("bad");
    assert!(
        !bad_dir.join("table.json").exists(),
        "merge ran despite a failed shard"
    );
    assert!(!bad_dir.join("work/status/merge.rc").exists());

    // The real binary: a 4 x 4 table in three shards, merged on the cluster, against the
    // same table computed in one piece.
    let kanesim = Path::new(env!("CARGO_BIN_EXE_kanesim"));
    let grid = [
        "--f-min",
        "2",
        "--f-max",
        "14",
        "--f-step",
        "4",
        "--duration",
        "0.5",
        "--candidates",
        "5",
        "--refine",
        "3",
        "--threads",
        "1",
    ];
    let real = isolation_table(&cluster, "real", 3, Some(kanesim), &grid);
    assert!(
        real.status.success(),
        "driver failed with the real kanesim:\n{}{}",
        real.stdout,
        real.stderr
    );
    let whole = cluster.tmp.path().join("whole.json");
    let status = Command::new(kanesim)
        .args(["isolation", "table", "--out"])
        .arg(&whole)
        .args(grid)
        .stderr(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
    let merged = fs::read(cluster.tmp.path().join("real/table.json")).unwrap();
    assert!(
        merged == fs::read(&whole).unwrap(),
        "the shards merged on the cluster differ from the unsharded table"
    );
}
