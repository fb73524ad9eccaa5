#include "eval/metrics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/errors.h"

namespace sixpack::eval {
namespace {

constexpr double kDeg = M_PI / 180.0;

core::Pose gt_pose() { return core::Pose::from_euler({0.3, -0.2, 0.1}, {0.1, 0.05, 0.7}); }

// The GT pose turned by `angle` about an object axis.
core::Pose turned(const core::Pose& pose, const Eigen::Vector3d& axis, double angle) {
  core::Pose p = pose;
  p.R = pose.R * Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  return p;
}

core::Pose shifted(const core::Pose& pose, const Eigen::Vector3d& offset) {
  core::Pose p = pose;
  p.t += offset;
  return p;
}

FrameResult frame(const std::optional<core::Pose>& predicted, bool symmetric = false) {
  return {predicted, gt_pose(), Eigen::Vector3d(0.1, 0.2, 0.06), symmetric};
}

TEST(MetricsTest, IdentityPoseIsPerfect) {
  const FrameMetrics m = evaluate_frame(frame(gt_pose()));
  EXPECT_NEAR(m.rotation_deg, 0.0, 1e-6);
  EXPECT_EQ(m.translation_cm, 0.0);
  EXPECT_NEAR(m.iou, 1.0, 1e-12);
  MetricAccumulator acc;
  acc.add(frame(gt_pose()));
  acc.add(frame(gt_pose(), true));
  const Summary s = acc.summary();
  EXPECT_EQ(s.frames, 2);
  EXPECT_EQ(s.percent_5deg_5cm, 100.0);
  EXPECT_EQ(s.percent_iou25, 100.0);
}

TEST(MetricsTest, RotationThresholdAndSymmetry) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY();
  const FrameMetrics mug_x = evaluate_frame(frame(turned(gt_pose(), x, 6 * kDeg)));
  EXPECT_NEAR(mug_x.rotation_deg, 6.0, 1e-9);
  EXPECT_FALSE(mug_x.within_5deg_5cm());
  const FrameMetrics mug_y = evaluate_frame(frame(turned(gt_pose(), y, 6 * kDeg)));
  EXPECT_NEAR(mug_y.rotation_deg, 6.0, 1e-9);
  EXPECT_FALSE(mug_y.within_5deg_5cm());
  const FrameMetrics can_y = evaluate_frame(frame(turned(gt_pose(), y, 6 * kDeg), true));
  EXPECT_NEAR(can_y.rotation_deg, 0.0, 1e-9);
  EXPECT_TRUE(can_y.within_5deg_5cm());
  const FrameMetrics can_x = evaluate_frame(frame(turned(gt_pose(), x, 6 * kDeg), true));
  EXPECT_NEAR(can_x.rotation_deg, 6.0, 1e-9);  // the y axis itself tilts
  EXPECT_FALSE(can_x.within_5deg_5cm());
  EXPECT_TRUE(evaluate_frame(frame(turned(gt_pose(), x, 4.9 * kDeg))).within_5deg_5cm());
}

TEST(MetricsTest, TranslationThreshold) {
  const Eigen::Vector3d dir = Eigen::Vector3d(1, -2, 2) / 3.0;
  const FrameMetrics near = evaluate_frame(frame(shifted(gt_pose(), 0.049 * dir)));
  EXPECT_NEAR(near.translation_cm, 4.9, 1e-9);
  EXPECT_TRUE(near.within_5deg_5cm());
  const FrameMetrics far = evaluate_frame(frame(shifted(gt_pose(), 0.051 * dir)));
  EXPECT_NEAR(far.translation_cm, 5.1, 1e-9);
  EXPECT_FALSE(far.within_5deg_5cm());
}

TEST(MetricsTest, AabbIouHandComputed) {
  const Eigen::Vector3d unit = Eigen::Vector3d::Ones();
  const core::Pose id = core::Pose::identity();
  // Overlap 0.5 x 1 x 1, union 1 + 1 - 0.5.
  EXPECT_DOUBLE_EQ(aabb_iou(shifted(id, {0.5, 0, 0}), id, unit), 1.0 / 3.0);
  EXPECT_EQ(aabb_iou(shifted(id, {1.5, 0, 0}), id, unit), 0.0);
  // Unit cube turned 45° about z: its AABB is sqrt(2) x sqrt(2) x 1 (volume 2) and holds the
  // other box, so IoU = 1 / 2.
  const core::Pose r45 = turned(id, Eigen::Vector3d::UnitZ(), 45 * kDeg);
  EXPECT_NEAR(aabb_iou(r45, id, unit), 0.5, 1e-12);
  // A 2 x 1 x 1 box: AABB side (2 + 1) / sqrt(2) in x and y, volume 4.5; the GT AABB (volume 2)
  // lies inside; IoU = 2 / 4.5.
  EXPECT_NEAR(aabb_iou(r45, id, {2, 1, 1}), 4.0 / 9.0, 1e-12);
}

TEST(MetricsTest, SymmetricIouFindsTheAlignedRotation) {
  const core::Pose off = turned(gt_pose(), Eigen::Vector3d::UnitY(), 2 * M_PI * 3 / 20);
  const Eigen::Vector3d extents(0.1, 0.2, 0.06);
  EXPECT_LT(box_iou(off, gt_pose(), extents, false), 0.8);
  EXPECT_NEAR(box_iou(off, gt_pose(), extents, true), 1.0, 1e-9);  // k = 17 turns it back
}

TEST(MetricsTest, LostFramesFailAndMeansSkipThem) {
  MetricAccumulator acc;
  acc.add(frame(gt_pose()));
  acc.add(frame(std::nullopt));
  acc.add(frame(turned(shifted(gt_pose(), {0.02, 0, 0}), Eigen::Vector3d::UnitX(), 10 * kDeg)));
  acc.add(frame(shifted(gt_pose(), {0.3, 0, 0})));  // IoU 0: out of the IoU25 means
  const Summary s = acc.summary();
  EXPECT_EQ(s.frames, 4);
  EXPECT_EQ(s.lost, 1);
  EXPECT_EQ(s.frames_iou25, 2);
  EXPECT_DOUBLE_EQ(s.percent_5deg_5cm, 25.0);
  EXPECT_DOUBLE_EQ(s.percent_iou25, 50.0);
  EXPECT_NEAR(s.rotation_deg_iou25, 5.0, 1e-6);
  EXPECT_NEAR(s.translation_cm_iou25, 1.0, 1e-9);
  EXPECT_NEAR(s.rotation_deg_all, 10.0 / 3.0, 1e-6);
  EXPECT_NEAR(s.translation_cm_all, 32.0 / 3.0, 1e-9);
}

TEST(MetricsTest, NonFinitePoseIsLostAndBadExtentsThrow) {
  core::Pose broken = gt_pose();
  broken.t.x() = std::nan("");
  EXPECT_TRUE(evaluate_frame(frame(broken)).lost);
  FrameResult flat = frame(gt_pose());
  flat.extents.z() = 0.0;
  EXPECT_THROW(evaluate_frame(flat), core::Error);
}

// A sequence whose frames pass (true) or fail 5°5cm.
MetricAccumulator sequence(const std::vector<bool>& passes) {
  MetricAccumulator acc;
  for (bool pass : passes) acc.add(frame(pass ? gt_pose() : shifted(gt_pose(), {0.1, 0, 0})));
  return acc;
}

TEST(MetricsTest, StabilityCurve) {
  EXPECT_EQ(sequence({true, true, false, true}).summary().stability,
            (std::vector<double>{75.0, 200.0 / 3.0, 50.0, 100.0}));
  MetricAccumulator both = sequence({true, true, false, true});
  both.merge(sequence({false, true}));
  // Pooled over both sequences, frames with index >= x.
  EXPECT_EQ(both.summary().stability, (std::vector<double>{400.0 / 6, 75.0, 50.0, 100.0}));
  EXPECT_DOUBLE_EQ(both.summary().percent_5deg_5cm, 400.0 / 6);
}

TEST(MetricsTest, MergeEqualsOneAccumulator) {
  MetricAccumulator one;
  for (bool pass : {true, false, true}) {
    one.add(frame(pass ? gt_pose() : shifted(gt_pose(), {0.1, 0, 0})));
  }
  one.next_sequence();
  one.add(frame(std::nullopt));
  MetricAccumulator merged = sequence({true, false, true});
  MetricAccumulator second;
  second.add(frame(std::nullopt));
  merged.merge(second);
  EXPECT_EQ(merged.summary().to_json().dump(), one.summary().to_json().dump());
  EXPECT_EQ(merged.sequences().size(), 2u);
}

TEST(MetricsTest, HeldFramesEndAtTheLastFrameWithIoU25) {
  const FrameMetrics pass{false, 0, 0, 0.9}, fail{false, 0, 0, 0.2}, lost{true, NAN, NAN, 0};
  EXPECT_EQ(held_frames({pass, fail, pass, lost, fail}), 3);  // a dip that recovers still holds
  EXPECT_EQ(held_frames({pass, pass, pass}), 3);
  EXPECT_EQ(held_frames({fail, lost}), 0);
  EXPECT_EQ(held_frames({}), 0);
  EXPECT_EQ(held_frames({FrameMetrics{false, 0, 0, 0.25}}), 0);  // IoU25 is strictly above
}

TEST(MetricsTest, SummaryJson) {
  MetricAccumulator acc;
  acc.add(frame(std::nullopt));
  const nlohmann::json j = nlohmann::json::parse(acc.summary().to_json().dump());
  EXPECT_EQ(j["frames"], 1);
  EXPECT_EQ(j["lost"], 1);
  EXPECT_EQ(j["5deg5cm"], 0.0);
  EXPECT_TRUE(j["rot_err_deg_iou25"].is_null());  // no frame qualifies: NaN -> null
  EXPECT_EQ(j["stability_5deg5cm"], nlohmann::json::array({0.0}));
  EXPECT_TRUE(MetricAccumulator().summary().to_json().dump().find("\"frames\":0") !=
              std::string::npos);
}

}  // namespace
}  // namespace sixpack::eval
