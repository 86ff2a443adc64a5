// The method table and the one FrameTracker interface every method
// implements: names resolve to their family, a bad name is refused with the
// list, a box tracker starts on the first frame with a visible true marker
// and restarts with each sequence, and the ldy methods run the detector.
#include "tracker/methods.h"

#include <set>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "annotations/frame_record.h"

namespace ldy::tracker {
namespace {

TEST(Methods, EveryNameIsOnceInTheTableWithItsFamily) {
  std::set<std::string> names;
  for (const MethodInfo& m : methods()) EXPECT_TRUE(names.insert(m.name).second) << m.name;
  EXPECT_EQ(names.size(), 12u);
  EXPECT_EQ(find_method("ldy-pc1")->family, MethodFamily::kLdy);
  EXPECT_EQ(find_method("medianflow")->family, MethodFamily::kBoxTracker);
  EXPECT_EQ(find_method("aruco")->family, MethodFamily::kFiducial);
  EXPECT_EQ(find_method("yolo"), nullptr);
  EXPECT_EQ(method_names(), "ldy, ldy-pc2, ldy-pc1, ldy-nopc, kcf, csrt, mil, tld, medianflow, atm, apriltag, aruco");
  const auto stress = stress_default_methods();
  EXPECT_EQ(stress.size(), 11u);
  EXPECT_EQ(std::count(stress.begin(), stress.end(), "ldy-pc2"), 0);
  // Every ldy method has tracker options; no other method has.
  for (const MethodInfo& m : methods())
    EXPECT_EQ(tracker_options_for_method(m.name).has_value(), m.family == MethodFamily::kLdy) << m.name;
}

TEST(Methods, AnUnknownNameIsRefusedWithTheList) {
  try {
    make_frame_tracker("yolo", {});
    FAIL() << "made a tracker for 'yolo'";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--method must be one of " + method_names() + "; not 'yolo'");
  }
}

// A bright square on grey, 2 px right per frame.
cv::Mat square_frame(int i) {
  cv::Mat bgr(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
  cv::rectangle(bgr, cv::Rect(100 + 2 * i, 100, 40, 40), cv::Scalar(250, 250, 250), cv::FILLED);
  cv::rectangle(bgr, cv::Rect(110 + 2 * i, 110, 20, 20), cv::Scalar(20, 20, 20), cv::FILLED);
  return bgr;
}

TEST(Methods, ABoxTrackerStartsOnTheFirstVisibleMarkerOfEachSequence) {
  auto tracker = make_frame_tracker("csrt", {});
  EXPECT_FALSE(tracker->reports_work());
  std::vector<annotations::FrameRecord> truth(6);
  for (int i = 0; i < 6; ++i) {
    truth[i].bbox_px = std::array<double, 4>{100.0 + 2 * i, 100, 140.0 + 2 * i, 140};
    truth[i].visible_fraction = i == 0 ? 0.0 : 1.0;  // frame 0: the marker not yet in view
  }
  std::vector<cv::Mat> images;
  for (int i = 0; i < 6; ++i) images.push_back(square_frame(i));
  for (int sequence = 0; sequence < 2; ++sequence) {
    for (int i = 0; i < 6; ++i) {
      Frame f;
      f.bgr = images[i];
      f.frame = i;
      f.starts_sequence = i == 0;
      f.truth = &truth[i];
      const TrackResult r = tracker->track(f);
      if (i == 0) {
        EXPECT_FALSE(r.bbox_px) << "sequence " << sequence;  // nothing to start from
        continue;
      }
      ASSERT_TRUE(r.bbox_px) << "sequence " << sequence << " frame " << i;
      if (i == 1) {
        EXPECT_EQ(*r.bbox_px, *truth[1].bbox_px);  // started from the true box
      }
      EXPECT_NEAR((*r.center_px)[0], 120.0 + 2 * i, 3.0) << "sequence " << sequence << " frame " << i;
      EXPECT_EQ(r.state, TrackState::kDetected);
      EXPECT_FALSE(r.direction_deg);
    }
  }
}

TEST(Methods, TheLdyMethodsRunTheDetectorAndReportTheirWork) {
  MethodSettings settings;
  settings.model_path = std::string(LDY_SOURCE_DIR) + "/tests/tracker/models/tiny-lightdenseyolo.onnx";
  for (const char* name : {"ldy", "ldy-pc2", "ldy-pc1", "ldy-nopc"}) {
    auto tracker = make_frame_tracker(name, settings);
    EXPECT_TRUE(tracker->reports_work()) << name;
    Frame f;
    f.bgr = square_frame(0);
    f.starts_sequence = true;
    tracker->prepare(f.bgr.size());
    const TrackResult r = tracker->track(f);
    EXPECT_FALSE(r.work.detector_inputs.empty()) << name;
  }
  settings.model_path = "no/such/model.onnx";
  EXPECT_THROW(make_frame_tracker("ldy", settings), std::exception);
}

}  // namespace
}  // namespace ldy::tracker
