#pragma once
// Colour features per point: a small CNN on the crop (five 3x3 convs, two of stride 2, each
// followed by colour_activation: ReLU by default), a 1x1 projection to `rgb_features`, bilinear
// upsampling x4 back to S x S, then each point takes the feature at its pixel.
#include <cstdint>
#include <vector>

#include "autograd/parameters.h"
#include "models/layers.h"
#include "models/net_config.h"

namespace sixpack::models {

// Registers rgb.conv1..5 and rgb.project.
template <typename T>
void add_rgb_encoder(autograd::ParameterStore<T>& store, const NetConfig& config,
                     std::mt19937_64& rng);

// rgb: [3, S, S], pixel_index: [M] row-major pixels -> [M, rgb_features].
template <typename T>
Var<T> rgb_point_features(const ParameterLookup<T>& params, const NetConfig& config,
                          const core::Tensor<T>& rgb, const std::vector<int64_t>& pixel_index);

}  // namespace sixpack::models
