//! `prm`: plan, build, query, time and draw robot motions.
//!
//! `main` is tiny: parse the low-level arguments, run the command, map the result to an exit
//! code (0 success, 1 no path / infeasible, 2 bad input).

/// `println!` that never panics (see [`output::write_stdout`]).
macro_rules! outln {
    () => {
        $crate::output::write_stdout(b"\n")
    };
    ($($t:tt)*) => {
        $crate::output::write_stdout(format!("{}\n", format_args!($($t)*)).as_bytes())
    };
}

/// `print!` that never panics (see [`output::write_stdout`]).
macro_rules! out {
    ($($t:tt)*) => {
        $crate::output::write_stdout(format!($($t)*).as_bytes())
    };
}

/// `eprintln!` that never panics (see [`output::write_stderr`]).
macro_rules! errln {
    ($($t:tt)*) => {
        $crate::output::write_stderr(format!("{}\n", format_args!($($t)*)).as_bytes())
    };
}

mod args;
mod commands;
mod draw;
mod error;
mod job;
mod output;
mod render;
mod revalidate;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::error::{CliError, EXIT_BAD_INPUT, EXIT_OK};

/// Probabilistic roadmaps and joint-space trajectories for robot motion planning.
#[derive(Debug, Parser)]
#[command(name = "prm", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Plan a collision-free path in a scene: build a roadmap, enhance it, query it, smooth the path.
    Plan(commands::plan::PlanArgs),
    /// Inverse kinematics: joint solutions that put the arm's tip at a pose.
    Ik(commands::ik::IkArgs),
    /// Draw a scene, optionally with a planned path, to SVG or PNG.
    Render(commands::render::RenderArgs),
    /// Joint-space trajectories: cubic, quintic, LSPB, minimum time, via points.
    Traj(commands::traj::TrajArgs),
    /// Time build, enhancement, query and smoothing over seeded runs (medians, checks/s, memory).
    Bench(commands::bench::BenchArgs),
    /// Build and enhance a roadmap once and save it (or grow a saved one with --extend).
    Build(commands::build::BuildArgs),
    /// Answer queries with a saved roadmap, optionally in a changed scene.
    Query(commands::query::QueryArgs),
    /// Show what a roadmap file holds, reading only its header.
    Info(commands::info::InfoArgs),
    /// Revalidate a saved roadmap against a changed scene and save it.
    Update(commands::update::UpdateArgs),
}

fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Plan(args) => commands::plan::run(args),
        Command::Ik(args) => commands::ik::run(args),
        Command::Render(args) => commands::render::run(args),
        Command::Traj(args) => commands::traj::run(args),
        Command::Bench(args) => commands::bench::run(args),
        Command::Build(args) => commands::build::run(args),
        Command::Query(args) => commands::query::run(args),
        Command::Info(args) => commands::info::run(args),
        Command::Update(args) => commands::update::run(args),
    }
}

/// The command line's grammar: every command and subcommand takes negative numbers as
/// values (`--threads -1` reaches the value check, which says what is wrong with it, instead
/// of being taken for an unknown flag).
fn grammar() -> clap::Command {
    fn negatives(c: clap::Command) -> clap::Command {
        c.allow_negative_numbers(true).mut_subcommands(negatives)
    }
    negatives(<Cli as clap::CommandFactory>::command())
}

/// A parse error as one line: clap's first paragraph (the error and, for missing
/// arguments, their names) without its `error: ` prefix; its usage and tips are left to
/// `--help`.
fn one_line(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let first: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.is_empty())
        .collect();
    let joined = first.join(" ");
    let message = joined.strip_prefix("error:").unwrap_or(&joined).trim();
    // (clap names a flag by its canonical name, whichever of its names was typed)
    format!("{} (see --help)", args::as_typed(message))
}

fn main() -> ExitCode {
    let parsed = grammar()
        .try_get_matches()
        .and_then(|m| <Cli as clap::FromArgMatches>::from_arg_matches(&m));
    let cli = match parsed {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            return match e.kind() {
                ErrorKind::DisplayHelp
                | ErrorKind::DisplayVersion
                | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
                    let _ = e.print();
                    ExitCode::from(
                        if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                            EXIT_BAD_INPUT
                        } else {
                            EXIT_OK
                        },
                    )
                }
                _ => {
                    errln!("prm: {}", one_line(&e));
                    ExitCode::from(EXIT_BAD_INPUT)
                }
            };
        }
    };
    let result = run(cli);
    // output that could not be written (other than to a closed pipe) fails a command that
    // otherwise succeeded, and is said beside any other error
    let lost = output::stdout_error();
    match result {
        Ok(()) => match lost {
            None => ExitCode::from(EXIT_OK),
            Some(l) => {
                errln!("prm: cannot write to standard output: {l}");
                ExitCode::from(EXIT_BAD_INPUT)
            }
        },
        Err(e) => {
            // (an error the output already says, such as the JSON of an answer of no path,
            // only sets the exit code)
            if !e.reported {
                errln!("prm: {e}");
            }
            if let Some(l) = lost {
                errln!("prm: and its output was lost: cannot write to standard output: {l}");
            }
            e.exit_code()
        }
    }
}
