#pragma once
// Named 1x1 (linear) and 3x3 (conv) layers on top of a ParameterStore. A layer is only its two
// parameters, `<name>.weight` and `<name>.bias`; applying it looks them up through a
// ParameterLookup, so the same network code runs on the store's leaves or on stand-ins (the
// leaves of a gradient check).
#include <cstdint>
#include <functional>
#include <random>
#include <string>

#include "autograd/parameters.h"
#include "autograd/variable.h"
#include "models/net_config.h"

namespace sixpack::models {

using autograd::Var;

template <typename T>
using ParameterLookup = std::function<Var<T>(const std::string&)>;

// Registers `<name>.weight` [out, in] and `<name>.bias` [out], PyTorch's default initialisation:
// both ~ U(+-1/sqrt(in)). Draws in double so float and double networks of one seed agree.
template <typename T>
void add_linear(autograd::ParameterStore<T>& store, const std::string& name, int64_t in,
                int64_t out, std::mt19937_64& rng);
// Registers `<name>.weight` [out, in, k, k] and `<name>.bias` [out], U(+-1/sqrt(in k^2)).
template <typename T>
void add_conv(autograd::ParameterStore<T>& store, const std::string& name, int64_t in, int64_t out,
              int k, std::mt19937_64& rng);

// x: [M, in] -> [M, out].
template <typename T>
Var<T> apply_linear(const ParameterLookup<T>& params, const std::string& name, const Var<T>& x);
// x: [B, in, H, W] -> [B, out, H', W'].
template <typename T>
Var<T> apply_conv(const ParameterLookup<T>& params, const std::string& name, const Var<T>& x,
                  int stride, int padding);

// The colour path's activation (RGB encoder convs, fusion col1 and col2): ReLU, or a leaky ReLU
// of negative slope NetConfig::colour_slope.
template <typename T>
Var<T> colour_activation(const NetConfig& config, const Var<T>& x);

}  // namespace sixpack::models
