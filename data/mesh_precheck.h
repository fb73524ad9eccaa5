#pragma once
// What load_mesh checks before assimp sees a file: assimp allocates what a header declares, so a
// 250-byte PLY declaring 10^9 vertices would take gigabytes before failing.
#include <string>

namespace sixpack::data {

// An Error naming `path` when the file is larger than limits::kMeshBytes; when the vertex or face
// counts its header declares (PLY, OFF, binary STL) or its lines hold (OBJ) exceed
// limits::kMeshVertices or kMeshFaces, or need more bytes than the file has; or when an OBJ names
// an MTL file that does not exist.
void precheck_mesh_file(const std::string& path);

}  // namespace sixpack::data
