#pragma once
// Mesh files through assimp: OBJ (+MTL), PLY, STL, OFF, glTF in; OBJ + MTL (+ PNG texture) out.
// ShapeNet models and our procedural instances take the same path: write_instance() saves an OBJ
// and everything downstream reads it back with load_mesh().
//
// Conventions of the loaded core::Mesh:
//  - all meshes of the file merged, each transformed by its node's (accumulated) transform;
//    lines and points dropped, polygons triangulated, degenerate triangles removed;
//  - normals as in the file, else generated smooth (per vertex, unit length);
//  - colors: the file's per-vertex colours if present, else the material's diffuse colour;
//  - texture: the diffuse texture named by the material, RGB. When every mesh uses that one
//    texture, texture + uvs are kept and albedo = colors * texture(uv) (the MTL rule Kd * map_Kd).
//    When meshes use different textures, or only some are textured, the texture is baked into
//    the vertex colours instead and the mesh comes back untextured.
//  - uvs: u to the right, v down: (0, 0) is the first pixel of the first row of `texture`
//    (OBJ's v is flipped on load and flipped back on save), so the image uploads as is.
//  - a texture file that cannot be read is a spdlog warning naming it; the material colour is used.
#include <string>

#include "core/mesh.h"

namespace sixpack::data {

struct LoadOptions {
  // Positions only, for geometry processing: normals, uvs and vertex colours are removed before
  // identical vertices are joined, so UV / normal seams do not split the surface. Normals are then
  // regenerated smooth, colours are the material colours, no texture.
  bool weld = false;
};

// Errors (core::Error naming the file): missing file, assimp failure (with assimp's message),
// no triangles, non-finite vertex coordinates.
core::Mesh load_mesh(const std::string& path, const LoadOptions& options = {});

// Writes `path` (.obj), the MTL beside it (same stem, .mtl) and, for a textured mesh, the texture
// as <stem>.png. Atomic: exported into a temporary folder beside the target, then renamed into
// place (texture, MTL, OBJ last), so a reader never sees a partial set. Per-vertex colours are
// written as OBJ vertex colours when they vary, else as the material's Kd.
void save_mesh_obj(const core::Mesh& mesh, const std::string& path);

}  // namespace sixpack::data
