//! A report folder shared safely between runs.
//!
//! - A lock ([`FolderLock`], the operating system's advisory lock on `DIR/.lock`, released
//!   when the process ends, however it ends): two runs into one folder wait for each other,
//!   the second saying which pid holds the folder.
//! - [`replace_dir`]: a finished study folder is moved aside, never deleted, until its
//!   successor is in place.
//! - [`remove_stale`]: the temporaries (`.NAME.partial-PID/`, `.NAME.old-PID/`,
//!   `.NAME.tmp-PID`) of processes that no longer run are removed.

use crate::StudyError;
use std::fs::{File, OpenOptions, TryLockError};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The lock file of a report folder (git ignores it under `reports/`).
pub const LOCK_FILE: &str = ".lock";

/// The markers of a run's temporaries, each followed by the writer's pid.
const TEMPORARY_MARKERS: [&str; 3] = [".partial-", ".old-", ".tmp-"];

/// Exclusive use of a report folder while this value lives.
#[derive(Debug)]
pub struct FolderLock {
    _file: File,
}

impl FolderLock {
    /// Creates `dir` if need be, takes its lock (waiting, with one line on stderr naming the
    /// holder's pid, while another run holds it), writes this process's pid into the lock
    /// file, and removes the stale temporaries of dead runs in `dir` and its study folders.
    pub fn acquire(dir: &Path) -> Result<FolderLock, StudyError> {
        std::fs::create_dir_all(dir).map_err(|e| StudyError::io(dir, e))?;
        let path = dir.join(LOCK_FILE);
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| StudyError::io(&path, e))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                let holder = std::fs::read_to_string(&path).unwrap_or_default();
                let holder = match holder.trim() {
                    "" => "another run".to_string(),
                    pid => format!("pid {pid}"),
                };
                eprintln!("waiting for {} (in use by {holder})", dir.display());
                file.lock().map_err(|e| StudyError::io(&path, e))?;
            }
            Err(TryLockError::Error(e)) => return Err(StudyError::io(&path, e)),
        }
        file.set_len(0)
            .and_then(|()| writeln!(file, "{}", std::process::id()))
            .map_err(|e| StudyError::io(&path, e))?;
        remove_stale(dir);
        if let Ok(entries) = std::fs::read_dir(dir) {
            for e in entries.flatten().filter(|e| e.path().is_dir()) {
                remove_stale(&e.path());
            }
        }
        Ok(FolderLock { _file: file })
    }
}

/// The pid a temporary's name ends with (`.NAME.partial-PID`), if it is one.
fn temporary_pid(name: &str) -> Option<u32> {
    if !name.starts_with('.') {
        return None;
    }
    TEMPORARY_MARKERS.iter().find_map(|marker| {
        let (_, pid) = name.rsplit_once(marker)?;
        pid.parse().ok()
    })
}

/// Whether process `pid` runs. Without `/proc` (not Linux) every process counts as running,
/// so nothing of another run is ever removed.
fn is_running(pid: u32) -> bool {
    pid == std::process::id()
        || !Path::new("/proc/self").exists()
        || Path::new("/proc").join(pid.to_string()).exists()
}

/// Removes the temporaries in `dir` whose writer no longer runs; returns what it removed.
pub fn remove_stale(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut removed = Vec::new();
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if temporary_pid(&name).is_some_and(|pid| !is_running(pid)) {
            let path = e.path();
            let gone = if path.is_dir() {
                std::fs::remove_dir_all(&path)
            } else {
                std::fs::remove_file(&path)
            };
            if gone.is_ok() {
                removed.push(path);
            }
        }
    }
    removed
}

/// Moves the finished folder `new` to `dir`: an existing `dir` is first renamed aside
/// (`.NAME.old-PID`) and removed only once `new` is in place (and put back if that fails).
pub fn replace_dir(new: &Path, dir: &Path) -> Result<(), StudyError> {
    let parent = dir.parent().unwrap_or(Path::new("."));
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let old = parent.join(format!(".{name}.old-{}", std::process::id()));
    let had_old = dir.exists();
    if had_old {
        let _ = std::fs::remove_dir_all(&old);
        std::fs::rename(dir, &old).map_err(|e| StudyError::io(dir, e))?;
    }
    if let Err(e) = std::fs::rename(new, dir) {
        if had_old {
            let _ = std::fs::rename(&old, dir);
        }
        return Err(StudyError::io(dir, e));
    }
    if had_old {
        let _ = std::fs::remove_dir_all(&old);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("folder-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// A pid far above Linux's `pid_max` (at most 2^22): no process runs with it.
    const DEAD: u32 = 4_000_000_000;

    #[test]
    fn stale_temporaries_of_dead_runs_go_and_live_ones_stay() {
        let dir = scratch("stale");
        let me = std::process::id();
        let dead_partial = dir.join(format!(".modes.partial-{DEAD}"));
        let dead_old = dir.join(format!(".modes.old-{DEAD}"));
        let dead_tmp = dir.join(format!(".timeseries.csv.tmp-{DEAD}"));
        let live_partial = dir.join(format!(".modes.partial-{me}"));
        let live_tmp = dir.join(format!(".metrics.json.tmp-{me}"));
        let finished = dir.join("modes");
        for d in [&dead_partial, &dead_old, &live_partial, &finished] {
            std::fs::create_dir_all(d.join("inside")).unwrap();
        }
        for f in [&dead_tmp, &live_tmp] {
            std::fs::write(f, b"x").unwrap();
        }
        let mut removed = remove_stale(&dir);
        removed.sort();
        let mut expected = vec![dead_partial, dead_old, dead_tmp];
        expected.sort();
        assert_eq!(removed, expected);
        assert!(live_partial.exists() && live_tmp.exists() && finished.exists());
        assert_eq!(temporary_pid("modes"), None);
        assert_eq!(temporary_pid(".lock"), None);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_replacement_keeps_the_finished_folder_until_its_successor_is_in_place() {
        let dir = scratch("replace");
        let study = dir.join("modes");
        std::fs::create_dir_all(&study).unwrap();
        std::fs::write(study.join("metrics.json"), b"old").unwrap();
        // A successor that cannot be moved in (it does not exist): the old folder stays.
        assert!(replace_dir(&dir.join(".modes.partial-1"), &study).is_err());
        assert_eq!(std::fs::read(study.join("metrics.json")).unwrap(), b"old");
        let new = dir.join(".modes.partial-2");
        std::fs::create_dir_all(&new).unwrap();
        std::fs::write(new.join("metrics.json"), b"new").unwrap();
        replace_dir(&new, &study).unwrap();
        assert_eq!(std::fs::read(study.join("metrics.json")).unwrap(), b"new");
        let names: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, ["modes"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_second_lock_waits_for_the_first() {
        let dir = scratch("lock");
        let first = FolderLock::acquire(&dir).unwrap();
        let pid = std::fs::read_to_string(dir.join(LOCK_FILE)).unwrap();
        assert_eq!(pid.trim(), std::process::id().to_string());
        // Another open file description of the lock file cannot take it meanwhile.
        let other = File::open(dir.join(LOCK_FILE)).unwrap();
        assert!(matches!(other.try_lock(), Err(TryLockError::WouldBlock)));
        drop(first);
        other.try_lock().unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
