#pragma once
// The six object categories of NOCS (Wang et al. 2019), in NOCS order with NOCS ids. The index of
// a category in categories() is id - 1 (core::TrainingPair::category stores that index).
#include <Eigen/Core>
#include <string>
#include <vector>

namespace sixpack::data {

struct Category {
  int id = 0;              // NOCS class id, 1..6
  std::string name;        // "bottle", "bowl", "camera", "can", "laptop", "mug"
  bool symmetric = false;  // rotationally symmetric about the canonical y axis (bottle, bowl, can)
  Eigen::Vector3d typical_size = Eigen::Vector3d::Zero();  // tight box extents x, y, z, metres

  int index() const { return id - 1; }
};

// All six, index = id - 1. Mug is not symmetric (its handle), as in the 6-PACK code.
const std::vector<Category>& categories();
// Lookups; an unknown name or id is a core::Error naming it and listing the valid ones.
const Category& category_by_name(const std::string& name);
const Category& category_by_id(int id);

}  // namespace sixpack::data
