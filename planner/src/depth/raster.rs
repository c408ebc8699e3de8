//! Binary raster operations for footprints and pixel masks: morphological closing with a disc,
//! hole filling, and removal of diagonal pinches so that the outer contour is a simple polygon.

use crate::input::mask::Mask;

/// Offsets `(dc, dr)` of a disc of `radius` cells.
fn disc(radius: usize) -> Vec<(i64, i64)> {
    let r = radius as i64;
    let mut out = Vec::new();
    for dr in -r..=r {
        for dc in -r..=r {
            if dc * dc + dr * dr <= r * r {
                out.push((dc, dr));
            }
        }
    }
    out
}

/// Dilation then erosion by a disc of `radius` cells (cells outside the grid are empty).
pub fn close(mask: &Mask, radius: usize) -> Mask {
    if radius == 0 {
        return mask.clone();
    }
    let d = disc(radius);
    let (w, h) = (mask.width, mask.height);
    let mut grown = vec![false; w * h];
    for (i, _) in mask.pixels.iter().enumerate().filter(|(_, &s)| s) {
        let (c, r) = ((i % w) as i64, (i / w) as i64);
        for &(dc, dr) in &d {
            let (cc, rr) = (c + dc, r + dr);
            if cc >= 0 && rr >= 0 && (cc as usize) < w && (rr as usize) < h {
                grown[rr as usize * w + cc as usize] = true;
            }
        }
    }
    let grown = Mask {
        width: w,
        height: h,
        pixels: grown,
    };
    let pixels = (0..w * h)
        .map(|i| {
            let (c, r) = ((i % w) as i64, (i / w) as i64);
            grown.pixels[i] && d.iter().all(|&(dc, dr)| grown.get(c + dc, r + dr))
        })
        .collect();
    Mask {
        width: w,
        height: h,
        pixels,
    }
}

/// Sets every empty cell not 4-connected to the grid's edge through empty cells.
pub fn fill_holes(mask: &mut Mask) {
    let (w, h) = (mask.width, mask.height);
    let mut outside = vec![false; w * h];
    let mut stack: Vec<usize> = (0..w * h)
        .filter(|&i| {
            let (c, r) = (i % w, i / w);
            (c == 0 || r == 0 || c + 1 == w || r + 1 == h) && !mask.pixels[i]
        })
        .collect();
    for &i in &stack {
        outside[i] = true;
    }
    while let Some(i) = stack.pop() {
        let (c, r) = (i % w, i / w);
        for (cc, rr) in [
            (c + 1, r),
            (c.wrapping_sub(1), r),
            (c, r + 1),
            (c, r.wrapping_sub(1)),
        ] {
            if cc < w && rr < h {
                let j = rr * w + cc;
                if !outside[j] && !mask.pixels[j] {
                    outside[j] = true;
                    stack.push(j);
                }
            }
        }
    }
    for (p, o) in mask.pixels.iter_mut().zip(outside) {
        *p |= !o;
    }
}

/// Fills one empty cell of every 2×2 window whose set cells touch only diagonally, until none
/// is left: the set is then "well composed" and its crack contours are simple.
pub fn remove_pinches(mask: &mut Mask) {
    let (w, h) = (mask.width, mask.height);
    if w < 2 || h < 2 {
        return;
    }
    let mut changed = true;
    while changed {
        changed = false;
        for r in 0..h - 1 {
            for c in 0..w - 1 {
                let i = r * w + c;
                let [a, b, d, e] = [i, i + 1, i + w, i + w + 1].map(|k| mask.pixels[k]);
                if a && e && !b && !d {
                    mask.pixels[i + 1] = true;
                    changed = true;
                } else if b && d && !a && !e {
                    mask.pixels[i] = true;
                    changed = true;
                }
            }
        }
    }
}

/// A mask ready for tracing: holes filled, pinches removed.
pub fn regularised(mut mask: Mask) -> Mask {
    fill_holes(&mut mask);
    remove_pinches(&mut mask);
    fill_holes(&mut mask);
    mask
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mask(rows: &[&str]) -> Mask {
        Mask {
            width: rows[0].len(),
            height: rows.len(),
            pixels: rows
                .iter()
                .flat_map(|r| r.chars().map(|c| c == '#'))
                .collect(),
        }
    }

    /// Two 3×3 blocks one column apart, closed with the 5-cell disc (a cross): the gap's
    /// middle cell has all four neighbours after dilation and stays; its top and bottom cells
    /// lack the cell above/below and go; nothing outside the blocks' bounding box is set.
    #[test]
    fn closing_bridges_a_one_cell_gap_and_keeps_the_extent() {
        let m = mask(&[
            ".........",
            ".###.###.",
            ".###.###.",
            ".###.###.",
            ".........",
        ]);
        let c = close(&m, 1);
        let want = mask(&[
            ".........",
            ".###.###.",
            ".#######.",
            ".###.###.",
            ".........",
        ]);
        assert_eq!(c, want);
    }

    #[test]
    fn holes_fill_and_pinches_go() {
        let mut m = mask(&["#####", "#...#", "#####"]);
        fill_holes(&mut m);
        assert!(m.pixels.iter().all(|&p| p));
        let mut p = mask(&["##..", "##..", "..##", "..##"]);
        remove_pinches(&mut p);
        assert_eq!(p.pixels.iter().filter(|&&x| x).count(), 9);
        assert!(
            p.get(2, 1),
            "the pinch at (2,1)–(1,2) is filled on the right"
        );
    }
}
