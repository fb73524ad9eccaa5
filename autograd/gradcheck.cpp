#include "autograd/gradcheck.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "autograd/ops.h"
#include "core/errors.h"

namespace sixpack::autograd {

namespace {

using Grads = std::vector<Tensor<double>>;

// Adds the op of `node` and of every node it was computed from to `ops`.
void collect_ops(const Node<double>& node, std::set<const Node<double>*>& seen,
                 std::set<std::string>& ops) {
  if (!seen.insert(&node).second) return;
  ops.insert(node.op);
  for (const auto& input : node.inputs) collect_ops(*input, seen, ops);
}

// Runs f on fresh leaves holding `inputs` (their gradients pre-set to `initial` when given),
// backpropagates `upstream` and returns the leaves' gradients; `ops`, when given, receives the
// ops of f's graph.
Grads analytic_grads(const GradFunction& f, const Grads& inputs, const Tensor<double>& upstream,
                     const Grads* initial, std::set<std::string>* ops = nullptr) {
  std::vector<Var<double>> leaves;
  leaves.reserve(inputs.size());
  for (size_t i = 0; i < inputs.size(); ++i) {
    leaves.push_back(parameter(inputs[i]));
    if (initial) leaves.back().mutable_grad() = (*initial)[i];
  }
  const Var<double> out = f(leaves);
  core::check(out.shape() == upstream.shape(), "gradcheck: f returned shape {}, before {}",
              core::shape_string(out.shape()), core::shape_string(upstream.shape()));
  if (ops) {
    std::set<const Node<double>*> seen;
    collect_ops(*out.node(), seen, *ops);
  }
  // An output that depends on no input has no graph: all gradients stay as they were.
  if (out.requires_grad()) backward(out, upstream);
  core::check(tape_size<double>() == 0, "gradcheck: {} nodes left on the tape after backward",
              tape_size<double>());
  Grads grads;
  for (const auto& leaf : leaves) grads.push_back(leaf.grad());
  return grads;
}

// f(inputs) without recording a graph.
Tensor<double> evaluate(const GradFunction& f, const Grads& inputs) {
  NoGradGuard guard;
  std::vector<Var<double>> vars;
  vars.reserve(inputs.size());
  for (const auto& x : inputs) vars.push_back(constant(x));
  return f(vars).value();
}

// <upstream, f(inputs)>, whose gradient is the vector-Jacobian product backward computes.
double projected(const GradFunction& f, const Grads& inputs, const Tensor<double>& upstream) {
  return (evaluate(f, inputs).array() * upstream.array()).sum();
}

// Full index of flat element k in `shape`, e.g. "[1, 0, 2]".
std::string index_string(const Shape& shape, int64_t k) {
  Shape index(shape.size());
  for (size_t i = shape.size(); i-- > 0;) {
    index[i] = k % shape[i];
    k /= shape[i];
  }
  return core::shape_string(index);
}

Tensor<double> random_from(const Shape& shape, std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> dist(lo, hi);
  Tensor<double> t(shape);
  for (int64_t k = 0; k < t.numel(); ++k) t[k] = dist(rng);
  return t;
}

bool close(double analytic, double numeric, const GradcheckOptions& o) {
  return std::isfinite(analytic) &&
         std::abs(analytic - numeric) <= o.atol + o.rtol * std::abs(numeric);
}

// Central differences of <upstream, f> against `analytic`, element by element.
GradcheckResult compare_with_numeric(const GradFunction& f, const Grads& inputs,
                                     const Tensor<double>& upstream, const Grads& analytic,
                                     const GradcheckOptions& options) {
  GradcheckResult result;
  int failures = 0;
  Grads perturbed = inputs;
  for (size_t i = 0; i < inputs.size(); ++i) {
    for (int64_t k = 0; k < inputs[i].numel(); ++k) {
      const double x = inputs[i][k];
      perturbed[i][k] = x + options.eps;
      const double plus = projected(f, perturbed, upstream);
      perturbed[i][k] = x - options.eps;
      const double minus = projected(f, perturbed, upstream);
      perturbed[i][k] = x;
      const double numeric = (plus - minus) / (2 * options.eps);
      const double a = analytic[i][k];
      const double err =
          std::isfinite(a) ? std::abs(a - numeric) : std::numeric_limits<double>::infinity();
      result.max_abs_error = std::max(result.max_abs_error, err);
      result.max_abs_numeric = std::max(result.max_abs_numeric, std::abs(numeric));
      if (!close(a, numeric, options) && failures++ == 0) {
        result.message = fmt::format("input {} element {}: analytic {:.10g}, numeric {:.10g}", i,
                                     index_string(inputs[i].shape(), k), a, numeric);
      }
    }
  }
  if (failures > 0) {
    result.message +=
        fmt::format(" ({} elements fail, max abs error {:.3g})", failures, result.max_abs_error);
  } else if (result.max_abs_numeric < options.min_gradient) {
    result.message = fmt::format(
        "every numeric gradient is below {:.3g} (max {:.3g}): too small to tell a wrong analytic "
        "gradient from a right one",
        options.min_gradient, result.max_abs_numeric);
  }
  result.ok = result.message.empty();
  return result;
}

// Re-runs f with gradients pre-set to random values: they must come out as preset + analytic,
// which shows both accumulation (+=) and that a second forward/backward repeats the first.
// Returns "" or what went wrong.
std::string check_accumulation(const GradFunction& f, const Grads& inputs,
                               const Tensor<double>& upstream, const Grads& analytic,
                               std::mt19937_64& rng) {
  Grads initial;
  initial.reserve(inputs.size());
  for (const auto& x : inputs) initial.push_back(random_from(x.shape(), rng, -1, 1));
  const Grads again = analytic_grads(f, inputs, upstream, &initial);
  for (size_t i = 0; i < inputs.size(); ++i) {
    for (int64_t k = 0; k < inputs[i].numel(); ++k) {
      const double expected = initial[i][k] + analytic[i][k];
      if (std::abs(again[i][k] - expected) > 1e-9 * (1 + std::abs(expected))) {
        return fmt::format(
            "input {} element {}: pre-set gradient {:.10g} + gradient {:.10g} should give "
            "{:.10g}, second backward gave {:.10g} (not accumulated or not repeatable)",
            i, index_string(inputs[i].shape(), k), initial[i][k], analytic[i][k], expected,
            again[i][k]);
      }
    }
  }
  return "";
}

// "" or the first op of `ops` (leaves aside) that op_names() does not list.
std::string unlisted_op(const std::set<std::string>& ops) {
  const std::vector<const char*>& listed = op_names();
  for (const std::string& op : ops) {
    const bool known =
        op == "leaf" || std::ranges::any_of(listed, [&](const char* name) { return op == name; });
    if (!known) {
      return fmt::format(
          "the graph has op '{}', which autograd::op_names() does not list: add it there, so "
          "that op_coverage_test requires a GRADCHECK_OP for it",
          op);
    }
  }
  return "";
}

}  // namespace

Tensor<double> random_tensor(const Shape& shape, uint64_t seed, double lo, double hi) {
  std::mt19937_64 rng(seed);
  return random_from(shape, rng, lo, hi);
}

GradcheckResult gradcheck(const GradFunction& f, const std::vector<Tensor<double>>& inputs,
                          const GradcheckOptions& options) {
  clear_tape<double>();
  std::mt19937_64 rng(options.seed);
  const Tensor<double> upstream = random_from(evaluate(f, inputs).shape(), rng, -1.5, 1.5);
  std::set<std::string> ops;
  const Grads analytic = analytic_grads(f, inputs, upstream, nullptr, &ops);
  GradcheckResult result = compare_with_numeric(f, inputs, upstream, analytic, options);
  result.ops = std::move(ops);
  // A check runs only while the ones before it pass: the message names the first failure.
  if (result.ok && !options.allow_unlisted_ops) result.message = unlisted_op(result.ops);
  if (result.message.empty()) {
    result.message = check_accumulation(f, inputs, upstream, analytic, rng);
  }
  result.ok = result.message.empty();
  return result;
}

}  // namespace sixpack::autograd
