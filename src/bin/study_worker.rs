//! The explorer's study worker (wasm32): the orbit continuation, basins of attraction, design
//! studies and the Campbell diagram, besides what the first worker serves (see
//! `hcrg::web::worker::run_studies`). The page loads it when a study panel is first used, so
//! the first page load does not carry the studies' code. Natively a no-op.

#[cfg(target_arch = "wasm32")]
fn main() {
    hcrg::web::worker::run_studies();
}

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    println!("the explorer's study worker runs in a browser: run trunk serve");
}
