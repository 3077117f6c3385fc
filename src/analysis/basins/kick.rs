//! How safe an orbit is: the smallest kick in the plane of (u, u') that sends it to another
//! attractor.

use super::*;

/// Directions in the (Δu, Δu') plane that a kick is searched along ([`kick`]).
pub const KICK_DIRECTIONS: usize = 32;

/// Largest kick |Δu, Δu'| searched.
pub const KICK_MAX: f64 = 20.0;

/// Radii scanned per direction, geometric from `KICK_MAX / 2^(KICK_SCAN - 1)` to `KICK_MAX`.
const KICK_SCAN: usize = 14;

/// Bisections of the first bracket found per direction (a radius to 2^-8 of its bracket).
const KICK_BISECTIONS: usize = 8;

/// How a kick that sends an orbit to another attractor was found: the smallest one over the
/// directions searched, and the smallest velocity kick (Δu = 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Kick {
    /// Smallest |Δu, Δu'| found (`None`: none up to [`KICK_MAX`]).
    pub radius: Option<f64>,
    /// Its Δu.
    pub du_shift: f64,
    /// Its Δu'.
    pub ddu_shift: f64,
    /// Smallest |Δu'| with Δu = 0 (`None`: none up to [`KICK_MAX`]).
    pub velocity: Option<f64>,
}

/// The smallest kick in the plane of (u, u') that sends catalogue orbit `i` to another
/// attractor: its section point (y, y' of the orbit kept) moved by r (cos θ, sin θ) over
/// [`KICK_DIRECTIONS`] directions θ (Δu = 0 among them), each scanned over `KICK_SCAN`
/// geometric radii up to [`KICK_MAX`] and the first bracket where the outcome changes
/// bisected `KICK_BISECTIONS` times. `None` for an attractor that is not a confirmed orbit.
pub fn kick(sys: &GearSystem, window: &Window, rec: &Recogniser, i: usize) -> Option<Kick> {
    let x0 = rec.catalogue[i].orbit?;
    let dirs: Vec<[f64; 2]> = (0..KICK_DIRECTIONS)
        .map(|j| {
            let t = std::f64::consts::TAU * j as f64 / KICK_DIRECTIONS as f64;
            [libm::cos(t), libm::sin(t)]
        })
        .collect();
    let kicked = |d: [f64; 2], r: f64| {
        let mut x = x0;
        x[2] += r * d[0];
        x[5] += r * d[1];
        x
    };
    let radii: Vec<f64> = (0..KICK_SCAN)
        .map(|k| KICK_MAX * 0.5f64.powi((KICK_SCAN - 1 - k) as i32))
        .collect();
    // [lo, hi]: lo stays on orbit i, hi leaves it
    let mut bracket: Vec<Option<[f64; 2]>> = vec![None; dirs.len()];
    let mut open: Vec<usize> = (0..dirs.len()).collect();
    let mut below = vec![0.0; dirs.len()];
    for r in &radii {
        if open.is_empty() {
            break;
        }
        let starts: Vec<State> = open.iter().map(|j| kicked(dirs[*j], *r)).collect();
        let outcomes = label_starts(sys, window, rec, &starts);
        let mut still = Vec::new();
        for (j, o) in open.iter().zip(&outcomes) {
            if is(o, i) {
                below[*j] = *r;
                still.push(*j);
            } else {
                bracket[*j] = Some([below[*j], *r]);
            }
        }
        open = still;
    }
    for _ in 0..KICK_BISECTIONS {
        let live: Vec<usize> = (0..dirs.len()).filter(|j| bracket[*j].is_some()).collect();
        let starts: Vec<State> = live
            .iter()
            .map(|j| {
                let [lo, hi] = bracket[*j].unwrap_or([0.0, 0.0]);
                kicked(dirs[*j], 0.5 * (lo + hi))
            })
            .collect();
        let outcomes = label_starts(sys, window, rec, &starts);
        for (j, o) in live.iter().zip(&outcomes) {
            if let Some([lo, hi]) = bracket[*j] {
                let mid = 0.5 * (lo + hi);
                bracket[*j] = Some(if is(o, i) { [mid, hi] } else { [lo, mid] });
            }
        }
    }
    let radius_of = |j: usize| bracket[j].map(|b| b[1]);
    let best = (0..dirs.len())
        .filter_map(|j| radius_of(j).map(|r| (j, r)))
        .min_by(|a, b| a.1.total_cmp(&b.1));
    let velocity = [KICK_DIRECTIONS / 4, 3 * KICK_DIRECTIONS / 4]
        .iter()
        .filter_map(|j| radius_of(*j))
        .min_by(f64::total_cmp);
    Some(Kick {
        radius: best.map(|b| b.1),
        du_shift: best.map_or(0.0, |(j, r)| r * dirs[j][0]),
        ddu_shift: best.map_or(0.0, |(j, r)| r * dirs[j][1]),
        velocity,
    })
}
