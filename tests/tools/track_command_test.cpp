// ldy track's summary line against the ground truth.
#include "tools/track_command.h"

#include <gtest/gtest.h>

namespace ldy::tools {
namespace {

tracker::TrackSummary summary_of_two_frames() {
  tracker::TrackSummary s;
  s.frames = 2;
  s.marker_frames = 2;
  s.found = 2;
  s.center_errors_px = {1.0, 3.0};
  s.direction_asked = 2;
  return s;
}

TEST(TrackSummaryText, SaysTheDirectionWasNotMeasuredWhenNoFrameHadOne) {
  const std::string text = truth_summary_text(summary_of_two_frames());
  EXPECT_NE(text.find("direction not measured on any frame"), std::string::npos) << text;
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;
  EXPECT_NE(text.find("recall (IoU >= 0.5) 1.000 of 2 marker frames"), std::string::npos) << text;
  EXPECT_NE(text.find("centre error mean 2.00 px"), std::string::npos) << text;
}

TEST(TrackSummaryText, GivesTheDirectionErrorWhenFramesHadOne) {
  tracker::TrackSummary s = summary_of_two_frames();
  s.direction_errors_deg = {2.0};
  const std::string text = truth_summary_text(s);
  EXPECT_NE(text.find("direction error mean 2.00 deg, median 2.00 deg, known on 50 % of frames"),
            std::string::npos) << text;
  EXPECT_EQ(text.find("not measured"), std::string::npos) << text;
}

}  // namespace
}  // namespace ldy::tools
