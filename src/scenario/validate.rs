//! Physical-range rules for a parsed scenario. Each violation names the field and the rule.

use super::{Block, Problem, RapierOverrides, Scenario, ToleranceOverrides};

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
    block(&mut out, "a", &s.a);
    block(&mut out, "b", &s.b);
    if s.a.constrained && s.b.constrained {
        out.fail("b.constrained", "cannot be true when a.constrained is: nothing would wear", "true".into());
    }
    if s.cycles < 1 {
        out.fail("cycles", "must be >= 1", s.cycles.to_string());
    }
    tolerances(&mut out, "tolerances.closed_form", &s.tolerances.closed_form);
    tolerances(&mut out, "tolerances.rapier", &s.tolerances.rapier);
    rapier(&mut out, &s.rapier);
    out.0
}

fn rapier(out: &mut Rules, r: &RapierOverrides) {
    for (name, value) in [
        ("rapier.timestep", r.timestep),
        ("rapier.stroke_duration", r.stroke_duration),
        ("rapier.block_mass", r.block_mass),
        ("rapier.platen_mass", r.platen_mass),
        ("rapier.contact_frequency", r.contact_frequency),
    ] {
        if let Some(v) = value {
            out.positive(name, v);
        }
    }
    if let Some(v) = r.jump_error_budget {
        out.non_negative("rapier.jump_error_budget", v);
    }
    if r.solver_iterations == Some(0) {
        out.fail("rapier.solver_iterations", "must be >= 1", "0".into());
    }
}

fn block(out: &mut Rules, side: &str, b: &Block) {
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
    for (name, value) in [
        ("load_fraction", t.load_fraction),
        ("height_difference", t.height_difference),
        ("time_constant", t.time_constant),
    ] {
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
    fn non_negative(&mut self, field: &str, v: f64) {
        if self.finite(field, v) && v < 0.0 {
            self.fail(field, "must be >= 0", v.to_string());
        }
    }
}
