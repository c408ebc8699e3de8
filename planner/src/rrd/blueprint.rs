//! The default blueprint stored in every recording: the 2D scene on the left; the search's time
//! series, the plan summary and the text log on the right.

use super::layout;
use rerun::blueprint::{
    Blueprint, ContainerLike, Horizontal, Spatial2DView, TextDocumentView, TextLogView, TimePanel,
    TimeSeriesView, Vertical,
};

/// The layout a recording opens in (sent as the application's default blueprint, so a layout
/// the user has saved for the application still wins).
pub fn default_blueprint() -> Blueprint {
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
    let search = TimeSeriesView::new("search").with_origin("/search");
    let summary =
        TextDocumentView::new("plan summary").with_origin(format!("/{}", layout::PLAN_SUMMARY));
    let log = TextLogView::new("log").with_origin("/").with_contents([
        format!("+ /{}", layout::PIPELINE_LOG),
        format!("+ /{}", layout::SIM_VERDICT),
    ]);
    let right = Vertical::new([ContainerLike::from(search), summary.into(), log.into()])
        .with_row_shares([0.4, 0.35, 0.25]);
    Blueprint::new(
        Horizontal::new([ContainerLike::from(scene), right.into()]).with_column_shares([0.6, 0.4]),
    )
    .with_time_panel(TimePanel::new().with_timeline(layout::STAGE))
}
