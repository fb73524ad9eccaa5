#include "core/mesh.h"

namespace sixpack::core {

Eigen::AlignedBox3f Mesh::bounds() const {
  Eigen::AlignedBox3f box;
  for (const auto& p : positions) box.extend(p);
  return box;
}

}  // namespace sixpack::core
