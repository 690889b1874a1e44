//! Path timing: limits never exceeded at 1 kHz, exact on the path when stopping, within
//! the tolerance when blending, guard zones respected.

use prm_trajectory::{
    Limits, PathOptions, PathTiming, Zone, path_length, time_path, time_path_with,
};
use proptest::prelude::*;

use crate::common::{SLACK, assert_limits_1khz, close, dist, distance_to_polyline};

fn path_strategy() -> impl Strategy<Value = (Vec<Vec<f64>>, Vec<Limits>)> {
    (1usize..=4).prop_flat_map(|dof| {
        (
            prop::collection::vec(prop::collection::vec(-2.0..2.0f64, dof), 1..=8),
            prop::collection::vec((0.5..3.0f64, 1.0..10.0f64), dof),
        )
            .prop_map(|(w, l)| (w, l.into_iter().map(|(v, a)| Limits::new(v, a)).collect()))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    #[test]
    fn stop_at_waypoints_is_exact_and_within_limits((path, limits) in path_strategy()) {
        let tp = time_path(&path, &limits, PathTiming::StopAtWaypoints).unwrap();
        assert_limits_1khz(tp.trajectory(), &limits);
        // On the path at every millisecond, at rest exactly at every waypoint.
        let n = (tp.duration() * 1000.0) as usize;
        for k in 0..=n {
            let s = tp.sample(k as f64 * 1e-3);
            prop_assert!(distance_to_polyline(&s.position, &path) < 1e-9);
        }
        for (w, &t) in path.iter().zip(tp.waypoint_times()) {
            let s = tp.sample(t);
            prop_assert!(dist(&s.position, w) < 1e-9);
            prop_assert!(s.velocity.iter().all(|v| v.abs() < 1e-9));
        }
        let end = tp.sample(tp.duration() + 1.0);
        prop_assert!(dist(&end.position, path.last().unwrap()) < 1e-9);
    }

    #[test]
    fn blended_stays_within_tolerance_and_limits(
        (path, limits) in path_strategy(), tol in 0.0..0.3f64,
    ) {
        let stop = time_path(&path, &limits, PathTiming::StopAtWaypoints).unwrap();
        let tp = time_path(&path, &limits, PathTiming::Blended { tolerance: tol }).unwrap();
        assert_limits_1khz(tp.trajectory(), &limits);
        prop_assert!(tp.duration() <= stop.duration() * (1.0 + 1e-9));
        prop_assert!(tp.max_deviation() <= tol * (1.0 + 1e-9));
        let n = (tp.duration() * 1000.0) as usize;
        for k in 0..=n {
            let s = tp.sample(k as f64 * 1e-3);
            prop_assert!(distance_to_polyline(&s.position, &path) <= tol * (1.0 + 1e-9) + 1e-9);
        }
        // Passes within the tolerance of every waypoint, ends exactly at the last.
        for (w, &t) in path.iter().zip(tp.waypoint_times()) {
            prop_assert!(dist(&tp.sample(t).position, w) <= tol * (1.0 + 1e-9) + 1e-9);
        }
        let end = tp.sample(tp.duration());
        prop_assert!(dist(&end.position, path.last().unwrap()) < 1e-9);
        prop_assert!(end.velocity.iter().all(|v| v.abs() < 1e-9));
        // Velocity is continuous (no jumps between milliseconds beyond amax * dt).
        let mut prev = tp.sample(0.0);
        for k in 1..=n {
            let s = tp.sample(k as f64 * 1e-3);
            for j in 0..s.velocity.len() {
                prop_assert!((s.velocity[j] - prev.velocity[j]).abs() <= limits[j].amax * 1e-3 * (1.0 + 1e-6) + 1e-12);
            }
            prev = s;
        }
    }

    #[test]
    fn guarded_zones_are_slow(
        (path, limits) in path_strategy(), frac in 0.05..0.6f64, slow in 0.2..0.6f64,
    ) {
        let length = path_length(&path);
        prop_assume!(length > 1e-3);
        let guard: Vec<Limits> = limits.iter().map(|l| Limits::new(l.vmax * slow, l.amax * slow)).collect();
        let zones = Zone::guarded_ends(length, frac * length, guard.clone());
        let opts = PathOptions { timing: PathTiming::StopAtWaypoints, zones, ..Default::default() };
        let tp = time_path_with(&path, &limits, &opts).unwrap();
        assert_limits_1khz(tp.trajectory(), &limits);
        let total = tp.zone_times().iter().sum::<f64>() + tp.free_time();
        // Overlapping zones count twice.
        if 2.0 * frac < 1.0 {
            prop_assert!(close(total, tp.duration(), 1e-9, tp.duration()));
        }
        // Arc length along the (exactly followed) path: segment from the waypoint times.
        let cum: Vec<f64> = std::iter::once(0.0)
            .chain(path.windows(2).scan(0.0, |s, w| { *s += dist(&w[0], &w[1]); Some(*s) }))
            .collect();
        let wt = tp.waypoint_times().to_vec();
        let d = frac * length;
        let n = (tp.duration() * 1000.0) as usize;
        for k in 0..=n {
            let t = k as f64 * 1e-3;
            let s = tp.sample(t);
            let i = wt.partition_point(|&x| x <= t).saturating_sub(1).min(path.len() - 1);
            let arc = cum[i] + dist(&s.position, &path[i]);
            if arc < d - 1e-9 || arc > length - d + 1e-9 {
                for j in 0..guard.len() {
                    prop_assert!(s.velocity[j].abs() <= guard[j].vmax * (1.0 + SLACK),
                        "joint {} speed {} in guard zone at arc {}", j, s.velocity[j], arc);
                    prop_assert!(s.acceleration[j].abs() <= guard[j].amax * (1.0 + SLACK));
                }
            }
        }
    }
}

#[test]
fn blended_guard_zones_and_hundred_waypoints() {
    // A 7-joint, 100-waypoint zig-zag: blended, guarded, limits at 1 kHz.
    let path: Vec<Vec<f64>> = (0..100)
        .map(|i| {
            (0..7)
                .map(|j| ((i * (j + 1)) as f64 * 0.37).sin() * 0.5 + i as f64 * 0.01)
                .collect()
        })
        .collect();
    let limits = vec![Limits::new(1.0, 2.0); 7];
    let length = path_length(&path);
    let zones = Zone::guarded_ends(length, 0.1 * length, vec![Limits::new(0.2, 0.5)]);
    let opts = PathOptions {
        timing: PathTiming::Blended { tolerance: 0.02 },
        zones,
        ..Default::default()
    };
    let tp = time_path_with(&path, &limits, &opts).unwrap();
    assert_limits_1khz(tp.trajectory(), &limits);
    assert!(tp.max_deviation() <= 0.02 * (1.0 + 1e-9));
    assert!(tp.zone_times()[0] > 0.0 && tp.zone_times()[1] > 0.0 && tp.free_time() > 0.0);
    let stop = time_path(&path, &limits, PathTiming::StopAtWaypoints).unwrap();
    assert!(
        time_path(&path, &limits, PathTiming::Blended { tolerance: 0.02 })
            .unwrap()
            .duration()
            < stop.duration()
    );
}

#[test]
fn collinear_waypoints_do_not_stop_when_blending() {
    let path = vec![vec![0.0], vec![1.0], vec![2.0]];
    let lim = [Limits::new(1.0, 1.0)];
    let tp = time_path(&path, &lim, PathTiming::Blended { tolerance: 0.0 }).unwrap();
    // One trapezoid over the whole length: 1 s ramp, 1 s cruise, 1 s ramp.
    assert!((tp.duration() - 3.0).abs() < 1e-12);
    let stop = time_path(&path, &lim, PathTiming::StopAtWaypoints).unwrap();
    assert!((stop.duration() - 4.0).abs() < 1e-12);
}

#[test]
fn bad_inputs_are_errors() {
    let lim = [Limits::new(1.0, 1.0)];
    assert!(
        time_path(
            &[vec![0.0, 1.0], vec![1.0]],
            &lim,
            PathTiming::StopAtWaypoints
        )
        .is_err()
    );
    assert!(
        time_path(
            &[vec![0.0], vec![1.0]],
            &[Limits::new(1.0, 1.0); 2],
            PathTiming::StopAtWaypoints
        )
        .is_err()
    );
    assert!(
        time_path(
            &[vec![0.0], vec![1.0]],
            &lim,
            PathTiming::Blended { tolerance: -1.0 }
        )
        .is_err()
    );
    assert!(
        time_path(
            &[vec![0.0], vec![1.0]],
            &lim,
            PathTiming::Blended {
                tolerance: f64::NAN
            }
        )
        .is_err()
    );
    assert!(
        time_path(
            &[vec![0.0], vec![f64::INFINITY]],
            &lim,
            PathTiming::StopAtWaypoints
        )
        .is_err()
    );
    assert!(
        time_path(
            &[vec![0.0], vec![1.0]],
            &[Limits::new(0.0, 1.0)],
            PathTiming::StopAtWaypoints
        )
        .is_err()
    );
    let slices: Vec<&[f64]> = vec![&[0.0, 0.0], &[1.0, 1.0]];
    assert!(time_path(&slices, &lim, PathTiming::StopAtWaypoints).is_ok());
}
