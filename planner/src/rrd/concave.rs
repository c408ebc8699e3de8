//! The concave stage in recordings (DESIGN §5): `concave/pockets` (LineStrips2D: each pocket's
//! stretch of boundary closed by its bridge, labelled with its depth) and `concave/researched`
//! (Points2D: the plan's fingers that were re-searched into a pocket, in their own colour,
//! labelled with the finger index) and `concave/candidates` (Points2D: the pocket candidates of
//! the plan's re-search, coloured by the best fate of a combination holding them), all on the
//! `stage` timeline at the plan stage; the summary line on `pipeline/log` says what was
//! certified on the true object.

use super::layout as L;
use super::log::{Logger, When};
use super::palette::{
    CANDIDATE_REFUTED_COLOR, CANDIDATE_UNTRIED_COLOR, POCKET_COLOR, RESEARCHED_COLOR,
};
use crate::concave::{ConcaveReport, Fate};
use crate::outcome::PlanReport;
use crate::recorder::Stage;
use rerun::components::TextLogLevel;
use rerun::{LineStrips2D, Points2D, TextLog};

fn xy(v: &crate::kernel::Vec2) -> [f32; 2] {
    [v.x as f32, v.y as f32]
}

impl Logger {
    /// Logs the pockets, the re-searched fingers and the certification summary.
    pub(crate) fn concave(&mut self, report: &PlanReport, c: &ConcaveReport) {
        let when = When::Stage(Stage::Plan);
        let strips: Vec<Vec<[f32; 2]>> = c
            .pockets
            .iter()
            .map(|p| {
                let mut s: Vec<[f32; 2]> = p.boundary.iter().map(xy).collect();
                s.push(xy(&p.bridge[0]));
                s
            })
            .collect();
        let labels: Vec<String> = c
            .pockets
            .iter()
            .map(|p| format!("depth {:.4}", p.depth))
            .collect();
        self.emit(
            L::CONCAVE_POCKETS,
            when,
            &LineStrips2D::new(strips)
                .with_colors([POCKET_COLOR])
                .with_labels(labels),
        );
        let (points, names): (Vec<[f32; 2]>, Vec<String>) = report
            .plan()
            .map(|p| {
                p.fingers
                    .iter()
                    .enumerate()
                    .filter(|(_, f)| f.researched)
                    .map(|(k, f)| (xy(&f.position), k.to_string()))
                    .unzip()
            })
            .unwrap_or_default();
        self.emit(
            L::CONCAVE_RESEARCHED,
            when,
            &Points2D::new(points)
                .with_colors([RESEARCHED_COLOR])
                .with_labels(names),
        );
        self.candidates(c);
        self.emit(
            L::PIPELINE_LOG,
            when,
            &TextLog::new(format!("concave: {}", c.note)).with_level(TextLogLevel::from(
                if c.certified {
                    TextLogLevel::INFO
                } else {
                    TextLogLevel::WARN
                },
            )),
        );
    }

    /// `concave/candidates`: every candidate of the plan's re-search's movable fingers.
    fn candidates(&mut self, c: &ConcaveReport) {
        let mut points = Vec::new();
        let mut colors = Vec::new();
        let mut labels = Vec::new();
        if let Some(r) = c.chosen() {
            for (j, &k) in r.movable.iter().enumerate() {
                let Some(list) = r.fingers[k].pocket.and_then(|p| c.candidates.get(p)) else {
                    continue;
                };
                for (i, cand) in list.iter().enumerate() {
                    let fates = r.trials.iter().filter(|t| t.choice[j] == i);
                    let chosen = fates.clone().any(|t| matches!(t.fate, Fate::Chosen { .. }));
                    let verified = fates
                        .clone()
                        .any(|t| !matches!(t.fate, Fate::NotTried | Fate::NotInEquilibrium));
                    let (color, fate) = if chosen {
                        (RESEARCHED_COLOR, "chosen")
                    } else if verified {
                        (CANDIDATE_REFUTED_COLOR, "verified, not certified")
                    } else {
                        (CANDIDATE_UNTRIED_COLOR, "not verified")
                    };
                    points.push(xy(&cand.position));
                    colors.push(color);
                    labels.push(format!("finger {k} #{i}: {fate}"));
                }
            }
        }
        self.emit(
            L::CONCAVE_CANDIDATES,
            When::Stage(Stage::Plan),
            &Points2D::new(points)
                .with_colors(colors)
                .with_labels(labels),
        );
    }
}
