#include "core/camera.h"

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <vector>

#include "core/errors.h"
#include "core/finite.h"
#include "core/io.h"
#include "core/limits.h"

namespace sixpack::core {

Intrinsics load_intrinsics(const std::string& path) {
  std::istringstream lines(read_text(path));
  std::vector<double> v;
  std::string line;
  int line_no = 0;
  while (std::getline(lines, line)) {
    ++line_no;
    const auto numbers =
        parse_numbers(line.substr(0, line.find('#')), fmt::format("{}:{}", path, line_no));
    v.insert(v.end(), numbers.begin(), numbers.end());
  }
  check(v.size() == 6, "{}: expected 6 numbers 'fx fy cx cy width height', got {}", path, v.size());
  static constexpr const char* kNames[] = {"fx", "fy", "cx", "cy", "width", "height"};
  for (size_t i = 0; i < v.size(); ++i) check_finite(v[i], fmt::format("{}: {}", path, kNames[i]));
  const auto side = [&](double x, const char* name) {
    check(x == std::floor(x) && x >= 1 && x <= limits::kImageSide,
          "{}: {} must be a whole number of pixels in [1, {}], got {}", path, name,
          limits::kImageSide, x);
    return static_cast<int>(x);
  };
  const Intrinsics k{v[0], v[1], v[2], v[3], side(v[4], "width"), side(v[5], "height")};
  check(k.fx > 0 && k.fy > 0, "{}: focal lengths must be positive, got {} and {}", path, k.fx,
        k.fy);
  return k;
}

Intrinsics scaled_intrinsics(const Intrinsics& k, int width, int height) {
  const double sx = static_cast<double>(width) / k.width;
  const double sy = static_cast<double>(height) / k.height;
  return {k.fx * sx, k.fy * sy, (k.cx + 0.5) * sx - 0.5, (k.cy + 0.5) * sy - 0.5, width, height};
}

void save_intrinsics(const Intrinsics& k, const std::string& path) {
  write_text_atomic(
      path, fmt::format("# fx fy cx cy width height\n{:.9g} {:.9g} {:.9g} {:.9g} {} {}\n", k.fx,
                        k.fy, k.cx, k.cy, k.width, k.height));
}

}  // namespace sixpack::core
