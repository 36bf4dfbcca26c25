//! Regular grids of tool points and of base placements, and the block-aligned split of a list of points
//! into shards.

use std::ops::Range;

use crate::error::{AtlasError, Result};
use crate::point::ToolPoint;

/// `count` equally spaced values from `start` to `end` (both included; one value is `start`), as
/// `numpy.linspace`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridAxis {
    /// First value.
    pub start: f64,
    /// Last value.
    pub end: f64,
    /// Number of values (at least 1).
    pub count: usize,
}

impl GridAxis {
    /// An axis; errors (naming `axis`) for `count = 0` or a non-finite end.
    pub fn new(axis: &'static str, start: f64, end: f64, count: usize) -> Result<Self> {
        let a = GridAxis { start, end, count };
        a.check(axis)?;
        Ok(a)
    }

    /// A single value.
    pub fn fixed(value: f64) -> Self {
        GridAxis {
            start: value,
            end: value,
            count: 1,
        }
    }

    fn check(&self, axis: &'static str) -> Result<()> {
        if self.count == 0 {
            return Err(AtlasError::InvalidGrid {
                axis,
                reason: "the count is 0: give at least 1".into(),
            });
        }
        if !(self.start.is_finite() && self.end.is_finite()) {
            return Err(AtlasError::InvalidGrid {
                axis,
                reason: format!("the range {}..{} is not finite", self.start, self.end),
            });
        }
        Ok(())
    }

    /// The values, in order.
    pub fn values(&self) -> Vec<f64> {
        if self.count == 1 {
            return vec![self.start];
        }
        let step = (self.end - self.start) / (self.count - 1) as f64;
        (0..self.count)
            .map(|i| {
                if i + 1 == self.count {
                    self.end
                } else {
                    self.start + step * i as f64
                }
            })
            .collect()
    }
}

/// A regular 3-D grid of tool positions; its points are ordered with `x` fastest, then `y`, then `z`
/// (`index = ix + nx (iy + ny iz)`), every point with the task's orientation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// The x axis (m).
    pub x: GridAxis,
    /// The y axis (m).
    pub y: GridAxis,
    /// The z axis (m).
    pub z: GridAxis,
}

impl Grid {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.x
            .count
            .saturating_mul(self.y.count)
            .saturating_mul(self.z.count)
    }

    /// Whether the grid has no point (an axis with count 0).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The points in grid order; errors for an empty or non-finite axis.
    pub fn points(&self) -> Result<Vec<ToolPoint>> {
        self.x.check("x")?;
        self.y.check("y")?;
        self.z.check("z")?;
        check_size("grid", self.len())?;
        let (xs, ys, zs) = (self.x.values(), self.y.values(), self.z.values());
        let mut out = Vec::with_capacity(self.len());
        for &z in &zs {
            for &y in &ys {
                for &x in &xs {
                    out.push(ToolPoint::from([x, y, z]));
                }
            }
        }
        Ok(out)
    }
}

/// Most points of a grid of tool points or of base placements.
pub const MAX_GRID_POINTS: usize = 10_000_000;

/// Refuses a grid of more than [`MAX_GRID_POINTS`] points.
pub(crate) fn check_size(what: &'static str, count: usize) -> Result<()> {
    if count > MAX_GRID_POINTS {
        return Err(AtlasError::TooLarge {
            what,
            count,
            max: MAX_GRID_POINTS,
        });
    }
    Ok(())
}

/// The points of shard `index` of `count` (numbered from 0) of a list of `len` points: consecutive ranges
/// whose boundaries are multiples of `block` (the continuation block size of
/// [`crate::Continuation::Blocks`], 1 without continuation), as equal in size as the blocks allow. The shards
/// in order concatenate to `0..len`, and an atlas of each shard's points is exactly that part of the atlas of
/// all points. Errors for `index >= count`, `count = 0` or `block = 0`.
pub fn shard(len: usize, block: usize, index: usize, count: usize) -> Result<Range<usize>> {
    if count == 0 || index >= count {
        return Err(AtlasError::InvalidShard { index, count });
    }
    if block == 0 {
        return Err(AtlasError::InvalidOption {
            name: "block",
            value: 0.0,
            reason: "must be at least 1",
        });
    }
    let blocks = len.div_ceil(block);
    let at = |i: usize| ((blocks * i).div_ceil(count) * block).min(len);
    Ok(at(index)..at(index + 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_values_are_linspace() {
        let a = GridAxis::new("x", -1.0, 1.0, 5).unwrap();
        assert_eq!(a.values(), vec![-1.0, -0.5, 0.0, 0.5, 1.0]);
        assert_eq!(GridAxis::fixed(0.3).values(), vec![0.3]);
        assert!(GridAxis::new("x", 0.0, 1.0, 0).is_err());
        let nan = GridAxis::new("y", f64::NAN, 1.0, 3)
            .unwrap_err()
            .to_string();
        assert!(nan.contains("grid axis y"), "{nan}");
    }

    #[test]
    fn grid_order_is_x_fastest() {
        let g = Grid {
            x: GridAxis::new("x", 0.0, 1.0, 2).unwrap(),
            y: GridAxis::new("y", 0.0, 2.0, 3).unwrap(),
            z: GridAxis::fixed(0.5),
        };
        let p = g.points().unwrap();
        assert_eq!(p.len(), 6);
        assert_eq!(p[1].position, [1.0, 0.0, 0.5]);
        assert_eq!(p[2].position, [0.0, 1.0, 0.5]);
    }

    #[test]
    fn shards_concatenate_on_block_boundaries() {
        for (len, block, count) in [
            (0, 4, 3),
            (10, 1, 3),
            (100, 16, 7),
            (5, 64, 2),
            (129, 64, 2),
        ] {
            let mut next = 0;
            for i in 0..count {
                let r = shard(len, block, i, count).unwrap();
                assert_eq!(r.start, next);
                assert!(r.start.is_multiple_of(block) || r.start == len);
                next = r.end;
            }
            assert_eq!(next, len);
        }
        assert!(shard(10, 1, 3, 2).is_err());
        assert!(shard(10, 1, 0, 0).is_err());
        assert!(shard(10, 0, 0, 1).is_err());
    }
}
