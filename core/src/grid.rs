//! The fixed ego-centred grid on which F is searched, the ego field's per-cell bounds cached
//! for one cycle, and the bounded search for the maximum of a product of two fields.

mod ego_cache;
mod refine;
mod search;

pub use ego_cache::EgoGrid;
pub use search::{
    max_product, max_product_counted, max_product_within, GridField, Peak, SearchStats,
};

use crate::geometry::{Aabb, Vec2};

/// Rear edge of the grid, m (ego frame x). 20 m behind covers a car overtaking or cutting in
/// from behind the ego's bumper.
pub const X_MIN: f32 = -20.0;
/// Front edge, m: 120 m is 6 s at 72 km/h; beyond it a forward-collision warning is years
/// away in TTC terms at any closing speed the protocols test.
pub const X_MAX: f32 = 120.0;
/// Right edge, m (four 3.5 m lanes plus margin).
pub const Y_MIN: f32 = -16.0;
/// Left edge, m.
pub const Y_MAX: f32 = 16.0;
/// Cell side, m.
pub const CELL: f32 = 1.0;
/// Cells along x.
pub const NX: usize = 140;
/// Cells along y.
pub const NY: usize = 32;
/// Half a cell's side: the object's bounds are taken over the cell square itself.
pub const CELL_HALF: f32 = 0.5 * CELL;
/// Half the cell diagonal: every point of a cell is within this of its centre.
pub const CELL_RADIUS: f32 = 0.5 * core::f32::consts::SQRT_2 * CELL;

/// Cells per block side: the coarse pass first proves whole 4 × 4 m blocks negligible.
pub const BLOCK: usize = 4;
/// Blocks along x.
pub const NBX: usize = NX / BLOCK;
/// Blocks along y.
pub const NBY: usize = NY / BLOCK;
/// Half a block's side.
pub const BLOCK_HALF: f32 = 0.5 * CELL * BLOCK as f32;
/// Half a block's diagonal.
pub const BLOCK_RADIUS: f32 = 0.5 * core::f32::consts::SQRT_2 * CELL * BLOCK as f32;

/// Centre of block (`bx`, `by`).
pub fn block_centre(bx: usize, by: usize) -> Vec2 {
    let b = CELL * BLOCK as f32;
    Vec2::new(X_MIN + (bx as f32 + 0.5) * b, Y_MIN + (by as f32 + 0.5) * b)
}

/// The region F is the maximum over.
pub const EXTENT: Aabb = Aabb {
    min: Vec2::new(X_MIN, Y_MIN),
    max: Vec2::new(X_MAX, Y_MAX),
};

/// Centre of cell (`ix`, `iy`).
pub fn cell_centre(ix: usize, iy: usize) -> Vec2 {
    Vec2::new(
        X_MIN + (ix as f32 + 0.5) * CELL,
        Y_MIN + (iy as f32 + 0.5) * CELL,
    )
}

/// Index range of the cells overlapping `b` (half-open), clipped to the grid.
pub fn cell_range(b: Aabb) -> ((usize, usize), (usize, usize)) {
    let b = b.intersection(EXTENT);
    if b.is_empty() {
        return ((0, 0), (0, 0));
    }
    let x0 = libm::floorf((b.min.x - X_MIN) / CELL).clamp(0.0, NX as f32) as usize;
    let x1 = libm::ceilf((b.max.x - X_MIN) / CELL).clamp(0.0, NX as f32) as usize;
    let y0 = libm::floorf((b.min.y - Y_MIN) / CELL).clamp(0.0, NY as f32) as usize;
    let y1 = libm::ceilf((b.max.y - Y_MIN) / CELL).clamp(0.0, NY as f32) as usize;
    ((x0, x1.max(x0)), (y0, y1.max(y0)))
}

/// `p` moved into the grid extent.
pub fn clamp_to_extent(p: Vec2) -> Vec2 {
    Vec2::new(p.x.clamp(X_MIN, X_MAX), p.y.clamp(Y_MIN, Y_MAX))
}
