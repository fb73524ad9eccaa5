#include "autograd/ops.h"

namespace sixpack::autograd {

const std::vector<const char*>& op_names() {
  static const std::vector<const char*> kNames = {
      // elementwise
      "add", "sub", "mul", "div", "minimum", "maximum", "scale", "add_scalar", "relu", "leaky_relu",
      "sigmoid", "tanh", "exp", "log", "sqrt", "pow", "abs", "clamp", "asin", "acos", "atan2",
      // reductions
      "sum", "amin", "amax", "softmax", "log_softmax", "norm",
      // shape
      "reshape", "transpose", "permute", "concat", "slice", "index_select",
      // linear algebra, geometry and images
      "matmul", "linear", "cdist", "det3", "svd3", "kabsch_rotation", "conv2d",
      "upsample_bilinear_at"};
  return kNames;
}

}  // namespace sixpack::autograd
