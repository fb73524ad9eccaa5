#pragma once
// Poses to the report's numbers. `sixpack eval` scores its trackers' poses and `sixpack score` the
// pose files of any tracker through the same add_track, in the same order of tracks, so a file
// written by an evaluation scores to its report's figures to the last digit.
#include <cstdint>
#include <string>
#include <vector>

#include "data/sequence_reader.h"
#include "eval/bootstrap.h"
#include "eval/evaluation.h"
#include "eval/pose_file.h"

namespace sixpack::eval {

// The mask pixels of each of `instances` in `frame`, in their order.
std::vector<int64_t> visible_pixels(const data::SequenceFrame& frame,
                                    const std::vector<data::InstanceInfo>& instances);

// Scores the poses of reader.instances()[instance] in scene `scene` (1-based) against its GT and
// adds the track to `method`: its frames to its category's accumulator as a sequence of their own,
// its row to `tracks` (start_pixels: its visible pixels in frame 0) and its frame count to
// `frames`. The evaluation adds a method's tracks scene by scene, each scene's in instance order.
void add_track(MethodResult& method, const data::SequenceReader& reader, int scene, size_t instance,
               const TrackPoses& poses, int64_t start_pixels);

struct ScoreRequest {
  std::string sequences;               // folder of NOCS-layout scenes, the report's scene order
  std::vector<std::string> pose_dirs;  // one method's pose files each (eval/pose_file.h)
  std::vector<std::string> methods;    // their names in the report; empty: the folders' names
  int max_frames = 0;                  // the first N frames of each scene (0: all)
  BootstrapOptions intervals;          // resamples 0: no intervals
};

// `sixpack score`: one method per folder, its tracks the folder's files, scored in the evaluation's
// order. A bad folder or file is a core::Error naming it (and the line); nothing is written.
EvalResults score_pose_files(const ScoreRequest& request);

}  // namespace sixpack::eval
