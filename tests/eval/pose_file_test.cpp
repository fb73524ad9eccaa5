// Pose files: what is written reads back to the same bits, "lost" stays lost, and every fault of a
// file is an error naming the file and the line.
#include "eval/pose_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/testing/error_of.h"

namespace sixpack::eval {
namespace {

using testing::error_of;

constexpr const char* kPath = "poses/scene_1_6.txt";
constexpr const char* kIdentity = "1 0 0 0 1 0 0 0 1 | 0 0 0.5";

core::Pose awkward_pose() {
  return core::Pose::from_euler({0.1234567891234, -2.3456789, 0.7}, {0.1 / 3, -1e-7, 0.6});
}

TEST(PoseFile, WrittenPosesReadBackToTheSameBits) {
  const core::Pose p = awkward_pose();
  const TrackPoses poses = {{0, p}, {1, std::nullopt}, {2, p.inverse()}};
  const std::string text = format_poses(poses);
  EXPECT_EQ(text.substr(text.find('\n') + 1, 7), "1 lost\n");
  const TrackPoses read = parse_poses(text, kPath, 3);
  ASSERT_EQ(read.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(read[i].frame, static_cast<int>(i));
    ASSERT_EQ(read[i].pose.has_value(), poses[i].pose.has_value());
    if (!read[i].pose) continue;
    EXPECT_TRUE(read[i].pose->R == poses[i].pose->R) << i;  // exact, not nearly
    EXPECT_TRUE(read[i].pose->t == poses[i].pose->t) << i;
  }
}

TEST(PoseFile, NonFinitePoseIsWrittenLostAsItIsScored) {
  core::Pose p;
  p.t.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(format_poses({{0, p}}), "0 lost\n");
}

TEST(PoseFile, CommentsAndBlankLinesAreSkippedAndTheBarIsOptional) {
  const std::string text = "# frame, then R | t\n\n0 1 0 0 0 1 0 0 0 1 0 0 0.5\n  1   lost  \n2 " +
                           std::string(kIdentity);
  const TrackPoses read = parse_poses(text, kPath, 3);
  ASSERT_EQ(read.size(), 3u);
  EXPECT_EQ(read[0].pose->t.z(), 0.5);
  EXPECT_FALSE(read[1].pose.has_value());
}

// The error of a three-frame file whose second line (the file's line 2) is `line`.
std::string second_line_error(const std::string& line) {
  const std::string text = "0 " + std::string(kIdentity) + "\n" + line + "\n2 lost\n";
  return error_of([&] { parse_poses(text, kPath, 3); });
}

TEST(PoseFile, EveryFaultNamesTheFileAndLine) {
  const std::string at = std::string(kPath) + ":2: ";
  EXPECT_EQ(second_line_error("2 lost"),
            at + "frame 2 where frame 1 was expected (a file lists every frame once, in order)");
  EXPECT_EQ(second_line_error("0 lost").rfind(at + "frame 0 where frame 1", 0), 0u);
  EXPECT_EQ(second_line_error("1 1 0 0 0 1 0 0 0 1 | 0 nan 0.5"), at + "a non-finite number (nan)");
  EXPECT_EQ(second_line_error("1 1 0 0 0 1 0 0 0 1 | 0 0"),
            at + "expected \"lost\" or 12 numbers (R row-major | t), got 11 numbers");
  EXPECT_EQ(second_line_error("1 1 0 0 0 1 0 0 0 -1 | 0 0 0.5").rfind(at + "not a rotation", 0),
            0u);
  EXPECT_EQ(second_line_error("1 2 0 0 0 1 0 0 0 1 | 0 0 0.5").rfind(at + "not a rotation", 0), 0u);
  EXPECT_EQ(second_line_error("1 gone"), at + "'gone' is not a number");
  EXPECT_EQ(second_line_error("one lost").rfind(at + "'one' is not a frame index", 0), 0u);
}

TEST(PoseFile, AFileForAnotherFrameCountIsRefused) {
  const std::string three = "0 lost\n1 lost\n# end\n2 lost\n";
  EXPECT_EQ(
      error_of([&] { parse_poses(three, kPath, 4); }),
      std::string(kPath) + ":4: the file ends at frame 2, but the sequence has 4 frames (0..3)");
  EXPECT_EQ(error_of([&] { parse_poses(three, kPath, 2); }),
            std::string(kPath) + ":4: frame 2, but the sequence has 2 frames (0..1)");
  EXPECT_EQ(error_of([&] { parse_poses("# nothing\n", kPath, 2); }),
            std::string(kPath) + ": no pose lines; the sequence has 2 frames");
}

TEST(PoseFile, FileNamesAndMethodFolders) {
  EXPECT_EQ(pose_file_name(2, 14), "scene_2_14.txt");
  EXPECT_EQ(parse_pose_file_name("scene_2_14.txt"), (std::pair{2, 14}));
  for (const char* bad : {"scene_02_14.txt", "scene_2_14.txt~", "scene_2.txt", "scene_0_1.txt"})
    EXPECT_FALSE(parse_pose_file_name(bad).has_value()) << bad;
  EXPECT_EQ(method_folder("ours"), "ours");
  EXPECT_EQ(method_folder("ours w/o temporal"), "ours_w_o_temporal");
  EXPECT_EQ(method_folder("ICP, object points (GT mask)"), "ICP_object_points_GT_mask");
  EXPECT_EQ(method_folder("ours + ICP"), "ours_ICP");
  EXPECT_EQ(method_folder("no-anchor"), "no-anchor");
}

}  // namespace
}  // namespace sixpack::eval
