//! `hcrg`: the command-line tool over the HCRG dynamics library (native only).
//!
//! Layers, as ripgrep separates its flags from the values it builds: `args` (clap types) ->
//! `convert` (library values, checked) -> `commands` (a few library calls each) -> `plot`
//! (SVG/PNG). `cli` holds the one-line error rule and the entry point.

/// println! that never panics on a closed pipe (`hcrg … | head`).
#[cfg(not(target_arch = "wasm32"))]
macro_rules! say {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($t)*);
    }};
}

#[cfg(not(target_arch = "wasm32"))]
#[path = "hcrg/args.rs"]
mod args;
#[cfg(not(target_arch = "wasm32"))]
#[path = "hcrg/basins.rs"]
mod basins;
#[cfg(not(target_arch = "wasm32"))]
#[path = "hcrg/branch.rs"]
mod branch;
#[cfg(not(target_arch = "wasm32"))]
#[path = "hcrg/campbell.rs"]
mod campbell;
#[cfg(not(target_arch = "wasm32"))]
#[path = "hcrg/cli.rs"]
mod cli;
#[cfg(not(target_arch = "wasm32"))]
#[path = "hcrg/commands.rs"]
mod commands;
#[cfg(not(target_arch = "wasm32"))]
#[path = "hcrg/convert.rs"]
mod convert;
#[cfg(not(target_arch = "wasm32"))]
#[path = "hcrg/design.rs"]
mod design;
#[cfg(not(target_arch = "wasm32"))]
#[path = "hcrg/map.rs"]
mod map;
#[cfg(not(target_arch = "wasm32"))]
#[path = "hcrg/plot.rs"]
mod plot;

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    std::process::exit(cli::main());
}

#[cfg(target_arch = "wasm32")]
fn main() {}
