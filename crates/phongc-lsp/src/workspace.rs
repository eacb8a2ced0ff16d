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
    /// Each document by the file id the compiler gave it.
    by_file: HashMap<phongc_front::FileId, usize>,
    /// The built-in library's syntax tree and index, for materials no file defines.
    pub library: (&'static File, FileIndex),
}

impl Analysis {
    /// The document a span's file is, if it is one of the program's files.
    pub fn document_of(&self, file: phongc_front::FileId) -> Option<&Document> {
        self.by_file.get(&file).map(|&i| &self.documents[i])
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
    roots: Vec<PathBuf>,
    open: BTreeMap<PathBuf, String>,
    /// The texts of the files read from disk, kept until the editor says one changed
    /// (`didSave`, `didChangeWatchedFiles`): an edit in one document reads no file.
    disk: HashMap<PathBuf, Option<String>>,
    /// The `.phong` files under the folders, listed once until a watched file changes (a
    /// file made or removed is one).
    listed: Option<Vec<PathBuf>>,
    analysis: Option<Analysis>,
}

/// A syntax tree the compiler does not keep (the library itself, or a file identical to
/// it), parsed once per process.
fn library_syntax() -> &'static File {
    static LIBRARY: std::sync::OnceLock<File> = std::sync::OnceLock::new();
    LIBRARY.get_or_init(|| {
        let mut ignored = Vec::new();
        phongc_front::parse(0, phongc::LIBRARY_SOURCE, &mut ignored)
    })
}

impl Workspace {
    /// The folders whose `.phong` files make the program (the editor's workspace folders).
    pub fn set_roots(&mut self, roots: Vec<PathBuf>) {
        self.roots = roots;
        self.listed = None;
        self.analysis = None;
    }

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

    /// Files changed on disk (`None`: any may have): their texts are read again.
    pub fn changed_on_disk(&mut self, paths: Option<&[PathBuf]>) {
        match paths {
            Some(paths) => {
                for path in paths {
                    self.disk.remove(path);
                }
            }
            None => self.disk.clear(),
        }
        self.listed = None;
        self.analysis = None;
    }

    /// The text of `path` on disk, read once until it changes; `None` where it cannot be
    /// read or is over the size limit.
    fn disk_text(&mut self, path: &Path) -> Option<String> {
        self.disk
            .entry(path.to_path_buf())
            .or_insert_with(|| {
                std::fs::read_to_string(path)
                    .ok()
                    .filter(|text| text.len() <= phongc::limits::MAX_SOURCE_BYTES)
            })
            .clone()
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

    fn analyse(&mut self) -> Analysis {
        let roots = &self.roots;
        let mut paths: Vec<PathBuf> = self
            .listed
            .get_or_insert_with(|| {
                roots
                    .iter()
                    .filter_map(|root| phongc::phong_files(std::slice::from_ref(root)).ok())
                    .flatten()
                    .collect()
            })
            .clone();
        for path in self.open.keys() {
            if !paths.contains(path) {
                paths.push(path.clone());
            }
        }
        let mut texts = Vec::new();
        for path in paths {
            let text = match self.open.get(&path) {
                Some(text) => text.clone(),
                None => match self.disk_text(&path) {
                    Some(text) => text,
                    None => continue,
                },
            };
            texts.push((path, text));
        }
        let sources = texts
            .iter()
            .map(|(path, text)| phongc::Source {
                name: path.display().to_string(),
                text: text.clone(),
                dir: path.parent().map(Path::to_path_buf).unwrap_or_default(),
            })
            .collect();
        // `model = auto` objects are not measured: they get the per-pixel model, and the
        // editor gets its answer without a render.
        let options = phongc::CompileOptions {
            auto_scenes: Some(Vec::new()),
            confinement: Some(self.confinement()),
            // The documents take the compiler's trees: nothing is parsed twice.
            keep_syntax: true,
            ..Default::default()
        };
        let mut compilation = phongc::compile_with(sources, &options);
        let trees = compilation.take_syntax();
        let mut by_file = HashMap::new();
        let mut documents = Vec::with_capacity(texts.len());
        for ((path, text), tree) in texts.into_iter().zip(trees) {
            let (ast, is_library) = match tree {
                Some((file, ast)) => {
                    by_file.insert(file, documents.len());
                    (ast, false)
                }
                // The library itself, which the compiler does not load twice.
                None => (library_syntax().clone(), true),
            };
            documents.push(Document {
                uri: crate::uri::from_path(&path),
                lines: Lines::new(&text),
                index: index::index(&ast),
                is_library,
                ast,
                text,
                path,
            });
        }
        let library = library_syntax();
        let library_index = index::index(library);
        Analysis {
            compilation,
            documents,
            by_file,
            library: (library, library_index),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn material_names(analysis: &Analysis) -> Vec<String> {
        analysis
            .documents
            .iter()
            .flat_map(|d| d.ast.blocks.iter())
            .filter_map(|b| b.name.as_ref().map(|n| n.name.clone()))
            .collect()
    }

    /// An unopened file is read once: an edit elsewhere takes its kept text, and only the
    /// watcher's word (or a save) reads it again. Its tree is the compiler's own (the
    /// diagnostics' file ids find their documents).
    #[test]
    fn an_unopened_file_is_read_again_only_when_the_watcher_says_it_changed() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.phong"), dir.path().join("b.phong"));
        std::fs::write(&a, "material first : ruby { shininess = 10 }\n").unwrap();
        std::fs::write(&b, "material other : jade { }\n").unwrap();
        let mut workspace = Workspace::default();
        workspace.set_roots(vec![dir.path().to_path_buf()]);
        assert_eq!(material_names(workspace.analysis()), ["first", "other"]);

        std::fs::write(&a, "material second : ruby { shininess = -1 }\n").unwrap();
        workspace.set(b.clone(), "material edited : jade { }\n".into());
        assert_eq!(material_names(workspace.analysis()), ["first", "edited"]);

        workspace.changed_on_disk(Some(std::slice::from_ref(&a)));
        let analysis = workspace.analysis();
        assert_eq!(material_names(analysis), ["second", "edited"]);
        let error = analysis
            .compilation
            .diagnostics
            .iter()
            .find(|d| d.code == phongc::Code::OutOfRange)
            .expect("shininess = -1 is out of range");
        let document = analysis.document_of(error.primary.span.file).unwrap();
        assert_eq!(document.path, a);
    }
}
