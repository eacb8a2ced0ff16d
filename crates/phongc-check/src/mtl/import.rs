//! `phongc import`: an MTL library written as `.phong` materials, through the front
//! end's printer, so that what it writes always reads back.

use super::images::Images;
use super::{Site, convert};
use crate::program::{Addressing, Channel, Coefficient, DataMap, ScalarMap};
use phongc_front::ast::{BinaryOp, Block, Expr};
use phongc_front::names::identifier;
use phongc_front::{BlockKind, Diagnostic, Printer, Span, UniqueNames};
use phongc_mesh::{MtlError, MtlFile, read_mtl};
use std::path::Path;

/// A material library written as `.phong` materials: what `phongc import` prints.
#[derive(Clone, Debug, PartialEq)]
pub struct Imported {
    /// The `.phong` text: one `material` per library material, each named as
    /// `material = mtl` looks it up (the MTL name as an identifier), with texture paths
    /// relative to the library's directory.
    pub text: String,
    /// What the conversion read but did not apply (the W0005 and E0021 messages), and the
    /// materials it could not write.
    pub notes: Vec<String>,
}

/// The materials of the MTL library at `path` as `.phong` text: drawn in place of the
/// library's (`material = mtl` takes a program material of a part's name first), they
/// give the same image, and they can be edited.
pub fn import_mtl(path: &Path) -> Result<Imported, MtlError> {
    Ok(import_mtl_file(path, &read_mtl(path)?))
}

/// [`import_mtl`] of a library already read from `path` (its maps are found beside it).
pub fn import_mtl_file(path: &Path, file: &MtlFile) -> Imported {
    let mut diagnostics: Vec<Diagnostic> = Vec::new();
    // No mesh names this library: its notes are located nowhere.
    let site = Site {
        mesh: Span::SYNTHETIC,
        material: Span::SYNTHETIC,
    };
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut out = Printer::new();
    out.comment(&format!(
        "Imported from `{}` by `phongc import`.\n\
         Texture paths are relative to its directory: keep this file beside it. Each\n\
         name is the MTL name as an identifier, which `material = mtl` takes in place\n\
         of the library's material of that name.",
        path.display()
    ));
    for warning in &file.warnings {
        diagnostics.push(super::not_applied(site, format!("{warning}")));
    }
    let mut names = UniqueNames::new();
    let mut images = Images::default();
    let mut unwritten = Vec::new();
    for m in &file.materials {
        let name = names.claim(&identifier(&m.name));
        out.blank_line();
        let Some((material, unlit)) =
            convert::convert(&mut diagnostics, site, (path, m), None, &mut images)
        else {
            out.comment(&format!(
                "`{}`: not imported (a map file cannot be used)",
                m.name
            ));
            continue;
        };
        if name != m.name {
            match m.name.as_str() {
                "" => out.comment("the library's material with no name (`newmtl` alone)"),
                written => out.comment(&format!("`{written}` in the library")),
            }
        }
        if unlit {
            out.comment("illum 0: `material = mtl` draws this part unlit");
        }
        if let Some(t) = convert::uv_transform(m) {
            out.comment(&format!(
                "its map's -s {} {} -o {} {} move the part's texture coordinates (kept by `material = mtl`)",
                t.scale[0], t.scale[1], t.offset[0], t.offset[1]
            ));
        }
        let files = Files { dir };
        let block = Block::new(BlockKind::Material, Some(&name))
            .with("emissive", files.coefficient(&material.emissive))
            .with("ambient", files.coefficient(&material.ambient))
            .with("diffuse", files.coefficient(&material.diffuse))
            .with("specular", files.coefficient(&material.specular))
            // `texture(…)` reads a shininess map's red and an opacity map's alpha unless
            // another channel is named.
            .with(
                "shininess",
                files.scalar(material.shininess, &material.shininess_map, Channel::Red),
            )
            .with(
                "alpha",
                files.scalar(material.alpha, &material.alpha_map, Channel::Alpha),
            )
            .with_some("alpha_cutoff", material.alpha_cutoff.map(Expr::number))
            .with_some(
                "normal",
                material
                    .normal_map
                    .as_ref()
                    .map(|n| Expr::call("normal_map", files.map(n))),
            )
            .with_some(
                "bump",
                material.bump_map.as_ref().map(|b| {
                    let mut args = vec![files.path(&b.map), Expr::number(b.scale)];
                    args.extend(files.addressing(b.map.addressing));
                    if b.channel != Channel::Red {
                        args.push(Expr::name(b.channel.keyword()));
                    }
                    Expr::call("bump_map", args)
                }),
            );
        if let Err(e) = out.block(&block) {
            out.comment(&format!("`{}`: not imported: {e}", m.name));
            unwritten.push(format!("material `{}` is not imported: {e}", m.name));
        }
    }
    Imported {
        text: out.finish(),
        notes: diagnostics
            .into_iter()
            .map(|d| d.message)
            .chain(unwritten)
            .collect(),
    }
}

/// How the imported text names a map's file: relative to the library's directory.
struct Files<'a> {
    dir: &'a Path,
}

impl Files<'_> {
    fn path(&self, map: &DataMap) -> Expr {
        let relative = map.path.strip_prefix(self.dir).unwrap_or(&map.path);
        Expr::string(relative.display().to_string())
    }

    fn addressing(&self, addressing: Addressing) -> Option<Expr> {
        match addressing {
            Addressing::Repeat => None,
            Addressing::ClampToEdge => Some(Expr::name("clamp")),
        }
    }

    /// A map's file and, where it is not `repeat`, its addressing.
    fn map(&self, map: &DataMap) -> Vec<Expr> {
        std::iter::once(self.path(map))
            .chain(self.addressing(map.addressing))
            .collect()
    }

    fn coefficient(&self, c: &Coefficient) -> Expr {
        match c {
            Coefficient::Constant(v) | Coefficient::VertexColor(v) => Expr::rgb(*v),
            Coefficient::Texture {
                path,
                scale,
                addressing,
            } => {
                let map = DataMap {
                    path: path.clone(),
                    addressing: *addressing,
                };
                Expr::binary(
                    BinaryOp::Mul,
                    Expr::rgb(*scale),
                    Expr::call("texture", self.map(&map)),
                )
            }
        }
    }

    /// A number, or a number times its map, naming the channel where it is not `default`.
    fn scalar(&self, n: f64, map: &Option<ScalarMap>, default: Channel) -> Expr {
        match map {
            None => Expr::number(n),
            Some(m) => {
                let mut args = self.map(&m.map);
                if m.channel != default {
                    args.push(Expr::name(m.channel.keyword()));
                }
                Expr::binary(BinaryOp::Mul, Expr::number(n), Expr::call("texture", args))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parses(text: &str) {
        let mut diagnostics = Vec::new();
        phongc_front::parse(0, text, &mut diagnostics);
        assert!(diagnostics.is_empty(), "{text}\n{diagnostics:?}");
    }

    /// A file name the language's strings cannot hold (they have no escapes) costs its
    /// material, with a note, and nothing else: the text still reads back.
    #[test]
    fn a_map_whose_name_a_string_cannot_hold_is_left_out_with_a_note() {
        let dir = tempfile::tempdir().unwrap();
        let png = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders/scenes/bands.png");
        for name in ["a\"b.png", "ok.png"] {
            std::fs::copy(&png, dir.path().join(name)).unwrap();
        }
        let mtl = dir.path().join("quotes.mtl");
        std::fs::write(
            &mtl,
            "newmtl quoted\nKd 1 1 1\nmap_Kd a\"b.png\nnewmtl fine\nKd 0.5 0.5 0.5\nmap_Kd ok.png\n",
        )
        .unwrap();
        let imported = import_mtl(&mtl).unwrap();
        parses(&imported.text);
        assert!(
            imported.text.contains("// `quoted`: not imported: "),
            "{}",
            imported.text
        );
        assert!(
            !imported.text.contains("material quoted"),
            "{}",
            imported.text
        );
        assert!(
            imported
                .text
                .contains("material fine {\n    emissive = rgb(0.0, 0.0, 0.0)\n"),
            "{}",
            imported.text
        );
        assert!(
            imported
                .text
                .contains("diffuse = rgb(0.5, 0.5, 0.5) * texture(\"ok.png\")"),
            "{}",
            imported.text
        );
        assert_eq!(
            imported
                .notes
                .iter()
                .filter(|n| n.contains("material `quoted` is not imported"))
                .count(),
            1,
            "{:?}",
            imported.notes
        );
    }

    /// A shininess map under a material with no specular term scales nothing: said (it
    /// is still read, for a `.phong` material that gives the part a specular term).
    #[test]
    fn a_shininess_map_without_a_specular_term_is_said_to_have_no_effect() {
        let dir = tempfile::tempdir().unwrap();
        let png = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders/scenes/bands.png");
        std::fs::copy(&png, dir.path().join("rough.png")).unwrap();
        let mtl = dir.path().join("dull.mtl");
        std::fs::write(
            &mtl,
            "newmtl dull\nKd 0.5 0.5 0.5\nKs 0 0 0\nNs 20\nmap_Ns rough.png\n",
        )
        .unwrap();
        let imported = import_mtl(&mtl).unwrap();
        parses(&imported.text);
        assert!(
            imported
                .notes
                .iter()
                .any(|n| n.contains("`map_Ns` has no effect: material `dull` has no specular term")),
            "{:?}",
            imported.notes
        );
        assert!(
            imported
                .text
                .contains("    shininess = 20.0 * texture(\"rough.png\", luminance)\n"),
            "{}",
            imported.text
        );
    }

    /// Names that are not identifiers, twice the same once made one, and a library read
    /// from bytes: every material is written, and the text reads back.
    #[test]
    fn names_are_made_identifiers_and_unique() {
        let file = phongc_mesh::parse_mtl(
            b"newmtl Material.001\nKd 1 0 0\nnewmtl Material_001\nKd 0 1 0\nnewmtl\nKd 0 0 1\nNs 1e300\n",
        )
        .unwrap();
        let imported = import_mtl_file(Path::new("nowhere/lib.mtl"), &file);
        parses(&imported.text);
        for name in [
            "material Material_001 {",
            "material Material_001_2 {",
            "material unnamed {",
        ] {
            assert!(imported.text.contains(name), "{name}: {}", imported.text);
        }
        assert!(
            imported.text.contains("shininess = 1e300"),
            "{}",
            imported.text
        );
    }
}
