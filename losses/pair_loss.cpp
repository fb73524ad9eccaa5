#include "losses/pair_loss.h"

#include "autograd/ops.h"
#include "core/errors.h"
#include "losses/keypoint_losses.h"

namespace sixpack::losses {

namespace ag = autograd;

namespace {

// The selected keypoints of one frame in camera metres and in the object frame, [K, 3] each.
template <typename T>
struct FrameKeypoints {
  Var<T> camera, object;
};

template <typename T>
FrameKeypoints<T> select_keypoints(const FramePrediction<T>& prediction,
                                   const core::PreparedFrame& frame, const core::Pose& gt) {
  const Var<T>& all = prediction.keypoints;
  core::check(all.dim() == 3 && all.size(0) == frame.anchors.size(0) && all.size(2) == 3,
              "pair_losses: keypoints of shape {} for {} anchors", core::shape_string(all.shape()),
              frame.anchors.size(0));
  const Var<T> normalised =
      ag::reshape(ag::index_select(all, 0, {nearest_anchor(frame, gt)}), {all.size(1), 3});
  // camera = s R_prior k + t_prior; object = R_gt^T (camera - t_gt).
  const Eigen::Matrix3d to_camera = frame.scale * frame.prior.R;
  const Eigen::Matrix3d to_object = gt.R.transpose() * to_camera;
  return {rigid_map(normalised, to_camera, frame.prior.t),
          rigid_map(normalised, to_object, gt.R.transpose() * (frame.prior.t - gt.t))};
}

template <typename T>
Var<T> average(const Var<T>& a, const Var<T>& b) {
  return ag::scale(ag::add(a, b), T(0.5));
}

template <typename T>
core::Tensor<T> surface_tensor(const std::vector<Eigen::Vector3f>& samples) {
  core::Tensor<T> t({static_cast<int64_t>(samples.size()), 3});
  for (size_t i = 0; i < samples.size(); ++i) {
    for (int c = 0; c < 3; ++c) t[static_cast<int64_t>(3 * i) + c] = static_cast<T>(samples[i][c]);
  }
  return t;
}

}  // namespace

int64_t nearest_anchor(const core::PreparedFrame& frame, const core::Pose& gt_pose) {
  core::check(frame.anchors.dim() == 2 && frame.anchors.size(1) == 3 && frame.anchors.size(0) > 0,
              "nearest_anchor: anchors of shape {}", core::shape_string(frame.anchors.shape()));
  const Eigen::RowVector3f centre = frame.to_normalised(gt_pose.t).cast<float>().transpose();
  Eigen::Index best = 0;
  (frame.anchors.matrix().rowwise() - centre).rowwise().squaredNorm().minCoeff(&best);
  return best;
}

template <typename T>
LossTerms<T> pair_losses(const std::array<FramePrediction<T>, 2>& predictions,
                         const core::TrainingPair& pair, const LossConfig& config) {
  core::check(!pair.surface_samples.empty(), "pair_losses: the pair has no surface samples");
  const core::Tensor<T> surface = surface_tensor<T>(pair.surface_samples);
  const double margin = pair.extents.norm() / 8;
  std::array<FrameKeypoints<T>, 2> k;
  std::array<Var<T>, 2> anchor, separation, silhouette, centroid;
  for (int f = 0; f < 2; ++f) {
    const core::PreparedFrame& frame = pair.frames[f];
    k[f] = select_keypoints(predictions[f], frame, pair.gt_pose[f]);
    anchor[f] = anchor_loss(predictions[f].confidence, frame.anchors.cast<T>(),
                            frame.to_normalised(pair.gt_pose[f].t));
    separation[f] = separation_loss(k[f].object, margin);
    silhouette[f] = silhouette_loss(k[f].object, surface);
    centroid[f] = centroid_loss(k[f].object);
  }
  const core::Pose& g0 = pair.gt_pose[0];
  const core::Pose& g1 = pair.gt_pose[1];
  const Eigen::Matrix3d dr_gt = g1.R * g0.R.transpose();
  const Var<T> dr = keypoint_rotation(k[0].camera, k[1].camera);

  LossTerms<T> out;
  out.anchor = average(anchor[0], anchor[1]);
  out.separation = average(separation[0], separation[1]);
  out.silhouette = average(silhouette[0], silhouette[1]);
  out.centroid = average(centroid[0], centroid[1]);
  out.translation = translation_loss(k[0].camera, k[1].camera, g1.t - g0.t);
  if (pair.symmetric) {
    // k^t and dT_gt k^{t-1} in the object frame of t are exactly the two object-frame sets.
    out.mvc = symmetric_mvc_loss(k[1].object, k[0].object, config.theta_scale);
    out.rotation = symmetric_rotation_loss(dr, dr_gt, g0.R.col(1));
  } else {
    out.mvc = mvc_loss(k[1].object, k[0].object);
    out.rotation = rotation_loss(dr, dr_gt);
  }
  const LossWeights& w = config.weights;
  const double unit = config.cube_units ? 1 / pair.frames[0].scale : 1.0;  // per metre
  const auto weighted = [](const Var<T>& term, double weight) {
    return ag::scale(term, static_cast<T>(weight));
  };
  out.total = ag::add(weighted(out.anchor, w.anchor), weighted(out.rotation, w.rotation));
  for (const auto& [term, weight] : {std::pair{out.mvc, w.mvc},
                                     {out.centroid, w.centroid},
                                     {out.silhouette, w.silhouette},
                                     {out.separation, w.separation},
                                     {out.translation, w.translation}}) {
    out.total = ag::add(out.total, weighted(term, weight * unit));
  }
  const auto value = [](const Var<T>& v) { return static_cast<double>(v.value()[0]); };
  out.validation =
      4 * value(out.anchor) + 3 * value(out.mvc) + value(out.centroid) + 0.2 * value(out.rotation);
  return out;
}

template LossTerms<float> pair_losses(const std::array<FramePrediction<float>, 2>&,
                                      const core::TrainingPair&, const LossConfig&);
template LossTerms<double> pair_losses(const std::array<FramePrediction<double>, 2>&,
                                       const core::TrainingPair&, const LossConfig&);

}  // namespace sixpack::losses
