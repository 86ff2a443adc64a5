// The integrated tracker of Nguyen et al. 2018, Figure 1: lightDenseYOLO,
// Profile Checker v2 on large boxes (and the pattern fit of
// tracker/marker_fit.h on smaller ones), and Kalman filters on the centre and
// on the heading, made fast enough
// for 30 fps on two cores by the Kalman prediction: while a track is held,
// the detector runs on a crop around the predicted marker at native
// resolution (a small input); the full frame, resized to 320 x 320 as in the
// paper, is used only to acquire or reacquire. Acquiring, its best few boxes
// (even weak ones: a marker at 50 m is 3 x 6 px there) are each verified on
// a crop at native resolution, and the best verified one starts the track.
#pragma once

#include <array>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "tracker/detector.h"
#include "tracker/kalman.h"
#include "tracker/marker_fit.h"
#include "tracker/ring_proposals.h"

namespace ldy::tracker {

enum class CheckerMode { kV2, kV1, kNone };  // ldy, ldy-pc1, ldy-nopc

struct TrackerOptions {
  CheckerMode checker = CheckerMode::kV2;
  int acquire_size = 320;           // full-frame input (Table 3)
  int crop_size = 128;              // input of the crop around the prediction
  double crop_factor = 3.0;         // crop side / predicted marker size
  int min_crop_px = 96;             // smallest crop side, px of the frame
  double acquire_confidence = 0.2;  // to start a track (the best candidate's crop confidence)
  double candidate_confidence = 0.01;  // full-frame boxes kept as acquisition candidates
  int acquire_candidates = 6;       // how many are verified on a native-resolution crop
  // A verified box in which the pattern fit (from fit.min_box_px) finds the
  // direction wedge wins over any that does not: a decoy (the rings without
  // the wedge) scores as high as the marker. Without the fit (ldy-pc2,
  // ldy-pc1, ldy-nopc), Profile Checker v2 looks for it on boxes this large.
  double wedge_check_px = 40.0;
  // With the fit, a candidate this large (each side) must show the wedge to
  // start a track at all, and a held track this large, wholly in the frame,
  // that shows no wedge for decoy_drop_frames detections in a row is dropped:
  // a decoy (its rings fit, no wedge) or, on a track whose wedge was found on
  // fewer than wedge_confirmed_detections detections, a white ring or disc
  // (nothing fits).
  double wedge_required_px = 20.0;
  int decoy_drop_frames = 6;
  int wedge_confirmed_detections = 3;
  // When the network misses a held marker at least this large, the pattern
  // fit at the prediction is tried; with the wedge found, it is the frame's
  // measurement.
  double fit_on_miss_px = 40.0;
  // Acquisition at native resolution (tracker/ring_proposals.h): each frame
  // the best few ring proposals not yet rejected are verified on crops; the
  // squashed full frame is searched only after this many frames in a row
  // found nothing that way (0: never), and then for one frame.
  bool native_proposals = true;
  int proposals_verified_per_frame = 3;  // the best verified wins: distractors rank high too
  // Crop input of the verification: 96, native resolution for a 96 px crop,
  // where far markers pass best (a 70 m start locks on frame 0, against
  // frame 12 at 128). When several pass they are ranked again at crop_size:
  // at 96 the network scored a 14 px marker 0.59 and a decoy beside it 0.58,
  // at 128 0.74 and 0.65.
  int verify_input_size = 96;
  int full_frame_after = 3;
  // A track lost while its marker was larger than this is searched for in the
  // full frame only: the proposals' widths stop at 27 px, and parts of a
  // large marker can pass for a small one.
  double proposals_max_marker_px = 40.0;
  int rejected_memory_frames = 15;  // a rejected proposal is not verified again for this long
  double track_confidence = 0.05;   // to keep it from a crop
  // A track whose wedge was found on fewer than wedge_confirmed_detections
  // detections and whose last weak_track_detections detections average under
  // weak_track_confidence is held (cropped, predicted) but output as lost:
  // the white rings, discs and decoys of 7-20 px that pass the acquisition
  // threshold score 0.35 at the median, the marker 0.55 (its 5th percentile
  // 0.37; 0.4-0.8 at 100-110 m over concrete), and a white ring of 20-40 px
  // held by the crops 0.05-0.2.
  int weak_track_detections = 4;
  double weak_track_confidence = 0.3;
  // Wedge evidence, with the fit (the ldy mode): the wedge is 1-3 px across
  // on a 7-20 px marker, too little for the fit on one frame, but the ring's
  // rise and the disc's fall over its 45 degrees (tracker/marker_fit.h,
  // wedge_profile) summed over a track's last wedge_evidence_detections
  // detections stand out of the noise. A track is *confirmed* once that sum
  // shows both, each at least wedge_evidence_turn of the contrast and
  // wedge_evidence_z in units of the scatter; or, on a sheet narrower than
  // wedge_evidence_small_px (whose ring, under 2.3 px in radius, blurs into
  // the centre disc), once the disc's fall alone reaches
  // wedge_evidence_small_fall and wedge_evidence_small_z, with no fall of the
  // ring; or once the fit has found the wedge on wedge_confirmed_detections
  // detections. Until then it is held (cropped, predicted) but output as
  // lost, and after unconfirmed_drop_detections detections it is dropped and
  // its place not searched again for rejected_memory_frames. Measured over 8
  // frames from the true box (docs/tracker.md): the marker z 6.8 or more
  // (5th percentile) from 10 px, the disc's z 8.7 and fall 0.61 from 6 px;
  // the look-alikes of the no-marker set z at most 3.5, and none with the
  // disc's z 6 and fall 0.45 under 10 px.
  bool wedge_evidence = true;
  double wedge_evidence_z = 5.0;
  double wedge_evidence_turn = 0.25;
  double wedge_evidence_small_px = 10.0;
  double wedge_evidence_small_z = 6.0;
  double wedge_evidence_small_fall = 0.45;
  int wedge_evidence_detections = 8;
  // Acquiring, a candidate in which the wedge is seen on its frame ranks
  // with those in which the fit finds it, and passes with a confidence from
  // this (under acquire_confidence): a marker in fog that the network doubts.
  double wedge_evidence_confidence = 0.05;
  int unconfirmed_drop_detections = 12;
  double gate_chi2 = 13.8;          // 99.9 % of a 2-D Gaussian
  double gate_min_px = 6.0;         // never gate tighter than this
  // Nor may a held track's detection be larger than the prediction by more
  // than this factor: a weak box around a whole crop (a 300 px box in the
  // crop of a 10 px look-alike) is not the marker, and a descent at 4 m/s
  // grows the marker by 15 % a frame at 1 m. Such a box is taken only where
  // the pattern fit finds the marker in it, wedge and all (a near sheet's
  // network box can jump). Smaller is allowed: the network may box only the
  // inner rings of a near sheet, and the fit then finds the sheet.
  double size_gate_ratio = 2.0;
  // Predicted this long after its last detection (seconds of the frames'
  // time stamps, so a sparse or a real-time sequence coasts as long as a
  // 30 fps one), or once the prediction has left the frame, the track is lost.
  double max_predicted_s = 1.0;
  int search_after_frames = 5;      // predicted this long: search the full frame again (and restart there)
  double large_box_px = 150.0;      // boxes at least this wide and high go through the Profile Checker
  // Smaller boxes (from fit.min_box_px) get the pattern fit (tracker/marker_fit.h)
  // in the ldy mode (Profile Checker v2): a sub-pixel centre and a heading.
  bool fit_small_markers = true;
  MarkerFitOptions fit;
  double fit_centre_noise_px = 0.3;   // Kalman noise of a fitted centre
  HeadingOptions heading;
  int heading_hold_frames = 15;       // report the filtered heading this long after its last measurement
  bool full_frame_every_frame = false;  // the paper's plain pipeline: no crops (for comparison)
  KalmanOptions kalman;
};

// The options of an ldy method name: ldy (the pattern fit and Profile
// Checker v2), ldy-pc2 (the paper's: v2 on large boxes only), ldy-pc1,
// ldy-nopc; nullopt for any other name.
std::optional<TrackerOptions> tracker_options_for_method(const std::string& method);

enum class TrackState { kDetected, kPredicted, kLost };
const char* to_string(TrackState state);

struct StageTimes {
  double preprocess_ms = 0, detect_ms = 0, profile_ms = 0, kalman_ms = 0, total_ms = 0;
};

// What the tracker did on a frame, for the latency cost model
// (tracker/cost_model.h): each call of the expensive stages.
struct TrackerWork {
  std::vector<int> detector_inputs;    // the input side of each detector call
  std::vector<double> fit_boxes_px;    // the box's longer side of each pattern fit
  int ring_searches = 0;               // native-resolution ring proposal passes
  int profile_checks = 0;              // Profile Checker v1/v2 runs
  int wedge_profiles = 0;              // wedge evidence taken (tracker/marker_fit.h, wedge_profile)
};

struct TrackResult {
  TrackState state = TrackState::kLost;
  std::optional<std::array<double, 2>> center_px;
  std::optional<double> direction_deg;   // the filtered heading; null when unknown
  double direction_confidence = 0.0;     // 0..1, from the heading filter's uncertainty
  bool direction_measured = false;       // this frame's direction measurement was accepted
  bool direction_gated = false;          // ... was rejected by the heading filter's gate
  std::optional<std::array<double, 4>> bbox_px;
  double confidence = 0.0;               // the detection's; 0 when predicted or lost
  bool used_full_frame = false;
  bool refined = false;                  // the Profile Checker or the pattern fit measured the centre
  StageTimes times;
  TrackerWork work;
};

class MarkerTracker {
 public:
  MarkerTracker(Detector& detector, TrackerOptions options);

  // Forgets the track (a new sequence starts).
  void reset();
  // One frame (8-bit BGR) at time_s seconds.
  TrackResult process(const cv::Mat& bgr, double time_s);
  // Before the first frame, as a drone's computer starts before its camera:
  // touches the buffers for frames of this size and makes the network's
  // first call at each input size, so that the first frame costs what any
  // acquisition costs (the first touches cost about 50 ms on the 2-core
  // Xeon). Changes no result.
  void prepare(const cv::Size& frame_size);

 private:
  void drop_track();  // the track ends; the search starts again
  // The wedge_evidence rules on a profile (one detection's, or a sum).
  bool shows_wedge(const WedgeProfile& profile) const;

  Detector& detector_;
  TrackerOptions options_;
  MarkerKalman kalman_;
  HeadingKalman heading_;
  int last_heading_frame_ = -1000000;
  std::optional<double> last_time_s_;
  int predicted_frames_ = 0;
  double last_detection_s_ = 0.0;  // time of the track's last detection
  int frame_index_ = 0;
  int proposal_misses_ = 0;  // acquisition frames in a row whose proposals verified nothing
  int no_wedge_frames_ = 0;  // detections in a row, large enough to show it, without the wedge
  int wedge_detections_ = 0;  // the track's detections with the wedge found
  bool confirmed_ = false;    // the track has shown the wedge (options: wedge_evidence)
  int unconfirmed_detections_ = 0;  // the track's detections before it was confirmed
  std::deque<WedgeProfile> recent_profiles_;  // of the track's last detections, while not confirmed
  std::deque<double> recent_confidences_;  // of the track's last detections
  double last_marker_px_ = 0.0;  // the size of the last detection in this sequence
  struct Rejected {
    Eigen::Vector2d centre;
    double width_px;
    int frame;
  };
  std::vector<Rejected> rejected_;
  RingProposer proposer_;
  cv::Mat gray_;  // reused frame to frame
};

}  // namespace ldy::tracker
