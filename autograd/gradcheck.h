#pragma once
// Finite-difference gradient checking of autograd ops (in double), shared by every module's
// gradcheck tests.
#include <cstdint>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "autograd/variable.h"

namespace sixpack::autograd {

struct GradcheckOptions {
  double eps = 1e-6, atol = 1e-5, rtol = 1e-3;
  uint64_t seed = 0;
  // The check fails when every numeric gradient is below this: with gradients that small, atol
  // passes any analytic gradient, zero included. 0 where a zero gradient is what is expected.
  double min_gradient = 1e-4;
  // The check fails when f's graph has an op that op_names() does not list: op_coverage_test
  // requires a GRADCHECK_OP for every listed op, so an unlisted one would go unchecked. Only
  // tests of the checker itself, with ops made up for the purpose, set this.
  bool allow_unlisted_ops = false;
};

struct GradcheckResult {
  bool ok = false;
  std::string message;
  double max_abs_error = 0;
  double max_abs_numeric = 0;
  std::set<std::string> ops;  // the op of every node in f's graph, so a check can name its op
};

using GradFunction = std::function<Var<double>(const std::vector<Var<double>>&)>;

// Checks d f / d inputs against central differences. f may return any shape: a random
// upstream gradient (seeded, not all ones) is used. Also proves accumulation (a pre-seeded
// gradient is added to, not overwritten) and repeatability (backward twice, by re-running f,
// gives the same gradients). `message` names the input, the element and both values.
// Criterion: |analytic - numeric| <= atol + rtol * |numeric| (PyTorch's gradcheck), and some
// |numeric| >= min_gradient. Every op of f's graph must be in op_names().
// Clears this thread's double tape first.
GradcheckResult gradcheck(const GradFunction& f, const std::vector<Tensor<double>>& inputs,
                          const GradcheckOptions& options = {});

// Random tensor in [lo, hi) from a seed, for tests.
Tensor<double> random_tensor(const Shape& shape, uint64_t seed, double lo = -1, double hi = 1);

}  // namespace sixpack::autograd
