//! Builds a roadmap for a point robot among discs, answers a query and smooths the path.
//!
//! Run with `cargo run -p prm-core --example 01_free_space`.

use prm_core::*;

/// Open discs `(x, y, r)` in the square `[0, 10]²`.
const DISCS: [(f64, f64, f64); 3] = [(3.0, 3.0, 1.5), (7.0, 6.0, 2.0), (3.0, 8.0, 1.0)];

fn free(q: &[f64]) -> bool {
    DISCS
        .iter()
        .all(|&(x, y, r)| (q[0] - x).hypot(q[1] - y) >= r)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let space = ConfigSpace::new(vec![[0.0, 10.0], [0.0, 10.0]], 0.01)?;
    let checker = free;
    let local = StraightLine::new(&space, &checker);
    let ctx = PlanningContext {
        space: &space,
        checker: &checker,
        local_planner: &local,
        workspace: None,
    };

    let options = RoadmapOptions::default().with_samples(500).with_seed(1);
    let roadmap = Roadmap::build(&ctx, &options, &Termination::none(), &mut no_progress)?;
    println!(
        "roadmap: {} nodes, {} edges, {} components",
        roadmap.node_count(),
        roadmap.edge_count(),
        roadmap.component_count()
    );

    let (start, goal) = ([0.5, 0.5], [9.5, 9.5]);
    match roadmap.query(&ctx, &start, &goal, &QueryOptions::default())? {
        QueryOutcome::Found(solution) => {
            let smoothed = smooth(&ctx, &solution.path, &SmoothOptions::default());
            println!(
                "path: {} waypoints, length {:.3}; smoothed: {} waypoints, length {:.3}",
                solution.path.len(),
                solution.path.length(),
                smoothed.path.len(),
                smoothed.final_length
            );
            for q in smoothed.path.waypoints() {
                println!("  ({:.3}, {:.3})", q[0], q[1]);
            }
        }
        QueryOutcome::NoPath { reason } => println!("no path: {reason}"),
        other => println!("{other:?}"),
    }
    Ok(())
}
