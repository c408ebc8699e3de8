//! The default blueprint stored in every recording, chosen from what the recording holds so that
//! the file is useful the moment it opens in Rerun's viewer: no empty or erroring view.
//!
//! - Left: the 2D scene (shape, pivots, C-space, margins, fingers, the GA population and the
//!   physics replay).
//! - Right: the plan summary and the text log; with a GA search (`search/*` on `generation`)
//!   also the search, as a bar chart of the best margin per generation (`search/history`, at the
//!   `search` stage, so it shows on the `stage` timeline the file opens on) and a hidden time
//!   series view of `search/*` (show it from the blueprint panel after switching the time
//!   panel to `generation`).
//! - The time panel opens on `sim_time` when the recording holds a physics replay (the object
//!   and fingers are drawn where the replay ends), otherwise on `stage`; the blueprint and
//!   selection panels start collapsed so the scene has the room.

use super::layout;
use rerun::blueprint::components::PanelState;
use rerun::blueprint::{
    BarChartView, Blueprint, BlueprintPanel, ContainerLike, Horizontal, SelectionPanel,
    Spatial2DView, TextDocumentView, TextLogView, TimePanel, TimeSeriesView, Vertical,
};

/// What a recording holds, as far as its layout is concerned.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Contents {
    /// GA generations were logged (`search/*` on `generation`, `search/history`).
    pub generations: bool,
    /// A physics replay was logged (`sim/*` on `sim_time`).
    pub replay: bool,
    /// A 3D plan was logged (`world/*`, `cspace/certificate`): the 3D layout of
    /// [`super::spatial::spatial_blueprint`].
    pub spatial: bool,
}

/// The layout a recording with `contents` opens in (sent when the recording is finished, as the
/// active and default blueprint: by then the viewer has made a heuristic layout, which a default
/// alone would not replace).
pub fn default_blueprint(contents: Contents) -> Blueprint {
    if contents.spatial {
        return super::spatial::spatial_blueprint(contents);
    }
    let scene = Spatial2DView::new("scene").with_origin("/").with_contents([
        "+ /shape/**",
        "+ /pivots",
        "+ /cspace/**",
        "+ /margin/**",
        "+ /plan/fingers",
        "+ /search/population",
        "+ /sim/object",
        "+ /sim/fingers",
    ]);
    let summary =
        TextDocumentView::new("plan summary").with_origin(format!("/{}", layout::PLAN_SUMMARY));
    let log = TextLogView::new("log").with_origin("/").with_contents([
        format!("+ /{}", layout::PIPELINE_LOG),
        format!("+ /{}", layout::SIM_VERDICT),
    ]);
    let right = if contents.generations {
        let history = BarChartView::new("search: best margin per generation")
            .with_origin(format!("/{}", layout::SEARCH_HISTORY));
        // Hidden: on the `stage` timeline it would be empty; shown from the blueprint panel
        // after switching the time panel to `generation`.
        let series = TimeSeriesView::new("search (generation timeline)")
            .with_origin("/search")
            .with_contents([
                format!("+ /{}", layout::SEARCH_BEST_MARGIN),
                format!("+ /{}", layout::SEARCH_MEAN_MARGIN),
                format!("+ /{}", layout::SEARCH_BEST_SCATTER),
            ])
            .with_visible(false);
        Vertical::new([
            ContainerLike::from(history),
            series.into(),
            summary.into(),
            log.into(),
        ])
        .with_row_shares([0.35, 0.0, 0.4, 0.25])
    } else {
        Vertical::new([ContainerLike::from(summary), log.into()]).with_row_shares([0.6, 0.4])
    };
    let timeline = if contents.replay {
        layout::SIM_TIME
    } else {
        layout::STAGE
    };
    Blueprint::new(
        Horizontal::new([ContainerLike::from(scene), right.into()])
            .with_column_shares([0.62, 0.38]),
    )
    .with_time_panel(TimePanel::new().with_timeline(timeline))
    .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
    .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
}
