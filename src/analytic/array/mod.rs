//! N blocks on one platen (`../shared/paper/COUPLINGS.md`, derived and checked in
//! docs/couplings.md): each coupling's load solve ([`load`]) and slip solve ([`slip`]) in one
//! place, the per-cycle map they make ([`map`]), and the closed forms of the rigid platen
//! ([`steady`]). The two-block model (`dimensional`, `dimensionless`) is the N = 2 rigid case:
//! the same per-block parameters ([`BlockParams`]) and the same loads and slips (tests).

pub mod load;
pub mod macro_steps;
pub mod map;
pub mod run;
pub mod slip;
pub mod steady;

pub use crate::scenario::default_positions_mm;
use crate::scenario::{BlockParams, Coupling, Params, Scenario};

/// How the platen carries the load (COUPLINGS.md, couplings 1 and 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Platen {
    /// Translates only (the paper's): every block in contact sees the same platen position.
    Rigid,
    /// Also tilts about the sliding axis through the load point, against a torsional spring
    /// [N mm/rad]; 0 is a free hinge (a whiffletree).
    Tilting { rotational_stiffness_n_mm_per_rad: f64 },
}

/// The blocks and how they are coupled: the rig of an N-block scenario in physical units.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockArray {
    /// FT [N].
    pub total_load_n: f64,
    /// L [mm].
    pub stroke_mm: f64,
    /// A [mm^2], each block's.
    pub contact_area_mm2: f64,
    /// The rig's kN: the reference of the dimensionless heights H = kN h / FT (Eq. 9).
    pub reference_normal_stiffness_n_per_mm: f64,
    pub blocks: Vec<BlockParams>,
    /// Each block's offset across the sliding direction from the load point [mm] (d_i).
    pub positions_mm: Vec<f64>,
    pub platen: Platen,
    /// k_c [N/mm]: lateral springs between neighbours in list order (coupling 3), if any.
    pub chain_stiffness_n_per_mm: Option<f64>,
}

/// What happens in one stroke that starts from given worn heights, per block.
#[derive(Debug, Clone, PartialEq)]
pub struct Stroke {
    /// FN [N].
    pub load_n: Vec<f64>,
    /// S [mm].
    pub slip_mm: Vec<f64>,
    /// dh = K FN S / A [mm] (Eq. 3).
    pub wear_mm: Vec<f64>,
}

impl BlockArray {
    /// The two-block rig of `params` on the paper's rigid platen, uncoupled laterally, at the
    /// default positions.
    pub fn of_pair(params: &Params) -> BlockArray {
        BlockArray {
            total_load_n: params.total_load_n,
            stroke_mm: params.stroke_mm,
            contact_area_mm2: params.contact_area_mm2,
            reference_normal_stiffness_n_per_mm: params.reference_normal_stiffness_n_per_mm,
            blocks: params.blocks.to_vec(),
            positions_mm: default_positions_mm(2, params.contact_area_mm2),
            platen: Platen::Rigid,
            chain_stiffness_n_per_mm: None,
        }
    }

    /// The rig of any scenario: its blocks with their overrides, positions and couplings.
    pub fn from_scenario(s: &Scenario) -> BlockArray {
        let rig = &s.rig;
        BlockArray {
            total_load_n: rig.total_load_n,
            stroke_mm: rig.stroke_mm,
            contact_area_mm2: rig.contact_area_mm2,
            reference_normal_stiffness_n_per_mm: rig.normal_stiffness_n_per_mm,
            blocks: s.blocks.iter().map(|b| BlockParams::of(rig, b)).collect(),
            positions_mm: s.block_positions_mm(),
            platen: match s.coupling {
                Coupling::Rigid => Platen::Rigid,
                Coupling::Tilting { rotational_stiffness_n_mm_per_rad } => {
                    Platen::Tilting { rotational_stiffness_n_mm_per_rad }
                }
            },
            chain_stiffness_n_per_mm: s.chain.map(|c| c.stiffness_n_per_mm),
        }
    }

    /// Whether lateral chain springs join the blocks (a stiffness above zero).
    pub fn is_chained(&self) -> bool {
        self.chain_stiffness_n_per_mm.is_some_and(|k| k > 0.0)
    }

    /// The paper's coupling: the rigid platen, no chain. Its closed forms exist (`steady`) and
    /// its map runs in place (`map`).
    pub fn is_rigid_and_uncoupled(&self) -> bool {
        self.platen == Platen::Rigid && !self.is_chained()
    }

    pub fn len(&self) -> usize {
        self.blocks.len()
    }

    pub fn is_empty(&self) -> bool {
        self.blocks.is_empty()
    }

    /// What a stroke's values are divided by in a sample.
    pub fn sample_scales(&self) -> crate::trajectory::SampleScales {
        crate::trajectory::SampleScales {
            height_scale_mm: self.height_scale_mm(),
            total_load_n: self.total_load_n,
            stroke_mm: self.stroke_mm,
        }
    }

    /// FT/kN [mm]: the height scale of H (Eq. 9).
    pub fn height_scale_mm(&self) -> f64 {
        self.total_load_n / self.reference_normal_stiffness_n_per_mm
    }

    /// Eqs. 1-5 for every block from worn heights h_i [mm]: the coupling's loads, then its slips,
    /// then Archard wear. A constrained block neither slips nor wears.
    pub fn stroke(&self, worn_mm: &[f64]) -> Stroke {
        let load_n = load::split(self, worn_mm).load_n;
        let slip_mm = slip::slips(self, &load_n);
        let wear_mm = self
            .blocks
            .iter()
            .zip(load_n.iter().zip(&slip_mm))
            .map(|(b, (&load, &slip))| b.wear_rate_mm3_per_n_mm * load * slip / self.contact_area_mm2)
            .collect();
        Stroke { load_n, slip_mm, wear_mm }
    }
}
