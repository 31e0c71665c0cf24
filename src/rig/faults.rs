//! Engine faults, injected into the rig only (never into the map) by `janus sensitivity` to show
//! which checks catch them. A scenario file cannot set them; the default is a correct engine.

/// What is wrong with the engine. Each flag is one named fault; the errors are relative.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EngineFaults {
    /// Rapier's default (soft) contacts instead of stiff ones (docs/rapier-settings.md).
    pub default_contact_softness: bool,
    /// Friction combined by `Average` instead of `Multiply` (slider friction 1).
    pub average_friction: bool,
    /// `friction_in_bias_pass` off: a block that should stick creeps.
    pub no_friction_in_bias_pass: bool,
    /// Wear applied through `set_shape` under contact recycling instead of re-inserting the
    /// collider (docs/engine-findings.md, finding 2).
    pub wear_through_set_shape: bool,
    /// Each block's wear computed from the other block's load (a faulty wear hook; N blocks:
    /// the next block's in list order).
    pub wear_from_other_load: bool,
    /// Every contact reported as carrying FT/N, whatever the heights: a contact solver that
    /// splits the load evenly instead of solving for it (issue 14's wrong split). Not in
    /// [`named`]: the N-block gate's own test (`tests/arrays.rs`).
    pub uniform_load_split: bool,
    /// avian: loads read as `ContactPair::total_normal_impulse_magnitude() / dt`, which counts
    /// every substep's accumulated impulse twice (docs/engine-findings.md, avian 1). Not in
    /// [`named`]: the conformance routine's own test (`tests/conformance.rs`).
    pub load_from_total_normal_impulse: bool,
    /// avian: each block moved back along x with the slider only, not to the origin, so a block
    /// that slips drifts behind by its slip every stroke (docs/engine-findings.md, avian 5). Not
    /// in [`named`]: the conformance routine's own test (`tests/conformance.rs`).
    pub blocks_left_behind: bool,
    /// The relative standard deviation of a seeded, normal factor that scales each block's
    /// measured load on every stroke: the per-stroke scatter of an engine with soft contacts,
    /// injected into a clean one (cycle jumping's own test, `tests/rapier.rs`). Not in [`named`].
    pub load_scatter: f64,
    /// The seed of `load_scatter`'s factors.
    pub load_scatter_seed: u64,
    /// Relative error in the friction coefficients the engine is given.
    pub friction_error: f64,
    /// Relative error in the normal springs' stiffness.
    pub normal_stiffness_error: f64,
}

/// The named faults, in report order: (name, the fault alone).
pub fn named() -> [(&'static str, EngineFaults); 5] {
    let none = EngineFaults::default();
    [
        ("default_contact_softness", EngineFaults { default_contact_softness: true, ..none }),
        ("friction_combined_by_average", EngineFaults { average_friction: true, ..none }),
        ("friction_in_bias_pass_off", EngineFaults { no_friction_in_bias_pass: true, ..none }),
        ("wear_through_set_shape", EngineFaults { wear_through_set_shape: true, ..none }),
        ("wear_from_the_other_blocks_load", EngineFaults { wear_from_other_load: true, ..none }),
    ]
}
