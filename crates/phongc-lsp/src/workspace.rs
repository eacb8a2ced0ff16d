//! The program an editor is working on: every `.phong` file under the workspace's
//! folders, with the open documents' texts in place of what is on disk, checked together
//! (so a material defined in one file and used in another resolves), and analysed again
//! only when something changed.

use crate::index::{self, FileIndex};
use crate::text::Lines;
use phongc_front::ast::File;
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

/// One `.phong` file of the program.
pub struct Document {
    /// Its path.
    pub path: PathBuf,
    /// Its URI.
    pub uri: String,
    /// Its text (the editor's, where it is open).
    pub text: String,
    /// Its lines.
    pub lines: Lines,
    /// Its syntax tree.
    pub ast: File,
    /// What it defines and names.
    pub index: FileIndex,
    /// Whether it is a copy of the built-in library (`shaders/materials.phong` in a
    /// checkout), which the compiler does not load twice.
    pub is_library: bool,
}

/// The program, checked.
pub struct Analysis {
    /// The compilation: diagnostics and the checked program.
    pub compilation: phongc::Compilation,
    /// Every file, in the order given to the compiler.
    pub documents: Vec<Document>,
    /// Each document by the name the compiler knows it by.
    by_name: HashMap<String, usize>,
    /// The built-in library's syntax tree and index, for materials no file defines.
    pub library: (File, FileIndex),
}

impl Analysis {
    /// The document a span's file is, if it is one of the program's files.
    pub fn document_of(&self, file: phongc_front::FileId) -> Option<&Document> {
        let name = self.compilation.sources.name(file);
        self.by_name.get(name).map(|&i| &self.documents[i])
    }

    /// The document at `path`.
    pub fn document(&self, path: &Path) -> Option<&Document> {
        self.documents.iter().find(|d| d.path == path)
    }
}

/// The workspace: its folders, its open documents, and the latest analysis.
#[derive(Default)]
pub struct Workspace {
    /// The folders whose `.phong` files make the program.
    pub roots: Vec<PathBuf>,
    open: BTreeMap<PathBuf, String>,
    analysis: Option<Analysis>,
}

fn parse(text: &str) -> File {
    let mut ignored = Vec::new();
    phongc_front::parse(0, text, &mut ignored)
}

impl Workspace {
    /// The editor's text of `path` (opened or changed).
    pub fn set(&mut self, path: PathBuf, text: String) {
        self.open.insert(path, text);
        self.analysis = None;
    }

    /// `path` closed: the file on disk counts again.
    pub fn close(&mut self, path: &Path) {
        self.open.remove(path);
        self.analysis = None;
    }

    /// A file changed on disk.
    pub fn changed_on_disk(&mut self) {
        self.analysis = None;
    }

    /// The analysis of the program as it is now.
    pub fn analysis(&mut self) -> &Analysis {
        if self.analysis.is_none() {
            self.analysis = Some(self.analyse());
        }
        self.analysis.as_ref().expect("analysed")
    }

    /// The directories the program may read meshes, textures and libraries in: the
    /// workspace folders; with none, the folders of the open documents. A document the
    /// editor opens elsewhere is checked with the program (its text is the editor's, so
    /// nothing is read for it), but whatever it names outside is an E0021, not a read.
    fn confinement(&self) -> phongc::Confinement {
        let folders: Vec<&Path> = if self.roots.is_empty() {
            self.open.keys().filter_map(|p| p.parent()).collect()
        } else {
            self.roots.iter().map(PathBuf::as_path).collect()
        };
        let mut dirs: Vec<PathBuf> = folders
            .into_iter()
            .filter_map(|d| d.canonicalize().ok())
            .collect();
        dirs.sort();
        dirs.dedup();
        phongc::Confinement::Workspace(dirs)
    }

    fn analyse(&self) -> Analysis {
        let mut paths: Vec<PathBuf> = self
            .roots
            .iter()
            .filter_map(|root| phongc::phong_files(std::slice::from_ref(root)).ok())
            .flatten()
            .collect();
        for path in self.open.keys() {
            if !paths.contains(path) {
                paths.push(path.clone());
            }
        }
        let mut documents = Vec::new();
        for path in paths {
            let text = match self.open.get(&path) {
                Some(text) => text.clone(),
                None => match std::fs::read_to_string(&path) {
                    Ok(text) if text.len() <= phongc::limits::MAX_SOURCE_BYTES => text,
                    _ => continue,
                },
            };
            let ast = parse(&text);
            documents.push(Document {
                uri: crate::uri::from_path(&path),
                lines: Lines::new(&text),
                index: index::index(&ast),
                is_library: text == phongc::LIBRARY_SOURCE,
                ast,
                text,
                path,
            });
        }
        let sources = documents
            .iter()
            .map(|d| phongc::Source {
                name: d.path.display().to_string(),
                text: d.text.clone(),
                dir: d.path.parent().map(Path::to_path_buf).unwrap_or_default(),
            })
            .collect();
        // `model = auto` objects are not measured: they get the per-pixel model, and the
        // editor gets its answer without a render.
        let options = phongc::CompileOptions {
            auto_scenes: Some(Vec::new()),
            confinement: Some(self.confinement()),
            ..Default::default()
        };
        let compilation = phongc::compile_with(sources, &options);
        let by_name = documents
            .iter()
            .enumerate()
            .map(|(i, d)| (d.path.display().to_string(), i))
            .collect();
        let library = parse(phongc::LIBRARY_SOURCE);
        let library_index = index::index(&library);
        Analysis {
            compilation,
            documents,
            by_name,
            library: (library, library_index),
        }
    }
}
