//! The triangle arrays a renderer uploads.

/// Triangles ready for drawing: per-vertex attributes and a triangle list whose front
/// faces are counter-clockwise.
#[derive(Clone, Default, PartialEq)]
pub struct MeshData {
    /// Positions in object space, relative to `origin`.
    pub positions: Vec<[f32; 3]>,
    /// Normals in object space (unit length for built-in meshes; as written for OBJ `vn`).
    pub normals: Vec<[f32; 3]>,
    /// Per-vertex colours; white where the mesh has none.
    pub colors: Vec<[f32; 3]>,
    /// Texture coordinates, (0, 0) at the image's top-left texel corner; zero where the
    /// mesh has none.
    pub uvs: Vec<[f32; 2]>,
    /// Three indices per triangle.
    pub indices: Vec<u32>,
    /// The object-space point the positions are relative to, in f64: an OBJ's first
    /// vertex, so that a model far from its file's origin (a georeferenced scan at 4.2e6)
    /// keeps f32's precision in its positions; zero for the built-in meshes. Object space
    /// is `origin + position`; a renderer folds it into the model matrix in f64.
    pub origin: [f64; 3],
    /// MikkTSpace tangents (xyz, and the bitangent's sign in w), one per vertex; empty
    /// unless [`crate::tangents::with_tangents`] made them (a normal map is drawn on it).
    pub tangents: Vec<[f32; 4]>,
}

impl MeshData {
    /// Appends a white vertex and returns its index.
    pub fn push_vertex(&mut self, position: [f64; 3], normal: [f64; 3], uv: [f64; 2]) -> u32 {
        self.positions.push(position.map(|c| c as f32));
        self.normals.push(normal.map(|c| c as f32));
        self.colors.push([1.0; 3]);
        self.uvs.push(uv.map(|c| c as f32));
        (self.positions.len() - 1) as u32
    }

    /// Appends a triangle of existing vertices.
    pub fn push_triangle(&mut self, a: u32, b: u32, c: u32) {
        self.indices.extend([a, b, c]);
    }

    /// How many triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Vertex `i`'s position in object space (`origin + positions[i]`), in f64.
    pub fn object_position(&self, i: usize) -> [f64; 3] {
        let p = self.positions[i];
        [0, 1, 2].map(|k| self.origin[k] + f64::from(p[k]))
    }

    /// How many vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// The triangles of `indices` (a range of `self.indices`, such as a part's) as a mesh
    /// of its own, holding only the vertices they use, in order of first use.
    pub fn part(&self, indices: std::ops::Range<u32>) -> MeshData {
        let mut part = MeshData {
            origin: self.origin,
            ..MeshData::default()
        };
        let mut new_index = vec![u32::MAX; self.positions.len()];
        for &i in &self.indices[indices.start as usize..indices.end as usize] {
            let slot = &mut new_index[i as usize];
            if *slot == u32::MAX {
                *slot = part.positions.len() as u32;
                let i = i as usize;
                part.positions.push(self.positions[i]);
                part.normals.push(self.normals[i]);
                part.colors.push(self.colors[i]);
                part.uvs.push(self.uvs[i]);
                if let Some(&t) = self.tangents.get(i) {
                    part.tangents.push(t);
                }
            }
            part.indices.push(*slot);
        }
        part
    }
}

/// Counts, not contents: a mesh can hold millions of vertices.
impl std::fmt::Debug for MeshData {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MeshData")
            .field("vertices", &self.vertex_count())
            .field("triangles", &self.triangle_count())
            .finish()
    }
}
