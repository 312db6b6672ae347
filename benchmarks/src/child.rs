//! Running one planner process tree under limits.
//!
//! The child gets its own process group and, before `exec` (`pre_exec`), the rlimits
//! `RLIMIT_AS` (the memory limit, per process, inherited by everything it forks) and
//! `RLIMIT_CPU` (the time limit plus 2 s). The parent polls every 20 ms: the direct
//! child with `wait4` (its rusage), and the resident memory of the whole group from
//! `/proc/*/stat`; when the group's resident memory passes the limit, or the wall
//! clock passes the time limit, the group gets SIGTERM, and SIGKILL one second later.
//! When the direct child ends, whatever is left of the group is killed too.
//!
//! When `stop` is raised (the campaign got SIGINT or SIGTERM) the group is killed at
//! once and the outcome marked `interrupted`.
//!
//! Recorded: wall time, CPU time of the child and the descendants it waited for,
//! peak memory (the larger of the group's polled resident sum and `ru_maxrss`).

use std::io::{BufRead, BufReader, Write};
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Limits of one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Wall-clock seconds.
    pub time_s: f64,
    /// Memory of the whole process tree, MB (None: no limit).
    pub memory_mb: Option<u64>,
}

/// Why the runner stopped the process tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Killed {
    Time,
    Memory,
}

/// What happened to the process tree.
#[derive(Clone, Debug, Default)]
pub struct ChildOutcome {
    pub exit_code: Option<i32>,
    pub signal: Option<i32>,
    pub killed: Option<Killed>,
    pub wall_s: f64,
    pub cpu_s: f64,
    pub peak_mb: f64,
    /// Each standard-output line with the wall seconds (since the start) it was read at.
    pub stdout: Vec<(f64, String)>,
    /// The last lines of standard error.
    pub stderr_tail: String,
    /// Killed because the campaign was interrupted (not a result of the planner).
    pub interrupted: bool,
}

/// Keeps at most this much of standard output in memory (the log file gets all).
const STDOUT_KEEP_BYTES: usize = 64 << 20;
const POLL: Duration = Duration::from_millis(20);
const MEMORY_POLL: Duration = Duration::from_millis(100);
const TERM_GRACE: Duration = Duration::from_secs(1);

/// Runs `program args` in `dir` under `limits`; standard output goes to `stdout_log`
/// (and is returned line by line), standard error to `stderr_log`. Raising `stop`
/// kills the process tree at once.
pub fn run_limited(
    program: &Path,
    args: &[String],
    dir: &Path,
    limits: Limits,
    (stdout_log, stderr_log): (&Path, &Path),
    stop: &AtomicBool,
) -> std::io::Result<ChildOutcome> {
    let stderr_file = std::fs::File::create(stderr_log)?;
    let mut log = std::io::BufWriter::new(std::fs::File::create(stdout_log)?);
    let mut command = Command::new(program);
    command
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::from(stderr_file))
        .process_group(0);
    let address_space = limits.memory_mb.map(|mb| mb.saturating_mul(1 << 20));
    let cpu = limits.time_s.ceil() as u64 + 2;
    // SAFETY: only async-signal-safe calls (setrlimit) between fork and exec.
    unsafe {
        command.pre_exec(move || {
            if let Some(bytes) = address_space {
                set_limit(libc::RLIMIT_AS, bytes, bytes)?;
            }
            set_limit(libc::RLIMIT_CPU, cpu, cpu + 1)?;
            Ok(())
        });
    }
    let start = Instant::now();
    let mut child = command.spawn()?;
    let pid = child.id() as libc::pid_t;
    let stdout = child.stdout.take();
    let (lines_tx, lines_rx) = mpsc::channel::<(f64, String)>();
    let reader = std::thread::spawn(move || {
        let Some(out) = stdout else { return };
        let mut reader = BufReader::new(out);
        let mut buf = Vec::new();
        while let Ok(n) = reader.read_until(b'\n', &mut buf) {
            if n == 0 {
                break;
            }
            let line = String::from_utf8_lossy(&buf)
                .trim_end_matches(['\n', '\r'])
                .to_string();
            if lines_tx
                .send((start.elapsed().as_secs_f64(), line))
                .is_err()
            {
                break;
            }
            buf.clear();
        }
    });

    let mut outcome = ChildOutcome::default();
    let mut kept_bytes = 0usize;
    let mut keep = |outcome: &mut ChildOutcome, log: &mut std::io::BufWriter<std::fs::File>| {
        for (t, line) in lines_rx.try_iter() {
            let _ = writeln!(log, "{line}");
            if kept_bytes < STDOUT_KEEP_BYTES {
                kept_bytes += line.len() + 1;
                outcome.stdout.push((t, line));
            }
        }
    };
    let deadline = Duration::from_secs_f64(limits.time_s.max(0.0));
    let limit_kb = limits.memory_mb.map(|mb| mb as f64 * 1024.0);
    let mut last_memory_poll = Instant::now() - MEMORY_POLL;
    let mut term_sent: Option<Instant> = None;
    // CPU ticks of every group member seen (a killed grandchild is never reaped by
    // its parent, so `wait4` alone would miss it).
    let mut cpu_seen: std::collections::HashMap<i32, u64> = Default::default();
    let (status, usage) = loop {
        if let Some(done) = try_wait(pid)? {
            break done;
        }
        keep(&mut outcome, &mut log);
        if !outcome.interrupted && stop.load(Ordering::SeqCst) {
            outcome.interrupted = true;
            kill_group(pid, libc::SIGKILL);
            term_sent.get_or_insert_with(Instant::now);
        }
        if last_memory_poll.elapsed() >= MEMORY_POLL {
            last_memory_poll = Instant::now();
            let sample = sample_group(pid);
            let kb = sample.rss_kb;
            for (member, ticks) in sample.cpu_ticks {
                let seen = cpu_seen.entry(member).or_insert(0);
                *seen = (*seen).max(ticks);
            }
            outcome.peak_mb = outcome.peak_mb.max(kb / 1024.0);
            if term_sent.is_none() && limit_kb.is_some_and(|limit| kb > limit) {
                outcome.killed = Some(Killed::Memory);
                kill_group(pid, libc::SIGKILL);
                term_sent = Some(Instant::now());
            }
        }
        match term_sent {
            None if start.elapsed() >= deadline => {
                outcome.killed = Some(Killed::Time);
                kill_group(pid, libc::SIGTERM);
                term_sent = Some(Instant::now());
            }
            Some(at) if at.elapsed() >= TERM_GRACE => kill_group(pid, libc::SIGKILL),
            _ => {}
        }
        std::thread::sleep(POLL);
    };
    outcome.wall_s = start.elapsed().as_secs_f64();
    // Descendants that outlived the direct child.
    kill_group(pid, libc::SIGKILL);
    drop(child);
    // The pipe closes once every holder of it is gone; do not wait for a process
    // that escaped the group.
    let eof_by = Instant::now() + Duration::from_secs(2);
    while !reader.is_finished() && Instant::now() < eof_by {
        keep(&mut outcome, &mut log);
        std::thread::sleep(POLL);
    }
    keep(&mut outcome, &mut log);
    let _ = log.flush();
    if libc::WIFEXITED(status) {
        outcome.exit_code = Some(libc::WEXITSTATUS(status));
    } else if libc::WIFSIGNALED(status) {
        outcome.signal = Some(libc::WTERMSIG(status));
    }
    let seconds = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    // SAFETY: sysconf has no preconditions.
    let ticks_per_s = unsafe { libc::sysconf(libc::_SC_CLK_TCK) }.max(1) as f64;
    let polled = cpu_seen.values().sum::<u64>() as f64 / ticks_per_s;
    outcome.cpu_s = (seconds(usage.ru_utime) + seconds(usage.ru_stime)).max(polled);
    outcome.peak_mb = outcome.peak_mb.max(usage.ru_maxrss as f64 / 1024.0);
    outcome.stderr_tail = tail(stderr_log, 2000);
    Ok(outcome)
}

fn set_limit(resource: libc::__rlimit_resource_t, soft: u64, hard: u64) -> std::io::Result<()> {
    let limit = libc::rlimit {
        rlim_cur: soft as libc::rlim_t,
        rlim_max: hard as libc::rlim_t,
    };
    // SAFETY: a plain system call on a valid struct.
    if unsafe { libc::setrlimit(resource, &limit) } != 0 {
        return Err(std::io::Error::last_os_error());
    }
    Ok(())
}

/// The exit status and rusage of `pid` once it has ended.
fn try_wait(pid: libc::pid_t) -> std::io::Result<Option<(i32, libc::rusage)>> {
    let mut status = 0;
    // SAFETY: zeroed rusage is a valid value; wait4 fills it.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    loop {
        // SAFETY: `pid` is our own child, not yet reaped.
        let r = unsafe { libc::wait4(pid, &mut status, libc::WNOHANG, &mut usage) };
        if r == pid {
            return Ok(Some((status, usage)));
        }
        if r == 0 {
            return Ok(None);
        }
        let err = std::io::Error::last_os_error();
        if err.kind() != std::io::ErrorKind::Interrupted {
            return Err(err);
        }
    }
}

fn kill_group(pgid: libc::pid_t, signal: i32) {
    // SAFETY: signals the group we created (its id is the child's pid).
    unsafe {
        libc::killpg(pgid, signal);
    }
}

/// One look at a process group in `/proc`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GroupSample {
    /// Resident memory of every member, summed, KB.
    pub rss_kb: f64,
    /// (pid, user + system clock ticks) of every member.
    pub cpu_ticks: Vec<(i32, u64)>,
}

/// Resident memory and CPU ticks of every process in group `pgid`, from `/proc/*/stat`.
pub fn sample_group(pgid: libc::pid_t) -> GroupSample {
    // SAFETY: sysconf has no preconditions.
    let page_kb = unsafe { libc::sysconf(libc::_SC_PAGESIZE) }.max(4096) as f64 / 1024.0;
    let mut sample = GroupSample::default();
    let Ok(dir) = std::fs::read_dir("/proc") else {
        return sample;
    };
    for entry in dir.flatten() {
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(|n| n.parse::<i32>().ok()) else {
            continue;
        };
        let Ok(stat) = std::fs::read_to_string(entry.path().join("stat")) else {
            continue;
        };
        // Fields after the parenthesised command name, from field 3 (state) on:
        // pgrp is field 5, utime 14, stime 15, rss 24.
        let Some(rest) = stat.rfind(')').map(|i| &stat[i + 1..]) else {
            continue;
        };
        let fields: Vec<&str> = rest.split_whitespace().collect();
        if fields.get(2).and_then(|g| g.parse::<i32>().ok()) != Some(pgid) {
            continue;
        }
        let number = |i: usize| {
            fields
                .get(i)
                .and_then(|v| v.parse::<u64>().ok())
                .unwrap_or(0)
        };
        sample.rss_kb += number(21) as f64 * page_kb;
        sample.cpu_ticks.push((pid, number(11) + number(12)));
    }
    sample
}

/// The last `max` bytes of a file, cut at a line start.
fn tail(path: &Path, max: usize) -> String {
    let text = std::fs::read(path).unwrap_or_default();
    let from = text.len().saturating_sub(max);
    let mut s = String::from_utf8_lossy(&text[from..]).into_owned();
    if from > 0 {
        if let Some(i) = s.find('\n') {
            s.drain(..=i);
        }
    }
    s
}
