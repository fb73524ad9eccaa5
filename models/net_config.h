#pragma once
// Sizes of the 6-PACK network (models/sixpack_net.h).
namespace sixpack::models {

struct NetConfig {
  int crop_size = 64;     // S: the RGB crop is [3, S, S]; a multiple of 4
  int rgb_features = 32;  // per-pixel colour feature
  int num_keypoints = 8;  // K
  // The released code's pooling: the cloud re-centred on every anchor before the point network
  // (N x M points). Off: one point-network pass, anchors pooled from it (our default).
  bool recentred_pooling = false;
  // Divides every hidden width (CNN 32..128, fusion 64..640, heads 90); > 1 only for small
  // networks in tests.
  int width_divisor = 1;
  // Negative slope of the colour path's activations (RGB encoder convs, fusion col1 and col2). 0
  // is DenseFusion's ReLU, with which a whole colour layer can die: then no colour reaches the
  // keypoints and no gradient the RGB encoder.
  double colour_slope = 0.0;
  // false: no colour path at all (no RGB encoder, col1 = 0; col2 keeps its bias). A model whose
  // trained col1 never fires gives the same keypoints without it (train/colour_cut.h), at about
  // two thirds of the cost.
  bool colour = true;

  int width(int channels) const {
    return channels / width_divisor > 0 ? channels / width_divisor : 1;
  }
  int point_feature_size() const { return width(160); }  // phi
};

}  // namespace sixpack::models
