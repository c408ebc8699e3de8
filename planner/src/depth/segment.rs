//! Objects above the plane (DESIGN §8, step 2): connected regions grown with depth and normal
//! continuity, filtered by size, flagged when cut by the border.
//!
//! 1. A pixel is an object candidate when its height above the plane exceeds
//!    `max(min_object_height_m, object_height_sigmas · σ(z))`.
//! 2. Each candidate gets a normal from central differences ([`super::normals`]).
//! 3. Candidates are joined over 4 or 8 neighbours while depth and normals are continuous
//!    ([`super::continuity`]: no depth jump beyond what a surface seen at `max_incidence_deg`
//!    and the noise allow, no concave crease sharper than `max_concave_angle_deg`).
//! 4. Regions smaller than `min_object_pixels` or `min_object_area_m2` are dropped; a region
//!    touching the image edge (or the sensor's dead band joined to it) is flagged `border`.
//! 5. Objects are numbered by distance (`id 0` nearest): the median range `|p|` of their points.

use super::continuity::Continuity;
use super::params::SegmentParams;
use super::plane::Plane;
use crate::input::frame::{DepthFrame, Vec3};
use crate::input::mask::Mask;
use serde::{Deserialize, Serialize};

/// No object at this pixel.
pub const NO_LABEL: u32 = u32::MAX;

/// One object: a connected region above the plane.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DepthObject {
    /// Id (`0` is the nearest to the camera).
    pub id: usize,
    /// Pixels in the region.
    pub pixels: usize,
    /// Bounding box in pixels: `[col_min, row_min, col_max, row_max]`, inclusive.
    pub bbox: [usize; 4],
    /// Whether the region is cut by the image border (then it is not a target).
    pub border: bool,
    /// Median distance `|p|` of its points from the camera, metres.
    pub distance_m: f64,
    /// Its height above the plane: the 95th percentile of its points' heights, metres.
    pub height_m: f64,
    /// Visible surface area `Σ z²/(fx·fy)`, m².
    pub area_m2: f64,
}

/// The segmentation of a frame: a label per pixel and the objects.
#[derive(Clone, Debug, PartialEq)]
pub struct Segmentation {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Row-major object id per pixel, [`NO_LABEL`] for none.
    pub labels: Vec<u32>,
    /// Objects, by id.
    pub objects: Vec<DepthObject>,
}

impl Segmentation {
    /// The object at `(col, row)`, if any.
    pub fn object_at(&self, col: usize, row: usize) -> Option<usize> {
        let l = *self
            .labels
            .get(row.checked_mul(self.width)?.checked_add(col)?)?;
        (col < self.width && l != NO_LABEL).then_some(l as usize)
    }

    /// The pixels of object `id` as a mask of the frame's size.
    pub fn mask(&self, id: usize) -> Mask {
        Mask {
            width: self.width,
            height: self.height,
            pixels: self.labels.iter().map(|&l| l as usize == id).collect(),
        }
    }
}

/// Segments `frame` above `plane`; `pixel_angle` is the angle one pixel subtends (`1/f`).
pub fn segment(
    frame: &DepthFrame,
    plane: &Plane,
    pixel_angle: f64,
    params: &SegmentParams,
) -> Segmentation {
    let (w, h) = (frame.width(), frame.height());
    let pts = frame.points();
    let candidate: Vec<bool> = pts
        .iter()
        .map(|p| p.is_some_and(|p| plane.height(&p) > object_threshold(&p, params)))
        .collect();
    let continuity = Continuity::new(frame, &candidate, pixel_angle, params);
    let grown = if params.crease_barrier {
        continuity.without_creases(frame, &candidate)
    } else {
        candidate
    };
    let joined = |a, b, d, steps| continuity.joined(a, b, d, steps);
    let (mut labels, regions) = grow(w, h, &grown, params.eight_connected, joined);
    let band = (params.border_band_fraction * w.min(h) as f64).round() as usize;
    let outside = dead_border(frame, band);
    let mut objects = Vec::new();
    let mut keep = vec![NO_LABEL; regions.len()];
    for (k, r) in regions.iter().enumerate() {
        let o = describe(frame, plane, pixel_angle, r, &outside);
        if o.pixels >= params.min_object_pixels && o.area_m2 >= params.min_object_area_m2 {
            keep[k] = objects.len() as u32;
            objects.push(o);
        }
    }
    let order = renumber_by_distance(&mut objects);
    for l in labels.iter_mut().filter(|l| **l != NO_LABEL) {
        *l = keep[*l as usize];
        if *l != NO_LABEL {
            *l = order[*l as usize];
        }
    }
    Segmentation {
        width: w,
        height: h,
        labels,
        objects,
    }
}

/// The height above which a point is an object candidate, metres.
pub fn object_threshold(p: &Vec3, params: &SegmentParams) -> f64 {
    params
        .min_object_height_m
        .max(params.object_height_sigmas * params.sigma(p.z))
}

/// Connected regions of `candidate` pixels joined by `joined(a, b, (dc, dr), steps)` (`b` is
/// `a` moved by `(dc, dr)`, `steps` pixels away); returns provisional labels and each region's
/// pixel indices.
fn grow(
    w: usize,
    h: usize,
    candidate: &[bool],
    eight: bool,
    joined: impl Fn(usize, usize, (i64, i64), f64) -> bool,
) -> (Vec<u32>, Vec<Vec<usize>>) {
    const N4: [(i64, i64, f64); 4] = [(1, 0, 1.0), (-1, 0, 1.0), (0, 1, 1.0), (0, -1, 1.0)];
    const D: f64 = std::f64::consts::SQRT_2;
    const N8: [(i64, i64, f64); 4] = [(1, 1, D), (-1, 1, D), (1, -1, D), (-1, -1, D)];
    let nbrs: Vec<(i64, i64, f64)> = if eight {
        [N4, N8].concat()
    } else {
        N4.to_vec()
    };
    let mut labels = vec![NO_LABEL; w * h];
    let mut regions: Vec<Vec<usize>> = Vec::new();
    let mut stack = Vec::new();
    for start in 0..w * h {
        if !candidate[start] || labels[start] != NO_LABEL {
            continue;
        }
        let id = regions.len() as u32;
        let mut region = vec![start];
        labels[start] = id;
        stack.push(start);
        while let Some(i) = stack.pop() {
            let (c, r) = ((i % w) as i64, (i / w) as i64);
            for &(dc, dr, steps) in &nbrs {
                let (cc, rr) = (c + dc, r + dr);
                if cc < 0 || rr < 0 || cc >= w as i64 || rr >= h as i64 {
                    continue;
                }
                let j = rr as usize * w + cc as usize;
                if candidate[j] && labels[j] == NO_LABEL && joined(i, j, (dc, dr), steps) {
                    labels[j] = id;
                    region.push(j);
                    stack.push(j);
                }
            }
        }
        regions.push(region);
    }
    (labels, regions)
}

/// Pixels outside the sensor's view: unread pixels joined to the image edge through unread
/// pixels no farther than `band` from it.
fn dead_border(frame: &DepthFrame, band: usize) -> Vec<bool> {
    let (w, h) = (frame.width(), frame.height());
    let pts = frame.points();
    let near_edge = |c: usize, r: usize| c.min(r).min(w - 1 - c).min(h - 1 - r) < band;
    let mut out = vec![false; w * h];
    let edge = (0..w)
        .flat_map(|c| [c, (h - 1) * w + c])
        .chain((0..h).flat_map(|r| [r * w, r * w + w - 1]));
    let mut stack: Vec<usize> = if band == 0 {
        Vec::new()
    } else {
        edge.filter(|&i| pts[i].is_none()).collect()
    };
    stack.sort_unstable();
    stack.dedup();
    for &i in &stack {
        out[i] = true;
    }
    while let Some(i) = stack.pop() {
        let (c, r) = (i % w, i / w);
        for (cc, rr) in [
            (c + 1, r),
            (c.wrapping_sub(1), r),
            (c, r + 1),
            (c, r.wrapping_sub(1)),
        ] {
            if cc < w && rr < h && near_edge(cc, rr) {
                let j = rr * w + cc;
                if !out[j] && pts[j].is_none() {
                    out[j] = true;
                    stack.push(j);
                }
            }
        }
    }
    out
}

/// The object's numbers (id assigned later); `outside` marks the dead border.
fn describe(
    frame: &DepthFrame,
    plane: &Plane,
    pixel_angle: f64,
    region: &[usize],
    outside: &[bool],
) -> DepthObject {
    let (w, h) = (frame.width(), frame.height());
    let mut bbox = [usize::MAX, usize::MAX, 0, 0];
    let (mut ranges, mut heights, mut area, mut border) = (Vec::new(), Vec::new(), 0.0, false);
    for &i in region {
        let (c, r) = (i % w, i / w);
        bbox = [
            bbox[0].min(c),
            bbox[1].min(r),
            bbox[2].max(c),
            bbox[3].max(r),
        ];
        if let Some(p) = frame.points()[i] {
            ranges.push(p.norm());
            heights.push(plane.height(&p));
            area += (p.z * pixel_angle).powi(2);
        }
        border |= c == 0 || r == 0 || c + 1 == w || r + 1 == h || touches(outside, w, h, c, r);
    }
    DepthObject {
        id: 0,
        pixels: region.len(),
        bbox,
        border,
        distance_m: quantile(&mut ranges, 0.5),
        height_m: quantile(&mut heights, 0.95),
        area_m2: area,
    }
}

fn touches(outside: &[bool], w: usize, h: usize, c: usize, r: usize) -> bool {
    (r.saturating_sub(1)..=(r + 1).min(h - 1))
        .any(|rr| (c.saturating_sub(1)..=(c + 1).min(w - 1)).any(|cc| outside[rr * w + cc]))
}

/// The `q`-quantile (nearest rank) of `v` (0 when empty).
pub(crate) fn quantile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let k = ((v.len() - 1) as f64 * q).round() as usize;
    *v.select_nth_unstable_by(k.min(v.len() - 1), f64::total_cmp)
        .1
}

/// Sorts objects by distance (ties by bounding box), sets their ids, and returns the new id of
/// each old index.
fn renumber_by_distance(objects: &mut Vec<DepthObject>) -> Vec<u32> {
    let mut idx: Vec<usize> = (0..objects.len()).collect();
    idx.sort_by(|&a, &b| {
        let (x, y) = (&objects[a], &objects[b]);
        x.distance_m
            .total_cmp(&y.distance_m)
            .then(x.bbox.cmp(&y.bbox))
    });
    let mut order = vec![0u32; objects.len()];
    let mut sorted = Vec::with_capacity(objects.len());
    for (new, &old) in idx.iter().enumerate() {
        order[old] = new as u32;
        let mut o = objects[old].clone();
        o.id = new;
        sorted.push(o);
    }
    *objects = sorted;
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::depth::plane::fit_plane;
    use crate::input::frame::Intrinsics;
    use std::path::Path;

    /// Overhead, 120×90 px, f = 300, floor at 1 m: box A (20×20 px, 8 cm tall) inside, box B
    /// (15×20 px, 10 cm tall) on the left edge, a 2×2 px bump (dropped: < 50 px). B is nearer
    /// (range ≈ 0.914 m vs 0.92 m) and gets id 0 but is cut by the border.
    #[test]
    fn objects_are_found_flagged_and_numbered_by_distance() {
        let k = Intrinsics {
            fx: 300.0,
            fy: 300.0,
            cx: 59.5,
            cy: 44.5,
        };
        let (w, h) = (120, 90);
        let depth: Vec<Option<f64>> = (0..w * h)
            .map(|i| {
                let (c, r) = (i % w, i / w);
                Some(match (c, r) {
                    (50..70, 30..50) => 0.92,
                    (0..15, 40..60) => 0.90,
                    (100..102, 10..12) => 0.95,
                    _ => 1.0,
                })
            })
            .collect();
        let f = DepthFrame::from_depth(Path::new("s"), w, h, &depth, k).unwrap();
        let p = SegmentParams::default();
        let plane = fit_plane(&f, &p).unwrap().plane;
        let s = segment(&f, &plane, 1.0 / 300.0, &p);
        assert_eq!(s.objects.len(), 2, "{:?}", s.objects);
        let (b, a) = (&s.objects[0], &s.objects[1]);
        assert!(b.border && !a.border);
        assert_eq!((a.pixels, a.bbox), (400, [50, 30, 69, 49]));
        assert_eq!((b.pixels, b.bbox), (300, [0, 40, 14, 59]));
        assert!((a.height_m - 0.08).abs() < 1e-9 && (b.height_m - 0.10).abs() < 1e-9);
        assert_eq!(s.object_at(60, 40), Some(1));
        assert_eq!(s.object_at(101, 11), None);
        assert_eq!(s.mask(1).pixels.iter().filter(|&&m| m).count(), 400);
    }
}
