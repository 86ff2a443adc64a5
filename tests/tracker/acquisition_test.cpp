// Acquisition on a far marker (tests/tracker/sequences/far.yaml, 50 m, the
// sheet 14 px wide): what the tracker does on its first frames, read from
// TrackResult::work, and that MarkerTracker::prepare changes no result.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "annotations/frame_record.h"
#include "tests/test_files.h"
#include "tools/render_command.h"
#include "tracker/detector.h"
#include "tracker/marker_tracker.h"

namespace ldy::tracker {
namespace {

namespace fs = std::filesystem;

struct FarFrames {
  std::vector<cv::Mat> images;
  std::vector<annotations::FrameRecord> truth;
};

const FarFrames& far_frames() {
  static const FarFrames frames = [] {
    const fs::path dir = ldy::testing::fresh_dir("acquisition_far");
    tools::RenderOptions render;
    render.scene_path = std::string(LDY_SOURCE_DIR) + "/tests/tracker/sequences/far.yaml";
    render.out_dir = (dir / "frames").string();
    render.quiet = true;
    EXPECT_EQ(tools::run_render(render), 0);
    FarFrames f;
    f.truth = annotations::read_records((dir / "frames" / "groundtruth.jsonl").string());
    for (size_t i = 0; i < 4 && i < f.truth.size(); ++i)
      f.images.push_back(cv::imread((dir / "frames" / f.truth[i].image).string(), cv::IMREAD_COLOR));
    return f;
  }();
  return frames;
}

std::string model_path() { return std::string(LDY_SOURCE_DIR) + "/models/lightdenseyolo.onnx"; }

TEST(Acquisition, AFarMarkerIsVerifiedOnceNotAtEachOfItsProposals) {
  const FarFrames& f = far_frames();
  ASSERT_EQ(f.images.size(), 4u);
  Detector detector(model_path());
  MarkerTracker tracker(detector, *tracker_options_for_method("ldy"));
  const TrackResult first = tracker.process(f.images[0], f.truth[0].time_s);
  ASSERT_EQ(first.state, TrackState::kDetected);
  ASSERT_TRUE(f.truth[0].center_px);
  EXPECT_LT(std::hypot((*first.center_px)[0] - (*f.truth[0].center_px)[0],
                       (*first.center_px)[1] - (*f.truth[0].center_px)[1]),
            1.5);
  // One ring search, then three verifications at 96 px, one per proposal
  // (proposals_verified_per_frame): the marker (its wedge found), a blob of
  // the concrete 330 px away (confidence 0.54, no wedge) and a third spot,
  // which the proposals' threshold of 5 gray levels (12 before the wedge
  // evidence, when this frame verified two) lets through. The marker's rings
  // answer at other points up to 10 px from its centre, which used to be
  // verified again as further candidates, and all of them ranked again at
  // 128 px; a candidate with the wedge now outranks any without it, so
  // nothing is ranked again. (Before: 96, 96, 96, 128, 128, 128.)
  EXPECT_EQ(first.work.ring_searches, 1);
  EXPECT_EQ(first.work.detector_inputs, (std::vector<int>{96, 96, 96}));
}

TEST(Acquisition, PreparingForTheFrameSizeChangesNoResult) {
  const FarFrames& f = far_frames();
  Detector detector(model_path());
  MarkerTracker plain(detector, *tracker_options_for_method("ldy"));
  MarkerTracker prepared(detector, *tracker_options_for_method("ldy"));
  prepared.prepare(f.images[0].size());
  for (size_t i = 0; i < f.images.size(); ++i) {
    const TrackResult a = plain.process(f.images[i], f.truth[i].time_s);
    const TrackResult b = prepared.process(f.images[i], f.truth[i].time_s);
    EXPECT_EQ(a.state, b.state) << "frame " << i;
    EXPECT_EQ(a.bbox_px, b.bbox_px) << "frame " << i;
    EXPECT_EQ(a.center_px, b.center_px) << "frame " << i;
    EXPECT_EQ(a.direction_deg, b.direction_deg) << "frame " << i;
    EXPECT_EQ(a.work.detector_inputs, b.work.detector_inputs) << "frame " << i;
  }
}

}  // namespace
}  // namespace ldy::tracker
