//! What a host of phongc's shaders computes at run time, each frame, without the compiler
//! or a GPU API: which lights each cluster of the view frustum visits
//! ([`ClusterGrid::build`]: the windowed lights that reach it, and the lights without a
//! range that its error budget does not leave out), where a light falls under half a level
//! ([`range`]), the per-frame vectors ([`frame`]), the
//! camera and object matrices ([`matrices`]), the lights' records ([`LightRecord`]) and
//! each texture's mip chain ([`texture::mip_chain`]), as plain data an engine uploads
//! however it draws.
//!
//! ```
//! use phongc_host::{ClusterGrid, ClusterLight, FrustumCamera, HALF_LEVEL};
//! let camera = FrustumCamera::look_at([0.0, 0.0, 5.0], [0.0; 3], [0.0, 1.0, 0.0], 45.0, 16.0 / 9.0, 0.1, 100.0);
//! let lights = [
//!     ClusterLight::directional([0.0, -1.0, 0.0], [[0.0; 3], [1.0; 3], [1.0; 3]]), // the sun
//!     ClusterLight::at([0.0, 0.0, 0.0], 2.0),                       // a lamp with range 2
//!     ClusterLight::fading([9.0, 0.0, 0.0], [1.0, 0.0, 1.0], [[0.0; 3], [1.0; 3], [1.0; 3]]), // OpenGL's
//! ];
//! let lists = ClusterGrid::default().build(&camera, &lights, HALF_LEVEL);
//! assert_eq!(lists.lights_of(0).first(), Some(&0)); // the directional light is everywhere
//! ```

#![warn(missing_docs)]

mod budget;
mod clusters;
pub mod frame;
mod lights;
pub mod matrices;
mod range;
mod records;
mod surfaces;
pub mod texture;

pub use budget::{HALF_LEVEL, attenuated_bound};
pub use clusters::{
    ClusterGrid, ClusterLight, ClusterLists, FrustumCamera, LeftOut, MAX_LIST_ENTRIES, Reach,
    object_list, surface_list, surface_selection,
};
pub use lights::{FrameLights, Light, LightSource};
pub use range::range;
pub use records::{
    Cone, LightColors, LightRecord, OverCapacity, RECORD_SIZE, UNBOUNDED_RANGE, UNIFORM_CAPACITY,
    storage_bytes, uniform_bytes,
};
pub use surfaces::{
    Aabb, Colors, Highlight, NormalCone, Power, RegionView, Surface, unattenuated_bound,
};
