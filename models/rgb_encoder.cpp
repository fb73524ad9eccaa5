#include "models/rgb_encoder.h"

#include <array>
#include <string>

#include "autograd/ops.h"
#include "core/errors.h"

namespace sixpack::models {

namespace {

struct ConvStage {
  int out;  // full-size channel count, divided by NetConfig::width_divisor
  int stride;
};
constexpr std::array<ConvStage, 5> kStages = {{{32, 1}, {64, 2}, {64, 1}, {128, 2}, {128, 1}}};
constexpr int kUpsample = 4;  // the product of the strides

std::string conv_name(size_t i) { return "rgb.conv" + std::to_string(i + 1); }

}  // namespace

template <typename T>
void add_rgb_encoder(autograd::ParameterStore<T>& store, const NetConfig& config,
                     std::mt19937_64& rng) {
  int in = 3;
  for (size_t i = 0; i < kStages.size(); ++i) {
    add_conv(store, conv_name(i), in, config.width(kStages[i].out), 3, rng);
    in = config.width(kStages[i].out);
  }
  add_conv(store, "rgb.project", in, config.rgb_features, 1, rng);
}

template <typename T>
Var<T> rgb_point_features(const ParameterLookup<T>& params, const NetConfig& config,
                          const core::Tensor<T>& rgb, const std::vector<int64_t>& pixel_index) {
  const int64_t s = config.crop_size;
  core::check(s % kUpsample == 0, "rgb encoder: crop size {} is not a multiple of {}", s,
              kUpsample);
  core::check(rgb.shape() == core::Shape{3, s, s},
              "rgb encoder: crop of shape {}, expected [3, {}, {}]",
              core::shape_string(rgb.shape()), s, s);
  Var<T> x = autograd::constant(rgb.reshaped({1, 3, s, s}));
  for (size_t i = 0; i < kStages.size(); ++i) {
    x = colour_activation(config, apply_conv(params, conv_name(i), x, kStages[i].stride, 1));
  }
  // [1, F, S/4, S/4] -> [F, S/4, S/4], upsampled to the crop at the points' pixels only: [N, F].
  x = autograd::reshape(apply_conv(params, "rgb.project", x, 1, 0),
                        {config.rgb_features, s / kUpsample, s / kUpsample});
  return autograd::upsample_bilinear_at(x, kUpsample, pixel_index);
}

template void add_rgb_encoder(autograd::ParameterStore<float>&, const NetConfig&, std::mt19937_64&);
template void add_rgb_encoder(autograd::ParameterStore<double>&, const NetConfig&,
                              std::mt19937_64&);
template Var<float> rgb_point_features(const ParameterLookup<float>&, const NetConfig&,
                                       const core::Tensor<float>&, const std::vector<int64_t>&);
template Var<double> rgb_point_features(const ParameterLookup<double>&, const NetConfig&,
                                        const core::Tensor<double>&, const std::vector<int64_t>&);

}  // namespace sixpack::models
