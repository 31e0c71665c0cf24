//! Physical-range rules for a parsed scenario. Each violation names the field and the rule.
//!
//! Valid fields can still combine into quantities the models cannot represent (a contact area of
//! 5e-324 makes Xs infinite; the map then meets a NaN). So once every field is in range, the
//! derived quantities the models compute with are checked too, each against the range named in
//! [`limits`], and a violation names the quantity, the fields it comes from and its value.

use super::{
    rapier_defaults, AvianOverrides, Block, BlockParams, Coupling, DrakeOverrides, MujocoOverrides, Problem,
    PybulletOverrides, Scenario, Side, SimulationOverrides, ToleranceOverrides,
};
use crate::outcome::ModelId;

/// The ranges the models are built for. Inside them every intermediate of the map, the closed
/// forms and the rig stays a finite f64 (the map's largest coefficient is Xs r <= 1e9, heights
/// stay below cycles Xs <= 1e15); outside them a run would be meaningless before it overflowed.
pub mod limits {
    /// Xs = K kN L / A (Eq. 10): height lost per cycle at full load and full slip, in units of
    /// FT/kN. Beyond 1e3 one cycle wears a thousand times the whole height scale.
    pub const MAX_WEAR_POTENTIAL: f64 = 1e3;
    /// The smallest non-zero Xs: a run's time scale is about 1/Xs cycles, and below this the
    /// closed forms' ln(...)/Xs overflows and the map's wear per cycle is subnormal (found by
    /// tests/fuzz.rs with contact_area 1e308). Xs = 0 (nothing wears) stays allowed.
    pub const MIN_WEAR_POTENTIAL: f64 = 1e-100;
    /// r = mu FT / (kL L): lateral spring deflection under the whole load, in strokes.
    pub const MAX_TRACTION_RATIO: f64 = 1e6;
    /// FT/kN [mm] for each block's kN: the height difference that moves the whole load.
    pub const HEIGHT_SCALE_MM: (f64, f64) = (1e-12, 1e12);
    /// kN_a / kN_b.
    pub const STIFFNESS_RATIO: (f64, f64) = (1e-6, 1e6);
    /// |o_a - o_b| in units of FT/kN.
    pub const MAX_OFFSET_IN_HEIGHT_SCALES: f64 = 1e6;
    /// Cycles of one run: exact in f64 and within reach (the map runs ~2e8 cycles/s here).
    pub const MAX_CYCLES: u64 = 1_000_000_000_000;
    /// Physics steps of one rapier stroke (stroke_duration / timestep) and of one settling.
    pub const MAX_STEPS: f64 = 1e7;
    /// avian's solver substeps per physics step: each costs a full solve, and past a few dozen
    /// they buy nothing at the rig's time step (docs/avian-settings.md).
    pub const MAX_SUBSTEPS: f64 = 256.0;
    /// MuJoCo's noslip iterations after each solve: each costs a pass over the contacts, and the
    /// rig's default of 10 already holds a sticking block to 2e-9 mm (docs/mujoco-settings.md).
    pub const MAX_NOSLIP_ITERATIONS: f64 = 1000.0;
    /// Bullet's solver iterations per step: each is a pass over every constraint, and its own
    /// default of 50 already solves the rig's few contacts (docs/pybullet-settings.md).
    pub const MAX_SOLVER_ITERATIONS: f64 = 10_000.0;
    /// MuJoCo's constraint impedances: mjMINIMP to mjMAXIMP.
    pub const MUJOCO_IMPEDANCE: (f64, f64) = (1e-4, 0.9999);
}

pub(super) fn problems(s: &Scenario) -> Vec<Problem> {
    let mut out = Rules::default();
    if s.name.is_empty() || !s.name.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
    {
        out.fail("name", "must be non-empty and use only A-Z a-z 0-9 _ - .", format!("{:?}", s.name));
    }
    let r = &s.rig;
    out.positive("rig.total_load", r.total_load_n);
    out.positive("rig.normal_stiffness", r.normal_stiffness_n_per_mm);
    out.positive("rig.lateral_stiffness", r.lateral_stiffness_n_per_mm);
    out.positive("rig.stroke", r.stroke_mm);
    out.positive("rig.contact_area", r.contact_area_mm2);
    out.non_negative("rig.wear_rate", r.wear_rate_mm3_per_n_mm);
    blocks(&mut out, s);
    let (cycles, field) = (s.cycles.count(), if s.cycles.settles() { "cycles.max" } else { "cycles" });
    if cycles < 1 {
        out.fail(field, "must be >= 1", cycles.to_string());
    }
    if cycles > limits::MAX_CYCLES {
        out.fail(field, &format!("must be <= {:e}", limits::MAX_CYCLES as f64), cycles.to_string());
    }
    for (model, block) in ModelId::with_tolerance_blocks() {
        if let Some(overrides) = s.tolerances.block(model) {
            tolerances(&mut out, &format!("tolerances.{block}"), overrides);
        }
    }
    rapier(&mut out, s);
    avian(&mut out, &s.avian);
    mujoco(&mut out, &s.mujoco);
    pybullet(&mut out, &s.pybullet);
    drake(&mut out, &s.drake);
    if out.0.is_empty() {
        derived(&mut out, s);
    }
    out.0
}

/// The derived quantities of a scenario whose fields are each in range, for every block.
fn derived(out: &mut Rules, s: &Scenario) {
    let p = s.params();
    let rig = &s.rig;
    let blocks: Vec<BlockParams> = s.blocks.iter().map(|b| BlockParams::of(rig, b)).collect();
    for (i, b) in blocks.iter().enumerate() {
        let label = if s.is_paper_pair() { Side::BOTH[i].label().to_string() } else { s.block_name(i) };
        let own = |f: &str| s.block_field(i, f);
        let xs = if b.constrained {
            0.0
        } else {
            b.wear_rate_mm3_per_n_mm * rig.normal_stiffness_n_per_mm * rig.stroke_mm / rig.contact_area_mm2
        };
        out.within(
            &format!("Xs of block {label} (Eq. 10: K kN L / A, from {} or rig.wear_rate, rig.normal_stiffness, rig.stroke, rig.contact_area)", own("wear_rate")),
            xs,
            (if xs == 0.0 { 0.0 } else { limits::MIN_WEAR_POTENTIAL }, limits::MAX_WEAR_POTENTIAL),
        );
        out.within(
            &format!("r of block {label} (mu FT / (kL L), from {}, rig.total_load, {} or rig.lateral_stiffness, rig.stroke)", own("friction"), own("lateral_stiffness")),
            b.friction * rig.total_load_n / (b.lateral_stiffness_n_per_mm * rig.stroke_mm),
            (0.0, limits::MAX_TRACTION_RATIO),
        );
        out.within(
            &format!(
                "FT/kN of block {label} in mm (rig.total_load over {} or rig.normal_stiffness)",
                own("normal_stiffness")
            ),
            rig.total_load_n / b.normal_stiffness_n_per_mm,
            limits::HEIGHT_SCALE_MM,
        );
    }
    let fold = |f: fn(&BlockParams) -> f64, pick: fn(f64, f64) -> f64, start: f64| {
        blocks.iter().map(f).fold(start, pick)
    };
    let (stiffest, softest) = (
        fold(|b| b.normal_stiffness_n_per_mm, f64::max, 0.0),
        fold(|b| b.normal_stiffness_n_per_mm, f64::min, f64::INFINITY),
    );
    let (highest, lowest) =
        (fold(|b| b.height_offset_mm, f64::max, f64::MIN), fold(|b| b.height_offset_mm, f64::min, f64::MAX));
    if s.is_paper_pair() {
        let [a, b] = p.blocks;
        out.within(
            "kN_a / kN_b (a.normal_stiffness over b.normal_stiffness, or the rig's)",
            a.normal_stiffness_n_per_mm / b.normal_stiffness_n_per_mm,
            limits::STIFFNESS_RATIO,
        );
        out.within(
            "|o_a - o_b| kN / FT (a.height_offset - b.height_offset in units of FT/kN)",
            (a.height_offset_mm - b.height_offset_mm).abs() / p.height_scale_mm(),
            (0.0, limits::MAX_OFFSET_IN_HEIGHT_SCALES),
        );
    } else {
        out.within(
            "the stiffest block's kN over the softest's (blocks[*].normal_stiffness, or the rig's)",
            stiffest / softest,
            (1.0, limits::STIFFNESS_RATIO.1),
        );
        out.within(
            "the spread of the offsets in units of FT/kN (blocks[*].height_offset)",
            (highest - lowest) / p.height_scale_mm(),
            (0.0, limits::MAX_OFFSET_IN_HEIGHT_SCALES),
        );
    }
    let r = s.simulation_settings();
    let stroke_steps = r.stroke_duration.unwrap_or(rapier_defaults::STROKE_DURATION_S)
        / r.timestep.unwrap_or(rapier_defaults::TIMESTEP_S);
    out.within(
        "physics steps per stroke (simulation.stroke_duration / simulation.timestep)",
        stroke_steps,
        (0.0, limits::MAX_STEPS),
    );
    let settle_steps = r.settle_steps.unwrap_or(rapier_defaults::SETTLE_STEPS) as f64;
    out.within("simulation.settle_steps", settle_steps, (0.0, limits::MAX_STEPS));
}

/// The physical settings, in `simulation:` or (as files gave them before it existed) in
/// `rapier:`, but not in both.
fn simulation(out: &mut Rules, block: &str, p: &SimulationOverrides) {
    let field = |key: &str| format!("{block}.{key}");
    out.positive_where_set(&[
        (field("timestep").as_str(), p.timestep),
        (field("stroke_duration").as_str(), p.stroke_duration),
        (field("block_mass").as_str(), p.block_mass),
        (field("platen_mass").as_str(), p.platen_mass),
    ]);
    if let Some(v) = p.jump_error_budget {
        out.non_negative(&field("jump_error_budget"), v);
    }
}

fn rapier(out: &mut Rules, s: &Scenario) {
    let (new, old) = (&s.simulation, s.rapier.physical());
    simulation(out, "simulation", new);
    simulation(out, "rapier", &old);
    for ((key, in_new), (_, in_old)) in new.set_keys().into_iter().zip(old.set_keys()) {
        if in_new && in_old {
            out.fail(
                &format!("rapier.{key}"),
                &format!(
                    "is also set as simulation.{key}: set it once, in simulation: (every engine reads it)"
                ),
                "both".into(),
            );
        }
    }
    out.positive_where_set(&[("rapier.contact_frequency", s.rapier.contact_frequency)]);
    if s.rapier.solver_iterations == Some(0) {
        out.fail("rapier.solver_iterations", "must be >= 1", "0".into());
    }
}

fn avian(out: &mut Rules, a: &AvianOverrides) {
    if let Some(substeps) = a.substeps {
        out.within("avian.substeps", f64::from(substeps), (1.0, limits::MAX_SUBSTEPS));
    }
    out.positive_where_set(&[
        ("avian.contact_frequency", a.contact_frequency),
        ("avian.contact_damping_ratio", a.contact_damping_ratio),
    ]);
}

fn mujoco(out: &mut Rules, m: &MujocoOverrides) {
    if let Some(substeps) = m.substeps {
        out.within("mujoco.substeps", f64::from(substeps), (1.0, limits::MAX_SUBSTEPS));
    }
    if let Some(iterations) = m.noslip_iterations {
        out.within("mujoco.noslip_iterations", f64::from(iterations), (0.0, limits::MAX_NOSLIP_ITERATIONS));
    }
    out.positive_where_set(&[
        ("mujoco.impratio", m.impratio),
        ("mujoco.contact_time_constant", m.contact_time_constant),
        ("mujoco.contact_damping_ratio", m.contact_damping_ratio),
        ("mujoco.contact_impedance_width", m.contact_impedance_width),
    ]);
    // MuJoCo keeps every impedance within [mjMINIMP, mjMAXIMP] (mjmodel.h): outside it a value
    // would not be the one run.
    for (name, value) in [
        ("mujoco.contact_impedance_at_touch", m.contact_impedance_at_touch),
        ("mujoco.contact_impedance_deep", m.contact_impedance_deep),
    ] {
        if let Some(v) = value {
            out.within(name, v, limits::MUJOCO_IMPEDANCE);
        }
    }
}

fn pybullet(out: &mut Rules, p: &PybulletOverrides) {
    if let Some(substeps) = p.substeps {
        out.within("pybullet.substeps", f64::from(substeps), (1.0, limits::MAX_SUBSTEPS));
    }
    if let Some(iterations) = p.solver_iterations {
        out.within("pybullet.solver_iterations", f64::from(iterations), (1.0, limits::MAX_SOLVER_ITERATIONS));
    }
    for (name, value) in [("pybullet.contact_erp", p.contact_erp), ("pybullet.friction_erp", p.friction_erp)]
    {
        if let Some(v) = value {
            out.within(name, v, (0.0, 1.0));
        }
    }
    out.positive_where_set(&[
        ("pybullet.contact_stiffness", p.contact_stiffness),
        ("pybullet.contact_damping", p.contact_damping),
    ]);
    // Bullet takes a soft contact only from both values (changeDynamics ignores one alone).
    match (p.contact_stiffness, p.contact_damping) {
        (Some(_), None) => {
            out.fail("pybullet.contact_damping", "must be set with contact_stiffness", "unset".into())
        }
        (None, Some(_)) => {
            out.fail("pybullet.contact_stiffness", "must be set with contact_damping", "unset".into())
        }
        _ => {}
    }
}

fn drake(out: &mut Rules, d: &DrakeOverrides) {
    if let Some(substeps) = d.substeps {
        out.within("drake.substeps", f64::from(substeps), (1.0, limits::MAX_SUBSTEPS));
    }
    if let Some(beta) = d.near_rigid_threshold {
        out.within("drake.near_rigid_threshold", beta, (0.0, 1.0));
    }
    out.positive_where_set(&[
        ("drake.dissipation_s_per_mm", d.dissipation_s_per_mm),
        ("drake.relaxation_time_s", d.relaxation_time_s),
        ("drake.hydroelastic_modulus_n_per_mm2", d.hydroelastic_modulus_n_per_mm2),
        ("drake.stiction_tolerance_mm_per_s", d.stiction_tolerance_mm_per_s),
    ]);
}

/// The list of blocks (2 to 64, unique names) and how they are coupled.
fn blocks(out: &mut Rules, s: &Scenario) {
    let n = s.blocks.len();
    if !(MIN_BLOCKS..=MAX_BLOCKS).contains(&n) {
        out.fail("blocks", &format!("must list {MIN_BLOCKS} to {MAX_BLOCKS} blocks"), n.to_string());
    }
    for (i, b) in s.blocks.iter().enumerate() {
        block(out, &|field| s.block_field(i, field), b);
    }
    let mut names: Vec<(String, usize)> = (0..n).map(|i| (s.block_name(i), i)).collect();
    names.sort();
    for pair in names.windows(2).filter(|w| w[0].0 == w[1].0) {
        out.fail(
            &s.block_field(pair[1].1, "name"),
            &format!("must be unique: blocks[{}] has it too", pair[0].1),
            format!("{:?}", pair[1].0),
        );
    }
    if n > 0 && s.blocks.iter().all(|b| b.constrained) {
        out.fail(
            &s.block_field(n - 1, "constrained"),
            "cannot be true for every block: nothing would wear",
            "true".into(),
        );
    }
    if let Coupling::Tilting { rotational_stiffness_n_mm_per_rad: k } = s.coupling {
        out.non_negative("coupling.rotational_stiffness", k);
        let positions = s.block_positions_mm();
        let (left, right) = (positions.iter().any(|&d| d <= 0.0), positions.iter().any(|&d| d >= 0.0));
        if k == 0.0 && !(left && right) {
            out.fail(
                "blocks[*].position",
                "on a free hinge (rotational_stiffness: 0.0) must not put every block on one side of the load point (position 0): no moment balance exists",
                format!("{positions:?}"),
            );
        }
    }
    if let Some(chain) = s.chain {
        out.positive("chain.stiffness", chain.stiffness_n_per_mm);
    }
}

/// Fewest and most blocks in a scenario.
pub const MIN_BLOCKS: usize = 2;
pub const MAX_BLOCKS: usize = 64;

/// One block's fields; `field(name)` is how errors name them (`a.friction`, `blocks[3].friction`).
fn block(out: &mut Rules, field: &dyn Fn(&str) -> String, b: &Block) {
    if let Some(name) = &b.name {
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
        {
            out.fail(&field("name"), "must be non-empty and use only A-Z a-z 0-9 _ - .", format!("{name:?}"));
        }
    }
    if let Some(d) = b.position_mm {
        out.finite(&field("position"), d);
    }
    let side = field("");
    let side = side.trim_end_matches('.');
    out.non_negative(&format!("{side}.friction"), b.friction);
    if let Some(k) = b.normal_stiffness_n_per_mm {
        out.positive(&format!("{side}.normal_stiffness"), k);
    }
    if let Some(k) = b.lateral_stiffness_n_per_mm {
        out.positive(&format!("{side}.lateral_stiffness"), k);
    }
    if let Some(k) = b.wear_rate_mm3_per_n_mm {
        out.non_negative(&format!("{side}.wear_rate"), k);
    }
    out.finite(&format!("{side}.height_offset"), b.height_offset_mm);
}

fn tolerances(out: &mut Rules, prefix: &str, t: &ToleranceOverrides) {
    for (name, value) in t.values() {
        if let Some(v) = value {
            out.positive(&format!("{prefix}.{name}"), v);
        }
    }
}

#[derive(Default)]
struct Rules(Vec<Problem>);

impl Rules {
    fn fail(&mut self, field: &str, rule: &str, got: String) {
        self.0.push(Problem { field: field.into(), rule: rule.into(), got });
    }
    fn finite(&mut self, field: &str, v: f64) -> bool {
        if !v.is_finite() {
            self.fail(field, "must be a finite number", v.to_string());
        }
        v.is_finite()
    }
    fn positive(&mut self, field: &str, v: f64) {
        if self.finite(field, v) && v <= 0.0 {
            self.fail(field, "must be > 0", v.to_string());
        }
    }
    /// A derived quantity: finite and within [low, high].
    fn within(&mut self, quantity: &str, v: f64, (low, high): (f64, f64)) {
        if !(v.is_finite() && (low..=high).contains(&v)) {
            self.fail(quantity, &format!("must be within [{low:e}, {high:e}]"), format!("{v:e}"));
        }
    }
    /// [`Rules::positive`] on each of `fields` that the scenario sets.
    fn positive_where_set(&mut self, fields: &[(&str, Option<f64>)]) {
        for &(field, value) in fields {
            if let Some(v) = value {
                self.positive(field, v);
            }
        }
    }
    fn non_negative(&mut self, field: &str, v: f64) {
        if self.finite(field, v) && v < 0.0 {
            self.fail(field, "must be >= 0", v.to_string());
        }
    }
}
