//! The attractors of a set of rows numbered alike in a whole plane and in the merge of its
//! shards: catalogue attractors first, then the ones found, in row order.

use super::*;

/// A row's attractor by its motion and u range (what a CSV row says), and whether it is the
/// catalogue's attractor `i`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowAttractor {
    /// The catalogue attractor, if the row is on one.
    pub catalogue: Option<usize>,
    /// Its motion.
    pub motion: Motion,
    /// Its least u.
    pub u_min: f64,
    /// Its greatest u.
    pub u_max: f64,
}

impl RowAttractor {
    /// The row attractor of an outcome.
    pub fn of(outcome: &Outcome, catalogue: &[Attractor]) -> Self {
        match outcome {
            Outcome::Known(i) => {
                let a = &catalogue[*i];
                RowAttractor {
                    catalogue: Some(*i),
                    motion: a.motion,
                    u_min: a.u_min,
                    u_max: a.u_max,
                }
            }
            Outcome::Found(a) => RowAttractor {
                catalogue: None,
                motion: a.motion,
                u_min: a.u_min,
                u_max: a.u_max,
            },
        }
    }
}

/// One numbered attractor of a set of rows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Numbered {
    /// Its row attractor (a found one: its first row's).
    pub attractor: RowAttractor,
    /// Rows on it.
    pub count: usize,
}

/// Number the attractors of `rows` (in row order): catalogue attractor i is number i + 1
/// (all `catalogue_len` of them, whether any row is on it or not), then the found attractors
/// in the order of their first row, a found row joining the first earlier found attractor it
/// is the same as ([`same_attractor`]). Returns each row's number and the attractors with
/// their counts. The whole file and the merge of its shards number alike.
pub fn number_attractors(
    catalogue: &[RowAttractor],
    rows: &[RowAttractor],
) -> (Vec<usize>, Vec<Numbered>) {
    let mut list: Vec<Numbered> = catalogue
        .iter()
        .map(|a| Numbered {
            attractor: *a,
            count: 0,
        })
        .collect();
    let numbers = rows
        .iter()
        .map(|r| {
            let i = match r.catalogue {
                Some(i) => i,
                None => {
                    let k = (catalogue.len()..list.len()).find(|k| {
                        let a = list[*k].attractor;
                        same_attractor((a.motion, a.u_min, a.u_max), (r.motion, r.u_min, r.u_max))
                    });
                    k.unwrap_or_else(|| {
                        list.push(Numbered {
                            attractor: *r,
                            count: 0,
                        });
                        list.len() - 1
                    })
                }
            };
            list[i].count += 1;
            i + 1
        })
        .collect();
    (numbers, list)
}
