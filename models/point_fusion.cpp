#include "models/point_fusion.h"

#include "autograd/ops.h"

namespace sixpack::models {

template <typename T>
void add_point_fusion(autograd::ParameterStore<T>& store, const NetConfig& config,
                      std::mt19937_64& rng) {
  const int c64 = config.width(64), c128 = config.width(128), c256 = config.width(256);
  add_linear(store, "fusion.geo1", 3, c64, rng);
  if (config.colour) add_linear(store, "fusion.col1", config.rgb_features, c64, rng);
  add_linear(store, "fusion.geo2", c64, c128, rng);
  add_linear(store, "fusion.col2", c64, c128, rng);
  add_linear(store, "fusion.mix", 2 * c128, c256, rng);
  add_linear(store, "fusion.all1", 2 * c64 + 2 * c128 + c256, config.width(320), rng);
  add_linear(store, "fusion.all2", config.width(320), config.point_feature_size(), rng);
}

template <typename T>
Var<T> point_fusion(const ParameterLookup<T>& params, const NetConfig& config, const Var<T>& points,
                    const Var<T>& colour) {
  using autograd::relu;
  const Var<T> geo1 = relu(apply_linear(params, "fusion.geo1", points));
  const Var<T> col1 = config.colour
                          ? colour_activation(config, apply_linear(params, "fusion.col1", colour))
                          : autograd::constant(core::Tensor<T>({points.size(0), config.width(64)}));
  const Var<T> geo2 = relu(apply_linear(params, "fusion.geo2", geo1));
  const Var<T> col2 = colour_activation(config, apply_linear(params, "fusion.col2", col1));
  const Var<T> stage1 = autograd::concat<T>({geo1, col1}, 1);
  const Var<T> stage2 = autograd::concat<T>({geo2, col2}, 1);
  const Var<T> mixed = relu(apply_linear(params, "fusion.mix", stage2));
  const Var<T> all = autograd::concat<T>({stage1, stage2, mixed}, 1);
  return apply_linear(params, "fusion.all2",
                      autograd::leaky_relu(apply_linear(params, "fusion.all1", all), T(0.01)));
}

template void add_point_fusion(autograd::ParameterStore<float>&, const NetConfig&,
                               std::mt19937_64&);
template void add_point_fusion(autograd::ParameterStore<double>&, const NetConfig&,
                               std::mt19937_64&);
template Var<float> point_fusion(const ParameterLookup<float>&, const NetConfig&, const Var<float>&,
                                 const Var<float>&);
template Var<double> point_fusion(const ParameterLookup<double>&, const NetConfig&,
                                  const Var<double>&, const Var<double>&);

}  // namespace sixpack::models
