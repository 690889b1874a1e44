//! The sampled straight-line planner's memory and its answers for motions it cannot sample.

use prm_core::*;

/// The reviewer's space: `[0, 10]²` at resolution 0.05, a wall at `4 < x < 6`.
fn space() -> ConfigSpace {
    ConfigSpace::new(vec![[0.0, 10.0], [0.0, 10.0]], 0.05).unwrap()
}

fn wall(q: &[f64]) -> bool {
    !(q[0] > 4.0 && q[0] < 6.0)
}

/// The peak resident memory of this process (`VmHWM`), in kB.
#[cfg(target_os = "linux")]
fn peak_kb() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let line = status.lines().find(|l| l.starts_with("VmHWM:")).unwrap();
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

/// Set in the process that [`a_long_motion_is_checked_in_little_memory`] starts.
const CHILD: &str = "PRM_CORE_MOTION_MEMORY_CHILD";

/// One free motion across the finest resolution a space accepts (9.4 M samples), checked in
/// a process of its own (so that no other test's memory is counted): its peak resident
/// memory grows by less than 8 MB. The queue of intervals of the bisection order held up to
/// half the samples' intervals, 16 bytes each: the peak grew by about 131 MB.
#[cfg(target_os = "linux")]
#[test]
fn a_long_motion_is_checked_in_little_memory() {
    if std::env::var_os(CHILD).is_some() {
        let space = space();
        let fine = space
            .with_resolution(space.extent() / 1e7 * 1.0001)
            .unwrap();
        let free = |_: &[f64]| true;
        let local = StraightLine::new(&fine, &free);
        let (a, b) = ([0.0, 0.0], [10.0, 10.0]);
        assert!(fine.steps(&a, &b) > 9_000_000);
        let before = peak_kb();
        assert!(local.check_motion(&a, &b).is_valid());
        println!("peak grew by {} kB", peak_kb() - before);
        return;
    }
    // (the wall of the reviewer's space is found as before)
    let space = space();
    let local = StraightLine::new(&space, &wall);
    assert!(!local.check_motion(&[1.0, 1.0], &[9.0, 1.0]).is_valid());
    assert!(local.check_motion(&[1.0, 1.0], &[3.9, 9.0]).is_valid());
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "motion::a_long_motion_is_checked_in_little_memory",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CHILD, "1")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    // (the harness prints the test's name on the same line)
    let grew: u64 = text
        .split("peak grew by ")
        .nth(1)
        .and_then(|l| l.split(" kB").next())
        .unwrap_or_else(|| panic!("{text}"))
        .parse()
        .unwrap();
    assert!(grew < 8 * 1024, "{grew} kB");
}

/// A motion with a NaN or infinite coordinate at either end is invalid, and the checker is
/// not asked about it: a NaN made one step, so only the free far end was checked and the
/// motion through the wall passed; an infinity made `usize::MAX` steps and a check without end.
#[test]
fn a_motion_with_an_end_that_is_not_finite_is_invalid() {
    let space = space();
    let asked = std::sync::atomic::AtomicUsize::new(0);
    let checker = |q: &[f64]| {
        asked.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        wall(q)
    };
    let local = StraightLine::new(&space, &checker);
    let invalid = MotionCheck::Invalid { last_valid: 0.0 };
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for (a, b) in [
            ([bad, 1.0], [9.0, 1.0]),
            ([1.0, 1.0], [9.0, bad]),
            ([1.0, bad], [1.0, 2.0]),
        ] {
            assert_eq!(local.check_motion(&a, &b), invalid, "{a:?} {b:?}");
            assert_eq!(local.check_motion_prefix(&a, &b), invalid, "{a:?} {b:?}");
            let far = std::time::Instant::now() + std::time::Duration::from_secs(3600);
            assert_eq!(local.check_motion_until(&a, &b, far), Some(invalid));
        }
    }
    assert_eq!(asked.load(std::sync::atomic::Ordering::Relaxed), 0);
    // finite ends are checked as before
    assert!(!local.check_motion(&[1.0, 1.0], &[9.0, 1.0]).is_valid());
    assert!(local.check_motion(&[1.0, 1.0], &[1.0, 2.0]).is_valid());
}
