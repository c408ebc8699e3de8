//! A small pure-egui file picker (no native dialog, no GTK): browse folders, pick a `.json`
//! or `.png` shape file, a `.pcd` depth frame or an `.obj` / `.stl` mesh, or type a path.

use std::path::{Path, PathBuf};

/// The open-file window's state.
#[derive(Clone, Debug, Default)]
pub struct FileDialog {
    /// Whether the window is open.
    pub open: bool,
    /// Folder listed.
    pub folder: PathBuf,
    /// Typed path.
    pub typed: String,
}

impl FileDialog {
    /// Opens the window at `folder` (the current directory when `None`).
    pub fn show_at(&mut self, folder: Option<&Path>) {
        self.open = true;
        self.folder = folder
            .map(Path::to_path_buf)
            .or_else(|| std::env::current_dir().ok())
            .unwrap_or_else(|| PathBuf::from("."));
    }

    /// Draws the window; returns a picked file.
    pub fn ui(&mut self, ctx: &egui::Context) -> Option<PathBuf> {
        if !self.open {
            return None;
        }
        let mut picked = None;
        let mut open = self.open;
        egui::Window::new("Open shape")
            .open(&mut open)
            .default_size([420.0, 360.0])
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    if ui.button("up").clicked() {
                        if let Some(p) = self.folder.parent() {
                            self.folder = p.to_path_buf();
                        }
                    }
                    ui.monospace(self.folder.display().to_string());
                });
                ui.separator();
                egui::ScrollArea::vertical()
                    .max_height(240.0)
                    .show(ui, |ui| {
                        for (path, is_dir) in list(&self.folder) {
                            let name = path
                                .file_name()
                                .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
                            let label = if is_dir { format!("[{name}]") } else { name };
                            if ui.selectable_label(false, label).clicked() {
                                if is_dir {
                                    self.folder = path;
                                } else {
                                    picked = Some(path);
                                }
                            }
                        }
                    });
                ui.separator();
                ui.horizontal(|ui| {
                    let l = ui.label("path");
                    ui.text_edit_singleline(&mut self.typed).labelled_by(l.id);
                    if ui.button("Open").clicked() && !self.typed.trim().is_empty() {
                        picked = Some(PathBuf::from(self.typed.trim()));
                    }
                });
            });
        self.open = open && picked.is_none();
        picked
    }
}

/// Folders, then `.json` / `.png` / `.pcd` / `.obj` / `.stl` files, sorted by name.
fn list(folder: &Path) -> Vec<(PathBuf, bool)> {
    let Ok(entries) = std::fs::read_dir(folder) else {
        return Vec::new();
    };
    let mut out: Vec<(PathBuf, bool)> = entries
        .filter_map(Result::ok)
        .map(|e| (e.path(), e.path().is_dir()))
        .filter(|(p, dir)| {
            *dir || p.extension().and_then(|e| e.to_str()).is_some_and(|e| {
                let e = e.to_ascii_lowercase();
                matches!(e.as_str(), "json" | "png" | "pcd" | "obj" | "stl")
            })
        })
        .filter(|(p, _)| {
            !p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with('.'))
        })
        .collect();
    out.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    out
}
