#pragma once
// The 6-PACK training loss of one pair (frame 0 = t-1, frame 1 = t) with known poses. Keypoints
// are taken from the anchor nearest the GT centroid of each frame and mapped to camera metres
// (frame scale and prior) and to the object frame (GT pose); the anchor loss stays in the
// frame's normalised coordinates.
#include <array>

#include "autograd/variable.h"
#include "core/frame.h"

namespace sixpack::losses {

using autograd::Var;

struct LossWeights {
  double anchor = 4, mvc = 3, centroid = 1, rotation = 0.2, silhouette = 3, separation = 1,
         translation = 1;
};

struct LossConfig {
  LossWeights weights;
  // The metric terms (mvc, translation, silhouette, separation, centroid) enter the total in
  // units of the search cube's half side instead of metres, as the anchor loss does: then their
  // pull against the anchor loss does not shrink with the object's size (a 10 cm mug's
  // centimetre errors would otherwise weigh 12x less than in its own cube).
  bool cube_units = true;
  double theta_scale = 0.01;  // rho's angle scale for symmetric categories (released code)
};

// What the network predicts for one frame (models::SixPackNet::Output).
template <typename T>
struct FramePrediction {
  Var<T> confidence;  // [N]
  Var<T> keypoints;   // [N, K, 3], normalised
};

// Every term is [1], metric ones in metres; anchor, separation, silhouette and centroid average
// both frames.
template <typename T>
struct LossTerms {
  Var<T> anchor, mvc, translation, rotation, separation, silhouette, centroid;
  Var<T> total;           // the weighted sum (metric terms in cube units if so configured)
  double validation = 0;  // the released code's score: 4 anchor + 3 mvc + centroid + 0.2 rotation
};

template <typename T>
LossTerms<T> pair_losses(const std::array<FramePrediction<T>, 2>& predictions,
                         const core::TrainingPair& pair, const LossConfig& config = {});

// Index of the anchor nearest the GT object centre (normalised coordinates of `frame`).
int64_t nearest_anchor(const core::PreparedFrame& frame, const core::Pose& gt_pose);

}  // namespace sixpack::losses
