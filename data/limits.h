#pragma once
// Bounds on what data's readers accept, beyond core/limits.h: far above any real input, low enough
// that a hostile file fails with a message before it allocates.
#include <cstddef>
#include <cstdint>

namespace sixpack::data::limits {

// A mesh file: far beyond a ShapeNet model.
inline constexpr uint64_t kMeshBytes = uint64_t{2} << 30;
// Vertices and faces a mesh file may declare: far beyond a ShapeNet model.
inline constexpr uint64_t kMeshVertices = 50'000'000;
inline constexpr uint64_t kMeshFaces = 100'000'000;
// The header of a PLY or OFF file: counts and properties, and comments.
inline constexpr uint64_t kMeshHeaderBytes = uint64_t{1} << 20;
// The start of an OBJ line kept for a look: "mtllib" and a file name.
inline constexpr size_t kObjLineBytes = 4096;
// Frames of a sequence: as many as `sixpack data sequences` renders (sequences.frames).
inline constexpr int kSequenceFrames = 100'000;

}  // namespace sixpack::data::limits
