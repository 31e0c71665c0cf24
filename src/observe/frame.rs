/// A simulated rig's geometry at one moment [mm], as a model hands it to observers (the recorder
/// draws it in 3D).
#[derive(Debug, Clone, PartialEq)]
pub struct RigFrame {
    /// Physics steps taken so far.
    pub step: u64,
    pub slider_x_mm: f64,
    pub platen_y_mm: f64,
    /// The platen's tilt about the sliding axis [rad] (0 for the rigid platen).
    pub platen_tilt_rad: f64,
    /// In the scenario's order; neighbours in it are joined by the chain springs, if any.
    pub blocks: Vec<BlockFrame>,
    /// Whether lateral chain springs join neighbouring blocks.
    pub chained: bool,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockFrame {
    /// Centre of the block's top face.
    pub top_mm: [f64; 3],
    pub height_mm: f64,
    pub half_side_mm: f64,
    /// Where the lateral spring is tied to ground.
    pub anchor_x_mm: f64,
}
