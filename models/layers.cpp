#include "models/layers.h"

#include <cmath>

#include "autograd/ops.h"

namespace sixpack::models {

namespace {

template <typename T>
core::Tensor<T> uniform(const core::Shape& shape, double bound, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> dist(-bound, bound);
  core::Tensor<T> t(shape);
  for (int64_t k = 0; k < t.numel(); ++k) t[k] = static_cast<T>(dist(rng));
  return t;
}

template <typename T>
void add_layer(autograd::ParameterStore<T>& store, const std::string& name,
               const core::Shape& weight_shape, std::mt19937_64& rng) {
  const int64_t fan_in = core::shape_numel(weight_shape) / weight_shape[0];
  const double bound = 1.0 / std::sqrt(static_cast<double>(fan_in));
  store.add(name + ".weight", uniform<T>(weight_shape, bound, rng));
  store.add(name + ".bias", uniform<T>({weight_shape[0]}, bound, rng));
}

}  // namespace

template <typename T>
void add_linear(autograd::ParameterStore<T>& store, const std::string& name, int64_t in,
                int64_t out, std::mt19937_64& rng) {
  add_layer(store, name, {out, in}, rng);
}

template <typename T>
void add_conv(autograd::ParameterStore<T>& store, const std::string& name, int64_t in, int64_t out,
              int k, std::mt19937_64& rng) {
  add_layer(store, name, {out, in, k, k}, rng);
}

template <typename T>
Var<T> apply_linear(const ParameterLookup<T>& params, const std::string& name, const Var<T>& x) {
  return autograd::linear(x, params(name + ".weight"), params(name + ".bias"));
}

template <typename T>
Var<T> apply_conv(const ParameterLookup<T>& params, const std::string& name, const Var<T>& x,
                  int stride, int padding) {
  return autograd::conv2d(x, params(name + ".weight"), params(name + ".bias"), stride, padding);
}

template <typename T>
Var<T> colour_activation(const NetConfig& config, const Var<T>& x) {
  if (config.colour_slope == 0) return autograd::relu(x);
  return autograd::leaky_relu(x, static_cast<T>(config.colour_slope));
}

#define SIXPACK_INSTANTIATE(T)                                                                    \
  template void add_linear(autograd::ParameterStore<T>&, const std::string&, int64_t, int64_t,    \
                           std::mt19937_64&);                                                     \
  template void add_conv(autograd::ParameterStore<T>&, const std::string&, int64_t, int64_t, int, \
                         std::mt19937_64&);                                                       \
  template Var<T> apply_linear(const ParameterLookup<T>&, const std::string&, const Var<T>&);     \
  template Var<T> apply_conv(const ParameterLookup<T>&, const std::string&, const Var<T>&, int,   \
                             int);                                                                \
  template Var<T> colour_activation(const NetConfig&, const Var<T>&);
SIXPACK_INSTANTIATE(float)
SIXPACK_INSTANTIATE(double)
#undef SIXPACK_INSTANTIATE

}  // namespace sixpack::models
