//! What a host of phongc's shaders computes at run time, each frame, without the compiler
//! or a GPU API: how far a light reaches ([`range`]) and which lights reach each cluster
//! of the view frustum ([`ClusterGrid::build`]), the per-frame vectors ([`frame`]), the
//! camera and object matrices ([`matrices`]), the lights' records ([`LightRecord`]) and
//! each texture's mip chain ([`texture::mip_chain`]), as plain data an engine uploads
//! however it draws.
//!
//! ```
//! use phongc_host::{ClusterGrid, ClusterLight, FrustumCamera};
//! let camera = FrustumCamera::look_at([0.0, 0.0, 5.0], [0.0; 3], [0.0, 1.0, 0.0], 45.0, 16.0 / 9.0, 0.1, 100.0);
//! let lamp_range = phongc_host::range([1.0, 0.0, 1.0], 1.0).expect("attenuated");
//! let lights = [
//!     ClusterLight::everywhere(),                         // a directional light
//!     ClusterLight::at([0.0, 0.0, 0.0], lamp_range),      // a point light
//! ];
//! let lists = ClusterGrid::default().build(&camera, &lights);
//! assert_eq!(lists.lights_of(0).first(), Some(&0)); // the directional light is everywhere
//! ```

#![warn(missing_docs)]

mod clusters;
pub mod frame;
pub mod matrices;
mod range;
mod records;
pub mod texture;

pub use clusters::{ClusterGrid, ClusterLight, ClusterLists, FrustumCamera};
pub use range::{HALF_LEVEL, default_range, range};
pub use records::{
    Cone, LightColors, LightRecord, OverCapacity, RECORD_SIZE, UNBOUNDED_RANGE, UNIFORM_CAPACITY,
    storage_bytes, uniform_bytes,
};
