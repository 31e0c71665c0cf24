//! The human-readable table printed by `janus validate`.

use super::Export;
use crate::compare::{ScenarioResult, SettleEstimate, Verdict};
use crate::outcome::{Approach, Outcome, Termination};
use std::io::{self, Write};

pub struct Table;

impl Export for Table {
    fn export(&self, results: &[ScenarioResult], out: &mut dyn Write) -> io::Result<()> {
        for r in results {
            scenario(r, out)?;
        }
        Ok(())
    }
}

fn number(x: Option<f64>, decimals: usize) -> String {
    x.map_or("-".into(), |v| format!("{v:.decimals$}"))
}

fn count(c: Option<usize>) -> String {
    c.map_or("-".into(), |c| c.to_string())
}

/// An N-block model's row, then one row per block.
fn blocks(o: &Outcome, model: &str, out: &mut dyn Write) -> io::Result<()> {
    writeln!(
        out,
        "  {:<12} {:<14} {:>9} {:>9} {:>9} {:>16} {:>12}",
        model,
        o.regime.to_string(),
        count(o.carrying_blocks),
        count(o.wearing_blocks),
        count(o.carrying_bound),
        number(o.time_constant_cycles, 1),
        o.cycles.map_or("n->inf".into(), |c| c.to_string()),
    )?;
    if o.blocks.is_empty() {
        return Ok(());
    }
    writeln!(
        out,
        "  {:<12} {:<10} {:>10} {:>12} {:>14} {:>9} {:>10}",
        "", "block", "FN/FT", "H", "dH per cycle", "sticking", "lift-off"
    )?;
    for b in &o.blocks {
        writeln!(
            out,
            "  {:<12} {:<10} {:>10} {:>12} {:>14} {:>9} {:>10}",
            "",
            b.name,
            number(b.final_load_fraction, 6),
            number(b.final_height, 6),
            b.final_wear_per_cycle.map_or("-".into(), |w| format!("{w:.3e}")),
            b.sticking.map_or("-", |s| if s { "yes" } else { "no" }),
            b.lift_off_cycle.map_or("-".into(), |c| c.to_string()),
        )?;
    }
    Ok(())
}

fn scenario(r: &ScenarioResult, out: &mut dyn Write) -> io::Result<()> {
    let s = &r.scenario.scenario;
    writeln!(out, "{} ({})", s.name, r.scenario.origin)?;
    if !s.description.is_empty() {
        writeln!(out, "  {}", s.description)?;
    }
    let pair = s.is_paper_pair();
    if pair {
        writeln!(
            out,
            "  {:<12} {:<12} {:>12} {:>14} {:>16} {:>10} {:>12}",
            "model", "regime", "final dH", "final FN_a/FT", "time constant", "runaway", "cycles"
        )?;
    } else {
        writeln!(
            out,
            "  {:<12} {:<14} {:>9} {:>9} {:>9} {:>16} {:>12}",
            "model", "regime", "carrying", "wearing", "bound", "time constant", "cycles"
        )?;
    }
    for run in &r.runs {
        let o: &Outcome = &run.outcome;
        if !pair {
            blocks(o, run.model.name(), out)?;
        } else {
            writeln!(
                out,
                "  {:<12} {:<12} {:>12} {:>14} {:>16} {:>10} {:>12}",
                run.model.name(),
                o.regime.to_string(),
                number(o.final_height_difference, 6),
                number(o.final_load_fraction_a, 6),
                number(o.time_constant_cycles, 1),
                o.runaway_cycles.map_or("-".into(), |c| c.to_string()),
                o.cycles.map_or("n->inf".into(), |c| c.to_string()),
            )?;
        }
        if o.termination == Termination::Interrupted {
            writeln!(
                out,
                "  {:<12} stopped by a signal (Ctrl-C, SIGTERM, SIGHUP) at cycle {}",
                "",
                o.cycles.unwrap_or(0)
            )?;
        }
        if let (Some(stability), Some(growth)) = (o.stability, o.growth_rate_per_cycle) {
            writeln!(
                out,
                "  {:<12} steady state {stability}: a small dH perturbation changes by {growth:+.2e} per cycle",
                ""
            )?;
        }
        match (o.approach, o.algebraic_rate_per_cycle) {
            (Some(Approach::Algebraic), Some(g)) => writeln!(
                out,
                "  {:<12} on the criterion: reached algebraically, |dH - dH*| = e0 / (1 + G e0 n) with G = {g:.3e} per cycle",
                ""
            )?,
            (Some(Approach::Algebraic), None) => writeln!(
                out,
                "  {:<12} approach algebraic: the distance left falls as a power of the cycle count, not geometrically",
                ""
            )?,
            _ => {}
        }
        if let Some(growth) = o.spread_growth_per_cycle {
            writeln!(
                out,
                "  {:<12} unbounded: the height spread grows by {growth:.3e} per cycle (no time constant)",
                ""
            )?;
        }
        if let Some(more) = o.more_cycles_needed {
            writeln!(out, "  {:<12} not settled: about {more} more cycles needed", "")?;
        }
        if let Some(m) = &o.macro_steps {
            writeln!(
                out,
                "  {:<12} {} steps for {} cycles ({} macro steps, {} exact cycles), estimated error {:.1e} in dH",
                "",
                m.steps(),
                o.cycles.unwrap_or(0),
                m.macro_steps,
                m.exact_cycles,
                m.estimated_error,
            )?;
        }
        if let Some(st) = &o.statistics {
            writeln!(
                out,
                "  {:<12} {} strokes simulated for {} cycles ({} physics steps), estimated jump error {:.1e} in dH \
                 ({:.1e} systematic, {:.1e} statistical), per-stroke wear scatter {:.1e}{}",
                "",
                st.strokes_simulated,
                o.cycles.unwrap_or(0),
                st.physics_steps,
                st.estimated_jump_error,
                st.systematic_jump_error,
                st.statistical_jump_error,
                st.relative_wear_scatter,
                o.engine_version.as_ref().map_or(String::new(), |v| format!(", on {v}")),
            )?;
        }
    }
    if let Some(f) = &r.failure {
        writeln!(out, "  SIMULATION FAILED: {f}")?;
    }
    for note in &r.notes {
        writeln!(out, "  note: {note}")?;
    }
    let width = r.checks.iter().map(|c| c.name.len()).max().unwrap_or(0).max(40);
    writeln!(out, "  {:<width$} {:>14} {:>14} {:>12}  result", "check", "expected", "actual", "tolerance")?;
    for c in &r.checks {
        writeln!(
            out,
            "  {:<width$} {:>14} {:>14} {:>12}  {}",
            c.name,
            c.expected.to_string(),
            c.actual.to_string(),
            format!("{}{}", c.tolerance, if c.loosened { "*" } else { "" }),
            match (c.pass, c.recorded, c.unresolved.is_some()) {
                (false, _, _) if c.reference_unsettled => "unsettled",
                (true, _, true) => "n/a (limit)",
                (false, _, true) => "UNRESOLVED",
                (true, false, false) => "pass",
                (false, false, false) => "FAIL",
                (true, true, false) => "pass (recorded)",
                (false, true, false) => "FAIL (recorded)",
            }
        )?;
        if let Some(u) = &c.unresolved {
            writeln!(out, "  {:<width$} (no value: {})", "", u.reason)?;
        }
        if let Some(cycle) = c.at_cycle {
            writeln!(out, "  {:<width$} (worst at cycle {cycle})", "")?;
        }
        if let Some(reason) = c.reason.as_deref().filter(|_| c.loosened) {
            writeln!(out, "  {:<width$} * loosened by the scenario: {reason}", "")?;
        }
    }
    let recorded = r.checks.iter().filter(|c| c.recorded).count();
    if recorded > 0 {
        writeln!(
            out,
            "  replayed: {} checks re-derived from the recorded samples and scenario; {recorded} \
             (recorded) taken as the engine measured them",
            r.checks.len() - recorded
        )?;
    }
    let passed = r.checks.iter().filter(|c| c.pass).count();
    let verdict = match r.verdict {
        Verdict::Agree => "agree",
        Verdict::Disagree => "DISAGREE",
        Verdict::SimulationFailed => "SIMULATION FAILED",
        Verdict::Interrupted => "INTERRUPTED",
        Verdict::Unsettled => "UNSETTLED",
        Verdict::ExpectedFailure => "expected failure (a named finding, see the notes)",
    };
    if let Some(u) = r.unsettled {
        let needed = match (u.cycles_needed, u.estimate) {
            (Some(n), SettleEstimate::ObservedDecay) => format!("about {n} cycles (from its observed decay)"),
            (Some(n), _) => format!("at least {n} cycles (linearised at the closed forms' terminal state)"),
            (None, _) => "more cycles than can be estimated yet".to_string(),
        };
        writeln!(
            out,
            "  unsettled: the map had not settled after {} cycles and would need {needed}; the checks \
             compare against a reference that had not finished (run longer, or cycles: Settle(max: N))",
            u.cycles_run
        )?;
    }
    writeln!(out, "  verdict: {verdict} ({passed} of {} checks pass)\n", r.checks.len())
}
