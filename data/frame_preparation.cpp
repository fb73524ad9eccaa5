#include "data/frame_preparation.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/errors.h"

namespace sixpack::data {

namespace {

// Pixel rectangle [u0, u1) x [v0, v1) covering the projected cube, clamped to the image.
struct Crop {
  int u0 = 0, v0 = 0, u1 = 0, v1 = 0;
  int width() const { return u1 - u0; }
  int height() const { return v1 - v0; }
};

std::optional<Crop> cube_crop(const core::Intrinsics& k, const core::Pose& prior, double scale) {
  constexpr double kMinDepth = 1e-3;
  double u_min = 1e30, u_max = -1e30, v_min = 1e30, v_max = -1e30;
  int behind = 0;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
    const Eigen::Vector3d x = prior.apply(scale * corner);
    if (x.z() < kMinDepth) {
      ++behind;
      continue;
    }
    const Eigen::Vector2d uv = k.project(x);
    u_min = std::min(u_min, uv.x());
    u_max = std::max(u_max, uv.x());
    v_min = std::min(v_min, uv.y());
    v_max = std::max(v_max, uv.y());
  }
  if (behind == 8) return std::nullopt;
  // A cube straddling the camera plane projects unboundedly: then the whole image is the crop.
  Crop crop{0, 0, k.width, k.height};
  if (behind == 0) {
    crop.u0 = std::clamp(static_cast<int>(std::floor(u_min)), 0, k.width);
    crop.v0 = std::clamp(static_cast<int>(std::floor(v_min)), 0, k.height);
    crop.u1 = std::clamp(static_cast<int>(std::ceil(u_max)) + 1, 0, k.width);
    crop.v1 = std::clamp(static_cast<int>(std::ceil(v_max)) + 1, 0, k.height);
  }
  if (crop.width() <= 0 || crop.height() <= 0) return std::nullopt;
  return crop;
}

// Normalised coordinates of a depth pixel: p = R^T (d ray(u, v) - t) / scale.
struct CubeFrame {
  Eigen::Matrix3d rt;      // R^T / scale
  Eigen::Vector3d offset;  // R^T t / scale
  Eigen::Vector3d point(const core::Intrinsics& k, int u, int v, double d) const {
    return rt * Eigen::Vector3d(d * (u - k.cx) / k.fx, d * (v - k.cy) / k.fy, d) - offset;
  }
};

// Image offsets v * width + u of the crop's depth pixels whose points fall inside the cube.
// Offsets, not points, keep this buffer small (the chosen points are recomputed).
std::vector<int32_t> pixels_in_cube(const cv::Mat& depth, const core::Intrinsics& k,
                                    const CubeFrame& cube, const Crop& crop) {
  std::vector<int32_t> pixels;
  // The ray is affine in u along a row: no divisions or matrix products per pixel.
  const Eigen::Vector3d step = cube.rt.col(0) / k.fx;
  for (int v = crop.v0; v < crop.v1; ++v) {
    const float* row = depth.ptr<float>(v);
    const Eigen::Vector3d ray0 = cube.rt * Eigen::Vector3d(-k.cx / k.fx, (v - k.cy) / k.fy, 1.0);
    for (int u = crop.u0; u < crop.u1; ++u) {
      const double d = row[u];
      if (!(d > 0) || !std::isfinite(d)) continue;
      const Eigen::Vector3d p = d * (ray0 + u * step) - cube.offset;
      if (p.cwiseAbs().maxCoeff() <= 1.0) pixels.push_back(v * k.width + u);
    }
  }
  return pixels;
}

// M of the n observed pixels: without replacement when n >= M (a partial Fisher-Yates shuffle
// of `pixels` in place, or systematic: pixel floor((i + u) n / M) for one u ~ U[0, 1)), else all
// of them plus uniform draws to fill up.
std::vector<int32_t> sample_pixels(std::vector<int32_t>& pixels, int m, bool stratified,
                                   std::mt19937_64& rng) {
  const int n = static_cast<int>(pixels.size());
  const int distinct = std::min(n, m);
  std::vector<int32_t> chosen(static_cast<size_t>(distinct));
  if (stratified && n >= m) {
    const double start = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    for (int i = 0; i < m; ++i) {
      chosen[i] = pixels[static_cast<size_t>((i + start) * n / m)];
    }
    return chosen;
  }
  for (int i = 0; i < distinct; ++i) {
    std::swap(pixels[i], pixels[std::uniform_int_distribution<int>(i, n - 1)(rng)]);
    chosen[i] = pixels[i];
  }
  std::uniform_int_distribution<int> any(0, n - 1);
  while (static_cast<int>(chosen.size()) < m) chosen.push_back(pixels[any(rng)]);
  return chosen;
}

}  // namespace

double search_scale(const Eigen::Vector3d& extents, const FrameSettings& settings) {
  return 0.5 * settings.cube_factor * extents.maxCoeff();
}

core::Tensor<float> anchor_grid(int grid) {
  core::check(grid >= 1, "anchor_grid: grid must be >= 1, got {}", grid);
  core::Tensor<float> anchors({int64_t{grid} * grid * grid, 3});
  const auto coord = [grid](int i) { return grid == 1 ? 0.0f : -1.0f + 2.0f * i / (grid - 1); };
  float* out = anchors.data();
  for (int ix = 0; ix < grid; ++ix)
    for (int iy = 0; iy < grid; ++iy)
      for (int iz = 0; iz < grid; ++iz) {
        *out++ = coord(ix);
        *out++ = coord(iy);
        *out++ = coord(iz);
      }
  return anchors;
}

core::Tensor<float> normalise_crop(const cv::Mat& crop) {
  core::check(crop.type() == CV_8UC3, "normalise_crop: expected CV_8UC3, got type {}", crop.type());
  const int64_t h = crop.rows, w = crop.cols;
  core::Tensor<float> out({3, h, w});
  float* data = out.data();
  for (int v = 0; v < h; ++v) {
    const uint8_t* row = crop.ptr<uint8_t>(v);
    for (int u = 0; u < w; ++u)
      for (int c = 0; c < 3; ++c)
        data[(c * h + v) * w + u] = (row[3 * u + c] / 255.0f - kImageMean[c]) / kImageStd[c];
  }
  return out;
}

cv::Mat denormalise_crop(const core::Tensor<float>& rgb) {
  core::check(rgb.dim() == 3 && rgb.size(0) == 3, "denormalise_crop: expected [3, H, W], got {}",
              core::shape_string(rgb.shape()));
  const int h = static_cast<int>(rgb.size(1)), w = static_cast<int>(rgb.size(2));
  cv::Mat crop(h, w, CV_8UC3);
  const float* data = rgb.data();
  for (int v = 0; v < h; ++v) {
    uint8_t* row = crop.ptr<uint8_t>(v);
    for (int u = 0; u < w; ++u)
      for (int c = 0; c < 3; ++c) {
        const float value = (data[(c * h + v) * w + u] * kImageStd[c] + kImageMean[c]) * 255.0f;
        row[3 * u + c] = static_cast<uint8_t>(std::clamp(std::lround(value), 0L, 255L));
      }
  }
  return crop;
}

core::Pose cube_pose(const core::Pose& prior, const FrameSettings& settings) {
  return settings.cube_turns_with_prior ? prior : core::Pose{Eigen::Matrix3d::Identity(), prior.t};
}

cv::Rect search_crop(const core::Intrinsics& intrinsics, const core::Pose& prior,
                     const Eigen::Vector3d& extents, const FrameSettings& settings) {
  const std::optional<Crop> crop =
      cube_crop(intrinsics, cube_pose(prior, settings), search_scale(extents, settings));
  return crop ? cv::Rect(crop->u0, crop->v0, crop->width(), crop->height()) : cv::Rect();
}

std::optional<core::PreparedFrame> prepare_frame(const cv::Mat& rgb, const cv::Mat& depth,
                                                 const core::Intrinsics& intrinsics,
                                                 const core::Pose& prior,
                                                 const Eigen::Vector3d& extents,
                                                 const FrameSettings& settings,
                                                 std::mt19937_64& rng) {
  core::check(rgb.type() == CV_8UC3, "prepare_frame: rgb must be CV_8UC3, got type {}", rgb.type());
  core::check(depth.type() == CV_32FC1, "prepare_frame: depth must be CV_32FC1, got type {}",
              depth.type());
  core::check(
      rgb.cols == intrinsics.width && rgb.rows == intrinsics.height && depth.size() == rgb.size(),
      "prepare_frame: rgb {}x{} and depth {}x{} must match the intrinsics' {}x{}", rgb.cols,
      rgb.rows, depth.cols, depth.rows, intrinsics.width, intrinsics.height);
  core::check(settings.num_points > 0 && settings.crop_size > 0 && extents.minCoeff() > 0,
              "prepare_frame: num_points, crop_size and extents must be positive");

  const double scale = search_scale(extents, settings);
  const core::Pose cube_at = cube_pose(prior, settings);
  const std::optional<Crop> crop = cube_crop(intrinsics, cube_at, scale);
  if (!crop) return std::nullopt;
  const CubeFrame cube{cube_at.R.transpose() / scale, cube_at.R.transpose() * cube_at.t / scale};
  std::vector<int32_t> observed = pixels_in_cube(depth, intrinsics, cube, *crop);
  const int n = static_cast<int>(observed.size());
  if (n < std::max(settings.min_points, 1)) return std::nullopt;

  core::PreparedFrame frame;
  frame.scale = scale;
  frame.prior = cube_at;
  frame.observed_points = n;
  frame.anchors = anchor_grid(settings.anchor_grid);

  const int m = settings.num_points, s = settings.crop_size;
  frame.points = core::Tensor<float>({m, 3});
  frame.pixel_index.resize(m);
  std::normal_distribution<double> noise(0.0, settings.point_noise / scale);
  // Pixel u of the crop lands at (u - u0 + 0.5) * S / width - 0.5 in the resized crop.
  const double su = double(s) / crop->width(), sv = double(s) / crop->height();
  const std::vector<int32_t> chosen = sample_pixels(observed, m, settings.stratified, rng);
  float* points = frame.points.data();
  for (int i = 0; i < m; ++i) {
    const int u = chosen[i] % intrinsics.width, v = chosen[i] / intrinsics.width;
    Eigen::Vector3d p = cube.point(intrinsics, u, v, depth.ptr<float>(v)[u]);
    if (settings.point_noise > 0) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    for (int c = 0; c < 3; ++c) *points++ = static_cast<float>(p[c]);
    const int cu = std::min(static_cast<int>((u - crop->u0 + 0.5) * su), s - 1);
    const int cv = std::min(static_cast<int>((v - crop->v0 + 0.5) * sv), s - 1);
    frame.pixel_index[i] = int64_t{cv} * s + cu;
  }

  cv::Mat resized;
  cv::resize(rgb(cv::Rect(crop->u0, crop->v0, crop->width(), crop->height())), resized,
             cv::Size(s, s), 0, 0, cv::INTER_LINEAR);
  frame.rgb = normalise_crop(resized);
  return frame;
}

}  // namespace sixpack::data
