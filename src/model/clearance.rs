//! Dead-zone functions of the gear backlash and the bearing clearances (Eqs. 4-5, 9-10).

/// Dead-zone displacement `f(x) = x − c (x > c), 0 (|x| ≤ c), x + c (x < −c)` for a half
/// clearance `c ≥ 0` (Eq. 9 for the backlash b, Eq. 10 for the bearings b̄_i).
#[inline(always)]
pub fn dead_zone(x: f64, half_clearance: f64) -> f64 {
    // x − clamp(x, −c, c), the clamp by comparisons in the order of x86 maxsd / minsd, so the
    // result has the bits of `x.max(−c).min(c)` (signed zeros included) for every number x,
    // compiled to compare-and-select (on wasm32 f64::max/min are calls to a software fmax/fmin)
    let c = half_clearance;
    let above = if x > -c { x } else { -c };
    x - if above < c { above } else { c }
}

/// Derivative of [`dead_zone`] almost everywhere: 1 outside the clearance, 0 inside.
#[inline(always)]
pub fn dead_zone_slope(x: f64, half_clearance: f64) -> f64 {
    f64::from(u8::from(x.abs() > half_clearance))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dead_zone_has_the_three_cases_of_eq_9() {
        assert_eq!(dead_zone(5.0, 4.0), 1.0);
        assert_eq!(dead_zone(-5.5, 4.0), -1.5);
        assert_eq!(dead_zone(3.9, 4.0), 0.0);
        assert_eq!(dead_zone(-4.0, 4.0), 0.0);
        assert_eq!(dead_zone(0.3, 0.0), 0.3);
        assert_eq!(dead_zone_slope(4.5, 4.0), 1.0);
        assert_eq!(dead_zone_slope(-4.5, 4.0), 1.0);
        assert_eq!(dead_zone_slope(0.0, 4.0), 0.0);
    }
}
