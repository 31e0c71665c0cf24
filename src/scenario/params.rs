//! Resolved physical parameters of one scenario: per-block overrides applied, units in names.

use super::{Block, Rig, Scenario};

/// Which block.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    A,
    B,
}

impl Side {
    pub const BOTH: [Side; 2] = [Side::A, Side::B];

    pub fn index(self) -> usize {
        self as usize
    }
    pub fn other(self) -> Side {
        match self {
            Side::A => Side::B,
            Side::B => Side::A,
        }
    }
    pub fn label(self) -> &'static str {
        match self {
            Side::A => "a",
            Side::B => "b",
        }
    }
}

/// One block's parameters after overrides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockParams {
    pub friction: f64,
    pub normal_stiffness_n_per_mm: f64,
    pub lateral_stiffness_n_per_mm: f64,
    pub wear_rate_mm3_per_n_mm: f64,
    pub height_offset_mm: f64,
    /// Never slips, never wears (paper Sect. 2.4).
    pub constrained: bool,
}

/// The whole system's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    pub total_load_n: f64,
    pub stroke_mm: f64,
    pub contact_area_mm2: f64,
    /// The rig's kN: the reference of the dimensionless heights H = kN h / FT (Eq. 9).
    pub reference_normal_stiffness_n_per_mm: f64,
    pub blocks: [BlockParams; 2],
}

impl BlockParams {
    /// A block's parameters: its overrides, else the rig's.
    pub fn of(rig: &Rig, b: &Block) -> BlockParams {
        BlockParams {
            friction: b.friction,
            normal_stiffness_n_per_mm: b.normal_stiffness_n_per_mm.unwrap_or(rig.normal_stiffness_n_per_mm),
            lateral_stiffness_n_per_mm: b
                .lateral_stiffness_n_per_mm
                .unwrap_or(rig.lateral_stiffness_n_per_mm),
            wear_rate_mm3_per_n_mm: b.wear_rate_mm3_per_n_mm.unwrap_or(rig.wear_rate_mm3_per_n_mm),
            height_offset_mm: b.height_offset_mm,
            constrained: b.constrained,
        }
    }
}

impl Params {
    /// The two-block view of a scenario: its first two blocks (the two-block models run only
    /// scenarios that are `Scenario::is_paper_pair`; `analytic::array` takes any).
    pub fn from_scenario(s: &Scenario) -> Params {
        let rig = &s.rig;
        Params {
            total_load_n: rig.total_load_n,
            stroke_mm: rig.stroke_mm,
            contact_area_mm2: rig.contact_area_mm2,
            reference_normal_stiffness_n_per_mm: rig.normal_stiffness_n_per_mm,
            blocks: [BlockParams::of(rig, &s.blocks[0]), BlockParams::of(rig, &s.blocks[1])],
        }
    }

    pub fn block(&self, side: Side) -> &BlockParams {
        &self.blocks[side.index()]
    }

    /// The same system with blocks a and b exchanged.
    pub fn swapped(&self) -> Params {
        Params { blocks: [self.blocks[1], self.blocks[0]], ..*self }
    }

    /// FT/kN [mm]: the height difference that moves the whole load onto one block (Eq. 9).
    pub fn height_scale_mm(&self) -> f64 {
        self.total_load_n / self.reference_normal_stiffness_n_per_mm
    }

    /// r = mu FT / (kL L): the block's spring deflection under the whole load, in strokes.
    /// r >= 1 means the block can stick for a whole stroke when it carries all the load.
    pub fn traction_ratio(&self, side: Side) -> f64 {
        let b = self.block(side);
        b.friction * self.total_load_n / (b.lateral_stiffness_n_per_mm * self.stroke_mm)
    }

    /// Xs = K kN L / A (Eq. 10), per block, with the rig's kN; zero for a constrained block.
    pub fn wear_potential(&self, side: Side) -> f64 {
        let b = self.block(side);
        if b.constrained {
            0.0
        } else {
            b.wear_rate_mm3_per_n_mm * self.reference_normal_stiffness_n_per_mm * self.stroke_mm
                / self.contact_area_mm2
        }
    }

    /// Series stiffness kN_a kN_b / (kN_a + kN_b) [N/mm]: how fast block a's load falls per mm
    /// of extra height difference h_a - h_b.
    pub fn load_transfer_stiffness_n_per_mm(&self) -> f64 {
        let (ka, kb) = (self.blocks[0].normal_stiffness_n_per_mm, self.blocks[1].normal_stiffness_n_per_mm);
        ka * kb / (ka + kb)
    }
}
