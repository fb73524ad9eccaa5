#include "tests/losses/pair_testing.h"

#include <Eigen/Geometry>

namespace sixpack::testing {

namespace {

// A point on the surface of the box [-e/2, e/2] (uniform over faces, not over area).
Eigen::Vector3d box_surface_point(const Eigen::Vector3d& extents, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::uniform_int_distribution<int> face(0, 5);
  Eigen::Vector3d p(u(rng), u(rng), u(rng));
  const int f = face(rng);
  p[f / 2] = f % 2 == 0 ? -0.5 : 0.5;
  return p.cwiseProduct(extents);
}

core::PreparedFrame make_frame(const core::Pose& gt, const Eigen::Vector3d& extents,
                               const SyntheticPairOptions& o, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  core::PreparedFrame frame;
  frame.scale = 0.65 * extents.maxCoeff();
  frame.prior = core::Pose::from_euler(Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.1,
                                       gt.t + Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.01);
  frame.prior.R = gt.R * frame.prior.R;
  frame.points = core::Tensor<float>({o.points, 3});
  frame.pixel_index.resize(static_cast<size_t>(o.points));
  std::uniform_int_distribution<int64_t> pixel(0, int64_t{o.crop} * o.crop - 1);
  for (int j = 0; j < o.points; ++j) {
    const Eigen::Vector3d p = frame.to_normalised(gt.apply(box_surface_point(extents, rng)));
    frame.points.matrix().row(j) = p.cast<float>().transpose();
    frame.pixel_index[static_cast<size_t>(j)] = pixel(rng);
  }
  frame.rgb = core::Tensor<float>({3, o.crop, o.crop});
  for (int64_t k = 0; k < frame.rgb.numel(); ++k) frame.rgb[k] = static_cast<float>(u(rng));
  frame.anchors = anchor_grid(o.grid);
  frame.observed_points = o.points;
  return frame;
}

}  // namespace

core::Tensor<float> anchor_grid(int g) {
  core::Tensor<float> anchors({int64_t{g} * g * g, 3});
  const auto coord = [g](int i) { return g == 1 ? 0.0f : -1.0f + 2.0f * i / (g - 1); };
  int64_t row = 0;
  for (int x = 0; x < g; ++x) {
    for (int y = 0; y < g; ++y) {
      for (int z = 0; z < g; ++z) anchors.matrix().row(row++) << coord(x), coord(y), coord(z);
    }
  }
  return anchors;
}

Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

core::TrainingPair make_synthetic_pair(const SyntheticPairOptions& o) {
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(-1, 1);
  core::TrainingPair pair;
  pair.symmetric = o.symmetric;
  pair.extents = Eigen::Vector3d(0.10, 0.16, 0.08);
  pair.gt_pose[0].R = random_rotation(rng);
  pair.gt_pose[0].t = Eigen::Vector3d(0.05, -0.02, 0.7);
  const core::Pose motion = core::Pose::from_euler(Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.3,
                                                   Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.03);
  pair.gt_pose[1] = motion * pair.gt_pose[0];
  for (int f = 0; f < 2; ++f) pair.frames[f] = make_frame(pair.gt_pose[f], pair.extents, o, rng);
  for (int i = 0; i < 64; ++i) {
    pair.surface_samples.push_back(box_surface_point(pair.extents, rng).cast<float>());
  }
  return pair;
}

}  // namespace sixpack::testing
