#pragma once
// A tiny synthetic training pair for tests: a box-shaped object seen in two frames with a known
// motion; its surface sampled for the points, priors = GT + noise, random colours.
#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "core/frame.h"

namespace sixpack::testing {

struct SyntheticPairOptions {
  int points = 12;  // M
  int grid = 2;     // G: N = G^3 anchors
  int crop = 8;     // S
  bool symmetric = false;
  uint64_t seed = 1;
};

core::TrainingPair make_synthetic_pair(const SyntheticPairOptions& options = {});

// The G^3 anchor grid over [-1, 1]^3 (G = 1: the centre), [N, 3].
core::Tensor<float> anchor_grid(int g);
Eigen::Matrix3d random_rotation(std::mt19937_64& rng);

}  // namespace sixpack::testing
