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
//! `ω* = d*/b` when the translational margin `b` is given. `d_t` runs on its own thread; once
//! step 2 has bracketed `d*`, its steps 3 and 4 run on two threads. Step 4 starts from step 2's
//! bracket (not step 3's result: a verdict or two more, in parallel), for `d_t` too, so both
//! margins run the same steps and the results do not depend on the threads.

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
        bisect(&mut v, &pushed, start, translational, None)
    };
    let (d_t, d_star) = std::thread::scope(|s| {
        let t = s.spawn(|| margin(true));
        let star = (|| -> Result<Option<Bracket>, VerifyError> {
            let mut v = Verifier::new(object, finger_radius, &flat)?;
            let mut w = Verifier::new(object, finger_radius, &flat)?;
            bisect(&mut v, &pushed, start, false, Some(&mut w))
        })();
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
    pushed: &(dyn Fn(f64) -> Vec<Vec2> + Sync),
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
    pushed: &(dyn Fn(f64) -> Vec<Vec2> + Sync),
    start: Pose,
    translational: bool,
    second: Option<&mut Verifier<'_>>,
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
    let Some(hi) = open else {
        return Ok(Some(out));
    };
    let known_caged = out.caged;
    let steps_so_far = out.verdicts;
    // Step 3: the caged boundary.
    let caged_boundary = |v: &mut Verifier<'_>| -> Result<(f64, f64, usize), VerifyError> {
        // Returns the bracket `(caged, not caged)` and the verdicts spent.
        let (mut lo, mut hi, mut n) = (known_caged, hi, steps_so_far);
        while hi - lo > tol && n < budget {
            let mid = 0.5 * (lo + hi);
            n += 1;
            if caged(v, mid)? {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok((lo, hi, n - steps_so_far))
    };
    // Step 4: the escape boundary, from the first offset not caged upwards; `lo` is an offset
    // known not to escape (certified caged).
    let escapes =
        |v: &mut Verifier<'_>, d| holds(v, pushed, start, translational, Claim::Escapes, d);
    let escape_boundary =
        |v: &mut Verifier<'_>, lo0: f64, e0: f64| -> Result<(Option<f64>, usize), VerifyError> {
            let mut lo = lo0;
            let mut e = e0;
            let mut n = 0;
            let mut found = false;
            for _ in 0..MAX_DOUBLINGS {
                n += 1;
                if escapes(v, e)? {
                    found = true;
                    break;
                }
                lo = e;
                e += (e - lo0).max(tol) * 2.0;
            }
            if !found {
                return Ok((None, n));
            }
            while e - lo > tol && steps_so_far + n < budget {
                let mid = 0.5 * (lo + e);
                n += 1;
                if escapes(v, mid)? {
                    e = mid;
                } else {
                    lo = mid;
                }
            }
            Ok((Some(e), n))
        };
    // Both orders run the same steps: the result does not depend on the threads.
    let ((caged_at, _, n3), (escape_at, n4)) = match second {
        Some(w) => {
            let (a, b) = std::thread::scope(|s| {
                let a = s.spawn(|| caged_boundary(w));
                let b = escape_boundary(v, known_caged, hi);
                (a.join(), b)
            });
            let a = a.map_err(|_| VerifyError::BadInput("margin thread panicked".into()))??;
            (a, b?)
        }
        None => {
            let a = caged_boundary(v)?;
            let b = escape_boundary(v, known_caged, hi)?;
            (a, b)
        }
    };
    out.caged = caged_at;
    out.verdicts += n3 + n4;
    let Some(e) = escape_at else {
        return Ok(Some(out));
    };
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
