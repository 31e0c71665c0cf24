//! Many map runs at once (a figure's members, a sweep's map members): each run's samples on the
//! same [`SampleSchedule`] as the map model, with runs interleaved [`LANES`] to a loop
//! ([`DimensionlessMap::advance_lanes`]) and spread over threads. Every run is bit-identical to
//! running it alone; only the wall time changes.

use super::dimensionless::{DimensionlessMap, MapState};
use crate::execute::pool;
use crate::trajectory::SampleSchedule;

pub use super::dimensionless::LANES;

/// Every run's states at its sample cycles (cycle 0, then as the map model samples: on the
/// schedule and at every clamp change), for `cycles` cycles each, on `threads` threads.
pub fn run_all(maps: &[DimensionlessMap], cycles: u64, threads: usize) -> Vec<Vec<MapState>> {
    let groups: Vec<&[DimensionlessMap]> = maps.chunks(LANES).collect();
    let never = || false;
    pool::map_in_order(threads, &groups, |group| run_group(group, cycles, &never).expect("never stopped"))
        .into_iter()
        .flatten()
        .collect()
}

/// Up to LANES runs in one interleaved loop: each run's states at its sample cycles, or `None` if
/// `stopped()` said so between two chunks of cycles.
pub fn run_group(
    maps: &[DimensionlessMap],
    cycles: u64,
    stopped: &dyn Fn() -> bool,
) -> Option<Vec<Vec<MapState>>> {
    assert!(!maps.is_empty() && maps.len() <= LANES);
    let schedule = SampleSchedule::default();
    let lane_maps: [&DimensionlessMap; LANES] = std::array::from_fn(|i| &maps[i.min(maps.len() - 1)]);
    let mut states: [MapState; LANES] = std::array::from_fn(|i| lane_maps[i].start());
    let mut samples: Vec<Vec<MapState>> = (0..maps.len()).map(|i| vec![states[i]]).collect();
    loop {
        let active: [bool; LANES] = std::array::from_fn(|i| i < maps.len() && states[i].cycle < cycles);
        if !active.contains(&true) {
            return Some(samples);
        }
        if stopped() {
            return None;
        }
        // Each lane's next sample is due where the map model would take it: the schedule's next
        // cycle after its last sample (the lanes share chunks up to the nearest one).
        let target: Vec<u64> = (0..LANES)
            .map(|i| samples.get(i).map_or(cycles, |s| schedule.next_after(s[s.len() - 1].cycle).min(cycles)))
            .collect();
        let chunk = (0..LANES).filter(|&i| active[i]).map(|i| target[i] - states[i].cycle).min().unwrap_or(0);
        let done = DimensionlessMap::advance_lanes(lane_maps, &mut states, active, chunk);
        for i in (0..LANES).filter(|&i| active[i]) {
            // A clamp change is sampled where it happens, as the map model does.
            if done[i] < chunk || states[i].cycle == target[i] {
                samples[i].push(states[i]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    /// The map model's sampling (without its crossing refinements), one run alone.
    fn alone(map: &DimensionlessMap, cycles: u64) -> Vec<MapState> {
        let schedule = SampleSchedule::default();
        let mut state = map.start();
        let mut out = vec![state];
        while state.cycle < cycles {
            let n = schedule.next_after(state.cycle).min(cycles) - state.cycle;
            map.advance(&mut state, n);
            out.push(state);
        }
        out
    }

    #[test]
    fn interleaved_runs_are_bit_identical_to_runs_alone() {
        // Seven runs (a full lane group and a partial one), with clamp changes at different cycles:
        // zero-wear runs lift off, steady-wear runs never do.
        let maps: Vec<DimensionlessMap> = [
            (0.90, 0.95),
            (0.30, 0.40),
            (0.85, 0.90),
            (0.45, 0.48),
            (0.50, 0.52),
            (0.10, 0.15),
            (0.94, 0.95),
        ]
        .iter()
        .enumerate()
        .map(|(k, &(mu_a, mu_b))| {
            let mut s = Scenario::table1();
            (s.blocks[0].friction, s.blocks[1].friction) = (mu_a, mu_b);
            s.rig.wear_rate_mm3_per_n_mm = 1e-4 * (1.0 + k as f64);
            DimensionlessMap::new(&s.params())
        })
        .collect();
        let cycles = 200_000;
        let together = run_all(&maps, cycles, 2);
        assert_eq!(together.len(), maps.len());
        for (i, map) in maps.iter().enumerate() {
            assert_eq!(together[i], alone(map, cycles), "run {i}");
        }
    }
}
