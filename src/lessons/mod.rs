//! One module per lesson; each exports its registry row as `DESC`.

pub mod light_maps;
pub mod overview;
pub mod projected_shadows;
pub mod shadow_maps;
pub mod shadow_volumes;
pub mod vertex_shadows;
