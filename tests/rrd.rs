//! Reads `.rrd` recordings back with Rerun's own reader (the chunk store behind
//! `rerun::dataframe::QueryEngine`) into plain rows the suite can check.

use rerun::dataframe::external::arrow::array::{Array, ArrayRef, LargeStringArray, StringArray};
use rerun::dataframe::external::re_query::StorageEngineLike as _;
use rerun::dataframe::{ChunkStoreConfig, QueryEngine};
use rerun::external::re_log_types::TimeType;
use rerun::{components, ChunkStore, Loggable, StoreKind};
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Timelines Rerun adds by itself (wall clock and log counter): not part of the content.
pub const AUTOMATIC_TIMELINES: [&str; 2] = ["log_time", "log_tick"];

/// One value of a recording's content: entity, times, component identifier, values.
pub type ContentValue = (String, Vec<(String, i64)>, String, ArrayRef);

/// One logged row: an entity, its times and its components (identifier → this row's values).
#[derive(Clone, Debug)]
pub struct Row {
    /// Entity path without the leading `/`.
    pub entity: String,
    /// Whether the row is static (no time).
    pub is_static: bool,
    /// Time on each timeline, without [`AUTOMATIC_TIMELINES`].
    pub times: BTreeMap<String, i64>,
    /// Component identifier (`Points2D:positions`, …) → the row's array.
    pub components: BTreeMap<String, ArrayRef>,
    order: (u64, u64),
}

/// The recording store of one `.rrd` file, decoded.
#[derive(Debug)]
pub struct Recording {
    /// Rerun application id.
    pub app_id: String,
    /// Every row of the recording store, in logging order.
    pub rows: Vec<Row>,
    /// Timeline name → its type, as stored.
    pub timelines: BTreeMap<String, TimeType>,
    /// View classes of the blueprint store(s) in the file (`2D`, `TimeSeries`, …).
    pub blueprint_views: Vec<String>,
}

fn strings(array: &ArrayRef) -> Vec<String> {
    if let Some(a) = array.as_any().downcast_ref::<StringArray>() {
        return a.iter().flatten().map(str::to_string).collect();
    }
    if let Some(a) = array.as_any().downcast_ref::<LargeStringArray>() {
        return a.iter().flatten().map(str::to_string).collect();
    }
    Vec::new()
}

fn store_rows(store: &ChunkStore) -> (Vec<Row>, BTreeMap<String, TimeType>) {
    let mut rows = Vec::new();
    let mut timelines = BTreeMap::new();
    for chunk in store.iter_physical_chunks() {
        let entity = chunk
            .entity_path()
            .to_string()
            .trim_start_matches('/')
            .to_string();
        for (name, column) in chunk.timelines() {
            timelines.insert(name.as_str().to_string(), column.timeline().typ());
        }
        for (i, row_id) in chunk.row_ids().enumerate() {
            let times = chunk
                .timelines()
                .iter()
                .filter(|(name, _)| !AUTOMATIC_TIMELINES.contains(&name.as_str()))
                .map(|(name, column)| (name.as_str().to_string(), column.times_raw()[i]))
                .collect();
            let components = chunk
                .components()
                .iter()
                .filter(|(_, column)| column.list_array.is_valid(i))
                .map(|(id, column)| (id.as_str().to_string(), column.list_array.value(i)))
                .collect();
            let order = row_id.as_u128();
            let order = ((order >> 64) as u64, order as u64);
            rows.push(Row {
                entity: entity.clone(),
                is_static: chunk.is_static(),
                times,
                components,
                order,
            });
        }
    }
    rows.sort_by_key(|r| r.order);
    (rows, timelines)
}

impl Recording {
    /// Decodes `path`; fails unless it holds exactly one recording store.
    pub fn read(path: &Path) -> Result<Self, String> {
        let engines = QueryEngine::from_rrd_filepath(&ChunkStoreConfig::ALL_DISABLED, path)
            .map_err(|e| format!("{}: {e:#}", path.display()))?;
        let mut recording = None;
        let mut blueprint_views = Vec::new();
        for (store_id, engine) in &engines {
            engine.engine.with(|store, _cache| match store_id.kind() {
                StoreKind::Recording => {
                    let (rows, timelines) = store_rows(store);
                    recording.get_or_insert(Vec::new()).push((
                        store_id.application_id().to_string(),
                        rows,
                        timelines,
                    ));
                }
                StoreKind::Blueprint => {
                    for row in store_rows(store).0 {
                        if let Some(class) = row.components.get("ViewBlueprint:class_identifier") {
                            blueprint_views.extend(strings(class));
                        }
                    }
                }
            });
        }
        let mut stores =
            recording.ok_or_else(|| format!("{}: no recording store", path.display()))?;
        if stores.len() != 1 {
            return Err(format!(
                "{}: {} recording stores, expected 1",
                path.display(),
                stores.len()
            ));
        }
        let (app_id, rows, timelines) = stores.remove(0);
        Ok(Self {
            app_id,
            rows,
            timelines,
            blueprint_views,
        })
    }

    /// Entity paths with at least one row (Rerun's own `__properties` excluded).
    pub fn entities(&self) -> BTreeSet<&str> {
        self.rows
            .iter()
            .map(|r| r.entity.as_str())
            .filter(|e| !e.starts_with("__"))
            .collect()
    }

    /// Rows of `entity`, in logging order.
    pub fn rows_of(&self, entity: &str) -> Vec<&Row> {
        self.rows.iter().filter(|r| r.entity == entity).collect()
    }

    /// The single row of `entity`; panics with the entity's name otherwise.
    pub fn only(&self, entity: &str) -> &Row {
        let rows = self.rows_of(entity);
        assert_eq!(
            rows.len(),
            1,
            "{entity}: expected exactly one row, found {}",
            rows.len()
        );
        rows[0]
    }

    /// The content as sorted `(entity, times, component, values)` tuples, without row ids,
    /// automatic timelines or Rerun's own `__properties` (which hold the wall-clock start time):
    /// two runs with the same input and seed must give equal contents.
    pub fn content(&self) -> Vec<ContentValue> {
        let mut out: Vec<_> = self
            .rows
            .iter()
            .filter(|r| !r.entity.starts_with("__"))
            .flat_map(|r| {
                let times: Vec<(String, i64)> =
                    r.times.iter().map(|(k, v)| (k.clone(), *v)).collect();
                r.components
                    .iter()
                    .map(move |(c, a)| (r.entity.clone(), times.clone(), c.clone(), a.clone()))
            })
            .collect();
        // Stable: rows with an equal key stay in logging order.
        out.sort_by(|a, b| (&a.0, &a.1, &a.2).cmp(&(&b.0, &b.1, &b.2)));
        out
    }
}

fn decode<C: Loggable>(row: &Row, component: &str) -> Vec<C> {
    let array = row.components.get(component).unwrap_or_else(|| {
        panic!(
            "{}: no component {component} (has {:?})",
            row.entity,
            row.components.keys()
        )
    });
    C::from_arrow(array)
        .unwrap_or_else(|e| panic!("{}: {component} does not decode: {e}", row.entity))
}

impl Row {
    /// Whether the row has `component`.
    pub fn has(&self, component: &str) -> bool {
        self.components.contains_key(component)
    }

    /// Time on `timeline`.
    pub fn time(&self, timeline: &str) -> Option<i64> {
        self.times.get(timeline).copied()
    }

    /// `Points2D:positions`.
    pub fn positions(&self) -> Vec<[f32; 2]> {
        decode::<components::Position2D>(self, "Points2D:positions")
            .into_iter()
            .map(|p| p.0 .0)
            .collect()
    }

    /// `Points3D:positions`.
    pub fn positions3d(&self) -> Vec<[f32; 3]> {
        decode::<components::Position3D>(self, "Points3D:positions")
            .into_iter()
            .map(|p| p.0 .0)
            .collect()
    }

    /// `Mesh3D:vertex_positions`.
    pub fn mesh_positions(&self) -> Vec<[f32; 3]> {
        decode::<components::Position3D>(self, "Mesh3D:vertex_positions")
            .into_iter()
            .map(|p| p.0 .0)
            .collect()
    }

    /// `LineStrips3D:strips`.
    pub fn strips3d(&self) -> Vec<Vec<[f32; 3]>> {
        decode::<components::LineStrip3D>(self, "LineStrips3D:strips")
            .into_iter()
            .map(|s| s.0.into_iter().map(|v| v.0).collect())
            .collect()
    }

    /// `LineStrips2D:strips`.
    pub fn strips(&self) -> Vec<Vec<[f32; 2]>> {
        decode::<components::LineStrip2D>(self, "LineStrips2D:strips")
            .into_iter()
            .map(|s| s.0.into_iter().map(|v| v.0).collect())
            .collect()
    }

    /// `Arrows2D:vectors`.
    pub fn vectors(&self) -> Vec<[f32; 2]> {
        decode::<components::Vector2D>(self, "Arrows2D:vectors")
            .into_iter()
            .map(|v| v.0 .0)
            .collect()
    }

    /// The single value of `Scalars:scalars`.
    pub fn scalar(&self) -> f64 {
        let v = decode::<components::Scalar>(self, "Scalars:scalars");
        assert_eq!(v.len(), 1, "{}: expected one scalar", self.entity);
        v[0].0 .0
    }

    /// Text components (`TextDocument:text`, `TextLog:text`, `Points2D:labels`, …).
    pub fn texts(&self, component: &str) -> Vec<String> {
        decode::<components::Text>(self, component)
            .into_iter()
            .map(|t| t.0.to_string())
            .collect()
    }

    /// Radii of `Points2D:radii` (negative: UI points).
    pub fn radii(&self, component: &str) -> Vec<f32> {
        decode::<components::Radius>(self, component)
            .into_iter()
            .map(|r| r.0 .0)
            .collect()
    }

    /// Colours of `component` as RGBA.
    pub fn colors(&self, component: &str) -> Vec<[u8; 4]> {
        decode::<components::Color>(self, component)
            .into_iter()
            .map(|c| c.to_array())
            .collect()
    }
}
