#include "data/categories.h"

#include <fmt/ranges.h>

#include "core/errors.h"

namespace sixpack::data {

namespace {
std::vector<std::string> names() {
  std::vector<std::string> out;
  for (const auto& c : categories()) out.push_back(c.name);
  return out;
}
}  // namespace

const std::vector<Category>& categories() {
  // Typical extents follow the NOCS CAMERA/REAL objects: x = lens / handle side, y = up.
  static const std::vector<Category> kAll = {
      {1, "bottle", true, {0.07, 0.22, 0.07}},  {2, "bowl", true, {0.15, 0.06, 0.15}},
      {3, "camera", false, {0.10, 0.09, 0.12}}, {4, "can", true, {0.066, 0.12, 0.066}},
      {5, "laptop", false, {0.31, 0.18, 0.28}}, {6, "mug", false, {0.12, 0.10, 0.085}},
  };
  return kAll;
}

const Category& category_by_name(const std::string& name) {
  for (const auto& c : categories()) {
    if (c.name == name) return c;
  }
  core::fail("unknown category '{}' (expected one of {})", name, names());
}

const Category& category_by_id(int id) {
  core::check(id >= 1 && id <= static_cast<int>(categories().size()),
              "unknown category id {} (expected 1..{}: {})", id, categories().size(), names());
  return categories()[static_cast<size_t>(id - 1)];
}

}  // namespace sixpack::data
