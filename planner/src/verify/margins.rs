//! Offset margins (DESIGN §6.2, step 5): how far the fingers may be pushed out along their
//! outward normals, `p_k + d n_k`, before the cage opens.
//!
//! 1. `d = 0` must be certified caged, else the margin is `None`.
//! 2. Grow an upper end (`ρ/4`, doubling) until a verdict certifies an escape.
//! 3. Bisect: a certified cage raises the lower end, a certified escape lowers the upper end; an
//!    undecided middle splits the bracket, and each part is bisected for its own boundary (the
//!    last caged `d` below, the first escaping `d` above).
//!
//! `d_t` uses the translational verdict (one slice, `δ = 0`), `d*` the SE(2) verifier; bisection
//! verdicts run at `params.slices` without refinement, so the true margin lies in
//! `[caged, escapes]`, a bracket about as wide as the slicing's `δ` plus the tolerance.
//! `ω* = d*/b` when the translational margin `b` is given.

use super::{Pose, TrueObject, Verdict, VerifyError, VerifyParams, Verifier};
use crate::kernel::Vec2;
use serde::{Deserialize, Serialize};

/// Most doublings of the upper end before giving up on finding an escape (`ρ/4 · 2^8 = 64ρ`).
const MAX_DOUBLINGS: usize = 8;

/// A margin bracketed by certified verdicts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bracket {
    /// The largest offset certified caged (the margin's value).
    pub caged: f64,
    /// The smallest offset certified escaping (`None` if none was found).
    pub escapes: Option<f64>,
    /// Verdicts spent.
    pub verdicts: usize,
}

impl Bracket {
    /// The margin: the largest certified caged offset.
    pub fn value(&self) -> f64 {
        self.caged
    }
}

/// The offset margins of one finger placement.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OffsetMargins {
    /// Translational margin (`None` when not certified caged at `d = 0`).
    pub d_t: Option<Bracket>,
    /// SE(2) margin (`None` when not certified caged at `d = 0`).
    pub d_star: Option<Bracket>,
    /// `d*/b`, when `b > 0` is given and `d*` exists.
    pub omega_star: Option<f64>,
}

/// `d_t`, `d*` and `ω*` for `fingers` pushed along `normals` (DESIGN §6.2).
pub fn offset_margins(
    object: &TrueObject,
    fingers: &[Vec2],
    normals: &[Vec2],
    finger_radius: f64,
    start: Pose,
    b: Option<f64>,
    params: &VerifyParams,
) -> Result<OffsetMargins, VerifyError> {
    if normals.len() != fingers.len() {
        return Err(VerifyError::NormalsMismatch {
            fingers: fingers.len(),
            normals: normals.len(),
        });
    }
    super::check_input(fingers, start)?;
    let units = normals
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let len = n.norm();
            if len.is_finite() && len > 0.0 {
                Ok(n / len)
            } else {
                Err(VerifyError::BadInput(format!("normal {i} is ({}, {})", n.x, n.y)))
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    let flat = VerifyParams {
        max_slices: params.slices,
        ..params.clone()
    };
    let mut v = Verifier::new(object, finger_radius, &flat)?;
    let pushed = |d: f64| -> Vec<Vec2> {
        fingers.iter().zip(&units).map(|(p, n)| p + n * d).collect()
    };
    let d_t = bisect(&mut v, &pushed, start, true)?;
    let d_star = bisect(&mut v, &pushed, start, false)?;
    let omega_star = match (&d_star, b) {
        (Some(d), Some(b)) if b > 0.0 => Some(d.caged / b),
        _ => None,
    };
    Ok(OffsetMargins {
        d_t,
        d_star,
        omega_star,
    })
}

/// The verdict at offset `d`.
fn verdict_at(
    v: &mut Verifier<'_>,
    pushed: &dyn Fn(f64) -> Vec<Vec2>,
    start: Pose,
    translational: bool,
    d: f64,
) -> Result<Verdict, VerifyError> {
    let f = pushed(d);
    let out = if translational {
        v.translational(&f, start, None)?
    } else {
        v.verify(&f, start, None)?
    };
    Ok(out.verdict)
}

/// The bracket of one margin (module doc, steps 1–3).
fn bisect(
    v: &mut Verifier<'_>,
    pushed: &dyn Fn(f64) -> Vec<Vec2>,
    start: Pose,
    translational: bool,
) -> Result<Option<Bracket>, VerifyError> {
    let rho = v.rho();
    let tol = v.params().bisection_tolerance * rho;
    let budget = v.params().bisection_max_steps;
    let mut at = |d: f64| verdict_at(v, pushed, start, translational, d);
    if !at(0.0)?.is_caged() {
        return Ok(None);
    }
    let mut out = Bracket {
        caged: 0.0,
        escapes: None,
        verdicts: 1,
    };
    // The lowest offset known not to be caged, and whether it is a certified escape.
    let mut open = None;
    let mut d = 0.25 * rho;
    for _ in 0..MAX_DOUBLINGS {
        let verdict = at(d)?;
        out.verdicts += 1;
        match verdict {
            Verdict::Caged => out.caged = d,
            Verdict::Escapes { .. } => {
                out.escapes = Some(d);
                open.get_or_insert(d);
                break;
            }
            _ => {
                open.get_or_insert(d);
            }
        }
        d *= 2.0;
    }
    let Some(mut hi) = open else {
        return Ok(Some(out));
    };
    // Caged boundary: bisect between the last caged offset and the first one not caged.
    while hi - out.caged > tol && out.verdicts < budget {
        let mid = 0.5 * (out.caged + hi);
        out.verdicts += 1;
        match at(mid)? {
            Verdict::Caged => out.caged = mid,
            Verdict::Escapes { .. } => {
                out.escapes = Some(mid);
                hi = mid;
            }
            _ => hi = mid,
        }
    }
    // Escape boundary: bisect between the last offset not escaping and the first escape.
    let mut lo = hi;
    if let Some(mut e) = out.escapes {
        while e - lo > tol && out.verdicts < budget {
            let mid = 0.5 * (lo + e);
            out.verdicts += 1;
            if at(mid)?.escapes() {
                e = mid;
            } else {
                lo = mid;
            }
        }
        out.escapes = Some(e);
    }
    Ok(Some(out))
}
