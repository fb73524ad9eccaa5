#pragma once
// Bounds on what core's readers accept from a file or the command line. Each is far beyond any
// legitimate input, and low enough that a hostile one fails with a message instead of a crash.
#include <cstddef>
#include <cstdint>

namespace sixpack::core::limits {

// Any file read whole into memory: far beyond a checkpoint or a file of training pairs.
inline constexpr uint64_t kFileBytes = uint64_t{1} << 30;
// A config is hand-written settings.
inline constexpr uint64_t kConfigBytes = uint64_t{1} << 20;
// JSON files (annotations, reports, metadata): far beyond the report of many scenes.
inline constexpr uint64_t kJsonBytes = uint64_t{64} << 20;
// Nesting of a JSON document: ours nest a few levels; printing one recurses per level.
inline constexpr int kJsonDepth = 64;
// Nesting of YAML maps and lists: the schemas nest a few levels; added keys get room to spare.
inline constexpr int kYamlDepth = 32;
// Nodes of a YAML document with its aliases expanded: stops alias bombs ("billion laughs").
inline constexpr int64_t kYamlNodes = 100000;
// Scalar text of a YAML document with its aliases expanded: to_yaml writes it all out.
inline constexpr uint64_t kYamlExpandedBytes = uint64_t{1} << 20;
// One YAML scalar, key or override: paths and numbers, never more than a path's 4096 bytes.
inline constexpr size_t kScalarLength = 4096;
// The safetensors header: the format's reference implementation refuses more than 100 MB.
inline constexpr uint64_t kSafetensorsHeaderBytes = 100'000'000;
// An image side in pixels: twice a 4K depth camera's; a frame's float depth then stays in 256 MB.
inline constexpr int kImageSide = 8192;
// Sizes and distances in metres: 16-bit millimetre depth cannot see past 65.535 m.
inline constexpr double kSceneMetres = 65.535;

}  // namespace sixpack::core::limits
