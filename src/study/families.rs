//! Solution families and power envelopes (thesis §5.1.1 Fig 29, §5.2.2 Figs 33–34;
//! docs/model.md#families-and-envelopes).
//!
//! * **Families**: converged feasible minima within `0.02` of each other in
//!   every scaled variable belong together (single linkage: the transitive
//!   closure of that relation). A family is reported by its lowest-cost member;
//!   families are numbered from 1 in order of that cost.
//! * **Envelopes**: all distinct local minima whose cost is within 1, 3 and 5 %
//!   of the global minimum, with the range of every variable over them.

use serde::{Deserialize, Serialize};

use super::multistart::max_distance;

/// Single-linkage tolerance of docs/model.md#families-and-envelopes (scaled units).
pub const FAMILY_TOLERANCE: f64 = 0.02;

/// Surplus-cost levels of the envelopes (fractions of the global minimum).
pub const ENVELOPE_LEVELS: [f64; 3] = [0.01, 0.03, 0.05];

/// A family of solutions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Family {
    /// Family number, from 1 (lowest cost).
    pub id: usize,
    /// Indices of its members in the input slice, lowest cost first.
    pub members: Vec<usize>,
    /// Index of its lowest-cost member.
    pub best: usize,
}

/// Cluster points (`scaled[i]`, cost `cost[i]`) into families by single
/// linkage at `tolerance`; returns the families and each point's family id.
pub fn cluster(scaled: &[Vec<f64>], cost: &[f64], tolerance: f64) -> (Vec<Family>, Vec<usize>) {
    let n = scaled.len();
    // Union–find over the "closer than tolerance in every variable" graph.
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for i in 0..n {
        for j in i + 1..n {
            if max_distance(&scaled[i], &scaled[j]) <= tolerance {
                let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                if a != b {
                    parent[a.max(b)] = a.min(b);
                }
            }
        }
    }
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut group_of_root: Vec<Option<usize>> = vec![None; n];
    for i in 0..n {
        let r = root(&mut parent, i);
        let g = *group_of_root[r].get_or_insert_with(|| {
            groups.push(Vec::new());
            groups.len() - 1
        });
        groups[g].push(i);
    }
    let by_cost = |a: &usize, b: &usize| cost[*a].total_cmp(&cost[*b]).then(a.cmp(b));
    for g in &mut groups {
        g.sort_by(by_cost);
    }
    groups.sort_by(|a, b| by_cost(&a[0], &b[0]));
    let mut family_of = vec![0; n];
    let families = groups
        .into_iter()
        .enumerate()
        .map(|(k, members)| {
            for &m in &members {
                family_of[m] = k + 1;
            }
            Family {
                id: k + 1,
                best: members[0],
                members,
            }
        })
        .collect();
    (families, family_of)
}

/// The envelope of all minima within one surplus level of the global minimum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Envelope {
    /// Surplus as a percentage (1, 3, 5).
    pub surplus_percent: f64,
    /// Cost limit `(1 + surplus) × global minimum`.
    pub cost_limit: f64,
    /// Indices of the minima inside, lowest cost first.
    pub members: Vec<usize>,
    /// Per variable `(min, max)` over the members, in the caller's variable order.
    pub ranges: Vec<(f64, f64)>,
}

/// Envelopes at [`ENVELOPE_LEVELS`] for points with physical variable values
/// `values[i]` and costs `cost[i]`. Empty when there are no points.
pub fn envelopes(values: &[Vec<f64>], cost: &[f64]) -> Vec<Envelope> {
    let Some(global) = cost
        .iter()
        .copied()
        .filter(|c| c.is_finite())
        .reduce(f64::min)
    else {
        return Vec::new();
    };
    let mut order: Vec<usize> = (0..cost.len()).collect();
    order.sort_by(|a, b| cost[*a].total_cmp(&cost[*b]).then(a.cmp(b)));
    ENVELOPE_LEVELS
        .iter()
        .map(|&level| {
            // Positive costs: the limit is above the minimum; the comparison
            // uses the magnitude so a negative global minimum still works.
            let limit = global + level * global.abs();
            let members: Vec<usize> = order
                .iter()
                .copied()
                .filter(|&i| cost[i] <= limit)
                .collect();
            let dims = values.first().map_or(0, Vec::len);
            let ranges = (0..dims)
                .map(|d| {
                    members
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &i| {
                            (lo.min(values[i][d]), hi.max(values[i][d]))
                        })
                })
                .collect();
            Envelope {
                surplus_percent: level * 100.0,
                cost_limit: limit,
                members,
                ranges,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn single_linkage_chains_and_orders_by_cost() {
        // 0–1–2 chain within 0.02 steps (0 and 2 are 0.03 apart), 3 far away.
        let pts = vec![
            vec![0.10, 0.5],
            vec![0.115, 0.5],
            vec![0.13, 0.5],
            vec![0.80, 0.2],
        ];
        let cost = vec![5.0, 4.0, 6.0, 3.0];
        let (families, of) = cluster(&pts, &cost, FAMILY_TOLERANCE);
        assert_eq!(families.len(), 2);
        assert_eq!(families[0].members, vec![3]);
        assert_eq!(families[1].members, vec![1, 0, 2]);
        assert_eq!(families[1].best, 1);
        assert_eq!(of, vec![2, 2, 2, 1]);
    }

    #[test]
    fn every_variable_must_be_close() {
        let pts = vec![vec![0.1, 0.1], vec![0.11, 0.2]];
        let (families, _) = cluster(&pts, &[1.0, 2.0], FAMILY_TOLERANCE);
        assert_eq!(families.len(), 2);
    }

    #[test]
    fn envelopes_hold_the_minima_within_each_surplus() {
        let values = vec![
            vec![10.0, 1.0],
            vec![12.0, 0.5],
            vec![9.0, 0.9],
            vec![20.0, 0.0],
        ];
        let cost = vec![100.0, 100.9, 102.5, 104.9];
        let env = envelopes(&values, &cost);
        assert_eq!(env.len(), 3);
        assert_eq!(env[0].members, vec![0, 1]);
        assert_eq!(env[1].members, vec![0, 1, 2]);
        assert_eq!(env[2].members, vec![0, 1, 2, 3]);
        assert_eq!(env[1].ranges[0], (9.0, 12.0));
        assert_eq!(env[2].ranges[1], (0.0, 1.0));
    }
}
