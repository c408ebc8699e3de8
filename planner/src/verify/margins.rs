//! Offset margins (DESIGN §6.2, step 5): how far the fingers may be pushed out along their
//! outward normals, `p_k + d n_k`, before the cage opens.
//!
//! 1. `d = 0` must be certified caged, else the margin is `None`.
//! 2. Grow an upper end (`ρ/4`, doubling) until it is not certified caged.
//! 3. Bisect the caged boundary with the upper graph alone (is `d` certified caged?).
//! 4. From the first offset not caged, find and bisect the escape boundary with the lower graph
//!    alone (is an escape certified?), then verify the final escaping offset once in full so
//!    the reported bound carries a checked path.
//!
//! `d_t` uses the translational verdict (one slice, `δ = 0`), `d*` the SE(2) verifier; bisection
//! verdicts run at `params.slices` without refinement, so the true margin lies in
//! `[caged, escapes]`, a bracket about as wide as the slicing's `δ` plus the tolerance.
//! `ω* = d*/b` when the translational margin `b` is given. `d_t` and `d*` are bisected on two
//! threads.

use super::graph::{certify, Claim};
use super::{Pose, TrueObject, Verifier, VerifyError, VerifyParams};
use crate::kernel::Vec2;
use serde::{Deserialize, Serialize};

/// Most doublings of an end before giving up (`ρ/4 · 2^8 = 64ρ`).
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
                Err(VerifyError::BadInput(format!(
                    "normal {i} is ({}, {})",
                    n.x, n.y
                )))
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    let flat = VerifyParams {
        max_slices: params.slices,
        ..params.clone()
    };
    let pushed =
        |d: f64| -> Vec<Vec2> { fingers.iter().zip(&units).map(|(p, n)| p + n * d).collect() };
    // The two margins are independent: one thread each (same results as in sequence).
    let margin = |translational: bool| -> Result<Option<Bracket>, VerifyError> {
        let mut v = Verifier::new(object, finger_radius, &flat)?;
        bisect(&mut v, &pushed, start, translational)
    };
    let (d_t, d_star) = std::thread::scope(|s| {
        let t = s.spawn(|| margin(true));
        let star = margin(false);
        (t.join(), star)
    });
    let d_t = d_t.map_err(|_| VerifyError::BadInput("margin thread panicked".into()))??;
    let d_star = d_star?;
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

/// Whether `claim` is certified at offset `d`.
fn holds(
    v: &mut Verifier<'_>,
    pushed: &dyn Fn(f64) -> Vec<Vec2>,
    start: Pose,
    translational: bool,
    claim: Claim,
    d: f64,
) -> Result<bool, VerifyError> {
    certify(v, &pushed(d), start, translational, claim)
}

/// The bracket of one margin (module doc, steps 1–4).
fn bisect(
    v: &mut Verifier<'_>,
    pushed: &dyn Fn(f64) -> Vec<Vec2>,
    start: Pose,
    translational: bool,
) -> Result<Option<Bracket>, VerifyError> {
    let rho = v.rho();
    let tol = v.params().bisection_tolerance * rho;
    let budget = v.params().bisection_max_steps;
    let caged = |v: &mut Verifier<'_>, d| holds(v, pushed, start, translational, Claim::Caged, d);
    if !caged(v, 0.0)? {
        return Ok(None);
    }
    let mut out = Bracket {
        caged: 0.0,
        escapes: None,
        verdicts: 1,
    };
    // Step 2: an offset that is not certified caged.
    let mut open = None;
    let mut d = 0.25 * rho;
    for _ in 0..MAX_DOUBLINGS {
        out.verdicts += 1;
        if !caged(v, d)? {
            open = Some(d);
            break;
        }
        out.caged = d;
        d *= 2.0;
    }
    let Some(mut hi) = open else {
        return Ok(Some(out));
    };
    // Step 3: the caged boundary.
    while hi - out.caged > tol && out.verdicts < budget {
        let mid = 0.5 * (out.caged + hi);
        out.verdicts += 1;
        if caged(v, mid)? {
            out.caged = mid;
        } else {
            hi = mid;
        }
    }
    // Step 4: the escape boundary, from the first offset not caged upwards.
    let escapes =
        |v: &mut Verifier<'_>, d| holds(v, pushed, start, translational, Claim::Escapes, d);
    let mut lo = out.caged;
    let mut e = hi;
    let mut found = false;
    for _ in 0..MAX_DOUBLINGS {
        out.verdicts += 1;
        if escapes(v, e)? {
            found = true;
            break;
        }
        lo = e;
        e += (e - out.caged).max(tol) * 2.0;
    }
    if !found {
        return Ok(Some(out));
    }
    while e - lo > tol && out.verdicts < budget {
        let mid = 0.5 * (lo + e);
        out.verdicts += 1;
        if escapes(v, mid)? {
            e = mid;
        } else {
            lo = mid;
        }
    }
    // The reported escape carries a checked path.
    let f = pushed(e);
    let checked = if translational {
        v.translational(&f, start, None)?
    } else {
        v.verify(&f, start, None)?
    };
    out.verdicts += 1;
    out.escapes = checked.verdict.escapes().then_some(e);
    Ok(Some(out))
}
