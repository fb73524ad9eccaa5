#pragma once
// DenseFusion's per-point fusion of geometry and colour (PoseNetFeat), all layers 1x1:
// geometry 3->64->128 and colour F->64->128 (ReLU; colour_activation for the colour layers),
// concatenated after each stage (128, 256);
// 256->256 (ReLU); [128, 256, 256] = 640 -> 320 (leaky ReLU) -> 160 = phi.
#include "autograd/parameters.h"
#include "models/layers.h"
#include "models/net_config.h"

namespace sixpack::models {

// Registers fusion.geo1, geo2, col1 (only with config.colour), col2, mix, all1, all2.
template <typename T>
void add_point_fusion(autograd::ParameterStore<T>& store, const NetConfig& config,
                      std::mt19937_64& rng);

// points: [M, 3], colour: [M, rgb_features] (unused without config.colour: col1 is then zero)
// -> phi [M, point_feature_size()].
template <typename T>
Var<T> point_fusion(const ParameterLookup<T>& params, const NetConfig& config, const Var<T>& points,
                    const Var<T>& colour);

}  // namespace sixpack::models
