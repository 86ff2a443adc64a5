#include "tracker/marker_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include <opencv2/core.hpp>

#include "tracker/profile_checker.h"
#include "tracker/ring_proposals.h"

namespace ldy::tracker {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// The paper's gray: the mean of R, G and B, over a region of the frame, into
// a full-size image (zero outside `region`) that is reused frame to frame: a
// fresh frame-sized buffer costs milliseconds of page faults.
const cv::Mat& gray_mean(const cv::Mat& bgr, const cv::Rect& region, cv::Mat& gray) {
  gray.create(bgr.size(), CV_8U);
  gray.setTo(0);  // outside the region, as a fresh image (the Profile Checker may read past it)
  const cv::Rect r = region & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (r.area() > 0) cv::transform(bgr(r), gray(r), cv::Matx13f(1.0f / 3, 1.0f / 3, 1.0f / 3));
  return gray;
}

}  // namespace

std::optional<TrackerOptions> tracker_options_for_method(const std::string& method) {
  TrackerOptions options;
  if (method == "ldy") {
    options.checker = CheckerMode::kV2;
  } else if (method == "ldy-pc2") {  // the paper's: v2 on large boxes, box centres below
    options.checker = CheckerMode::kV2;
    options.fit_small_markers = false;
  } else if (method == "ldy-pc1") {
    options.checker = CheckerMode::kV1;
  } else if (method == "ldy-nopc") {
    options.checker = CheckerMode::kNone;
  } else {
    return std::nullopt;
  }
  return options;
}

const char* to_string(TrackState state) {
  switch (state) {
    case TrackState::kDetected: return "detected";
    case TrackState::kPredicted: return "predicted";
    case TrackState::kLost: return "lost";
  }
  return "lost";
}

MarkerTracker::MarkerTracker(Detector& detector, TrackerOptions options)
    : detector_(detector), options_(options), kalman_(options.kalman), heading_(options.heading) {}

void MarkerTracker::reset() {
  drop_track();
  last_time_s_.reset();
  proposal_misses_ = 0;
  last_marker_px_ = 0.0;
  rejected_.clear();
}

void MarkerTracker::drop_track() {
  kalman_.reset();
  heading_.reset();
  predicted_frames_ = 0;
  no_wedge_frames_ = 0;
  wedge_detections_ = 0;
  confirmed_ = false;
  unconfirmed_detections_ = 0;
  recent_profiles_.clear();
  recent_confidences_.clear();
}

void MarkerTracker::prepare(const cv::Size& frame_size) {
  const cv::Mat blank(frame_size, CV_8UC3, cv::Scalar::all(0));
  proposer_.find(gray_mean(blank, cv::Rect(0, 0, blank.cols, blank.rows), gray_));
  for (int size : {options_.verify_input_size, options_.crop_size, options_.acquire_size})
    detector_.detect(blank, cv::Rect(0, 0, std::min(size, blank.cols), std::min(size, blank.rows)), size);
}

bool MarkerTracker::shows_wedge(const WedgeProfile& profile) const {
  const WedgeStrength evidence = wedge_strength(profile);
  const bool both = evidence.z >= options_.wedge_evidence_z && evidence.ring_rise >= options_.wedge_evidence_turn &&
                    evidence.disc_fall >= options_.wedge_evidence_turn;
  const bool disc_alone = profile.width_px < options_.wedge_evidence_small_px &&
                          evidence.disc_z >= options_.wedge_evidence_small_z &&
                          evidence.disc_fall >= options_.wedge_evidence_small_fall && evidence.ring_rise >= 0.0;
  return both || disc_alone;
}

TrackResult MarkerTracker::process(const cv::Mat& bgr, double time_s) {
  const auto start = Clock::now();
  // The pattern fit belongs to the ldy mode (Profile Checker v2) only.
  const bool fit_enabled = options_.checker == CheckerMode::kV2 && options_.fit_small_markers;
  TrackResult result;
  auto t = Clock::now();
  const double dt = last_time_s_ ? time_s - *last_time_s_ : 0.0;
  last_time_s_ = time_s;
  if (kalman_.initialised()) kalman_.predict(dt);
  heading_.predict(dt);
  result.times.kalman_ms += ms_since(t);

  // Where to look: a crop around the prediction while a track is held.
  // After a few frames without a detection the prediction may have drifted
  // (a bad measurement corrupts the velocity): search the whole frame again.
  const bool searching = kalman_.initialised() && predicted_frames_ >= options_.search_after_frames;
  const bool tracking = kalman_.initialised() && !options_.full_frame_every_frame && !searching;
  cv::Rect window(0, 0, bgr.cols, bgr.rows);
  int input_size = options_.acquire_size;
  // A square of the given side around a centre (padded where it leaves the
  // frame, as in training), at least min_crop_px, at most the longer side.
  auto square_around = [&](const Eigen::Vector2d& c, double side) {
    const int s = static_cast<int>(
        std::lround(std::clamp<double>(side, options_.min_crop_px, std::max(bgr.cols, bgr.rows))));
    return cv::Rect(static_cast<int>(std::lround(c.x() + 0.5 - s / 2.0)),
                    static_cast<int>(std::lround(c.y() + 0.5 - s / 2.0)), s, s);
  };
  if (tracking) {
    window = square_around(kalman_.centre(),
                           options_.crop_factor * kalman_.size() + 4.0 * kalman_.centre_sigma_px());
    input_size = options_.crop_size;
  }
  result.used_full_frame = input_size == options_.acquire_size;

  // The expensive stages, each call noted for the cost model.
  auto detect = [&](const cv::Rect& w, int size, double min_confidence = -1.0) {
    result.work.detector_inputs.push_back(size);
    return detector_.detect(bgr, w, size, min_confidence);
  };
  auto fit_in = [&](const cv::Mat& gray, const std::array<double, 4>& box) {
    result.work.fit_boxes_px.push_back(std::max(box[2] - box[0], box[3] - box[1]));
    return fit_marker(gray, box, options_.fit);
  };

  auto centre_of = [](const ImageDetection& d) {
    return Eigen::Vector2d((d.bbox_px[0] + d.bbox_px[2]) / 2, (d.bbox_px[1] + d.bbox_px[3]) / 2);
  };

  t = Clock::now();
  std::optional<ImageDetection> chosen_detection;
  std::optional<MarkerFit> fit_at_prediction;  // the fit that stood in for a missed detection
  std::optional<MarkerFit> fit_of_chosen;      // the chosen box's fit, where it was taken already
  if (tracking || options_.full_frame_every_frame) {
    const std::vector<ImageDetection> detections = detect(window, input_size);
    // The best detection that passes the gate (the plain flow: the best one).
    // While tracking with the fit, where that box is large enough to show the
    // wedge and the fit does not find it there, the next gated boxes are
    // tried, and the first in which the fit finds it wins: a decoy beside
    // the marker can outscore it in the crop (0.28 against 0.2 at 20 m, after
    // skipped frames have widened the gate).
    constexpr size_t kWedgeAlternatives = 3;  // gated boxes tried after the best
    std::vector<ImageDetection> gated;
    for (const ImageDetection& d : detections) {
      if (kalman_.initialised()) {
        if (d.confidence < options_.track_confidence) break;  // sorted by confidence
        const Eigen::Vector2d centre = centre_of(d);
        const bool near = (centre - kalman_.centre()).norm() <= options_.gate_min_px ||
                          kalman_.centre_distance2(centre, options_.kalman.measurement_px + 0.05 * kalman_.size()) <=
                              options_.gate_chi2;
        const double size = 0.5 * ((d.bbox_px[2] - d.bbox_px[0]) + (d.bbox_px[3] - d.bbox_px[1]));
        if (!near) continue;
        // Much larger than predicted: the marker only where the pattern fit
        // finds it, wedge and all, in that box (a near sheet whose network
        // box jumped).
        if (size > options_.size_gate_ratio * kalman_.size()) {
          if (!fit_enabled) continue;
          const MarkerFit fit = fit_in(gray_mean(bgr, marker_fit_region(d.bbox_px, bgr.size()), gray_), d.bbox_px);
          if (!fit.found || !fit.direction_deg) continue;
        }
      } else if (d.confidence < options_.acquire_confidence) {
        break;
      }
      gated.push_back(d);
      if (!fit_enabled || !tracking || gated.size() > kWedgeAlternatives) break;
    }
    std::optional<MarkerFit> best_fit;
    for (size_t k = 0; gated.size() > 1 && k < gated.size() && k <= kWedgeAlternatives; ++k) {
      const auto& b = gated[k].bbox_px;
      if (std::min(b[2] - b[0], b[3] - b[1]) < options_.wedge_required_px) {
        if (k == 0) break;  // the best is too small to show it
        continue;
      }
      const MarkerFit fit = fit_in(gray_mean(bgr, marker_fit_region(b, bgr.size()), gray_), b);
      if (k == 0) best_fit = fit;
      if (fit.found && fit.direction_deg) {
        chosen_detection = gated[k];
        fit_of_chosen = fit;
        break;
      }
    }
    if (!chosen_detection && !gated.empty()) {
      chosen_detection = gated.front();
      fit_of_chosen = best_fit;
    }
    // The network missed a held marker large enough for the fit: where the
    // fit finds the pattern, wedge and all, at the prediction, that is the
    // measurement (a near sheet half out of the frame, which the network
    // no longer boxes).
    const double predicted_size = kalman_.size();
    if (!chosen_detection && tracking && fit_enabled && predicted_size >= options_.fit_on_miss_px) {
      // A box 1.3 times the prediction: the fit then searches sheets of 0.9 to
      // 1.3 times its size, and a near marker grows faster than predicted.
      const Eigen::Vector2d c = kalman_.centre();
      const double half = 0.65 * predicted_size;
      const std::array<double, 4> predicted{c.x() - half, c.y() - half, c.x() + half, c.y() + half};
      const MarkerFit fit = fit_in(gray_mean(bgr, marker_fit_region(predicted, bgr.size()), gray_), predicted);
      if (fit.found && fit.direction_deg) {
        chosen_detection = ImageDetection{predicted, 0.0};
        fit_at_prediction = fit;
      }
    }
  } else {
    // Acquire. A candidate is verified on a crop at native resolution: the
    // verified box must be the candidate, not a neighbour in its crop, and a
    // decoy (the rings without the wedge) can look as confident as the
    // marker, so where a box is large enough to show it, the direction wedge
    // found by Profile Checker v2 outranks any confidence.
    struct Verified {
      ImageDetection detection;
      double score;  // confidence, + 1 where the wedge was found
    };
    // The wedge's evidence on this frame alone (a far marker's, where the
    // fit cannot see it).
    auto wedge_on_frame = [&](const std::array<double, 4>& b) {
      const auto t0 = Clock::now();
      ++result.work.wedge_profiles;
      const WedgeProfile seen = wedge_profile(gray_mean(bgr, marker_fit_region(b, bgr.size()), gray_), b);
      result.times.profile_ms += ms_since(t0);
      return seen.valid && shows_wedge(seen);
    };
    auto verify = [&](const Eigen::Vector2d& centre, double size, int crop_input) -> std::optional<Verified> {
      const cv::Rect crop = square_around(centre, options_.crop_factor * size);
      for (ImageDetection v : detect(crop, crop_input)) {
        if ((centre_of(v) - centre).norm() > std::max(8.0, size)) continue;
        // A weak box passes where the wedge is seen in it (a marker in fog,
        // 8-12 gray levels of contrast, that the network doubts).
        const bool evidence = fit_enabled && options_.wedge_evidence && v.confidence < options_.acquire_confidence &&
                              v.confidence >= options_.wedge_evidence_confidence && wedge_on_frame(v.bbox_px);
        if (v.confidence < options_.acquire_confidence && !evidence) return std::nullopt;
        // A marker filling half the crop may be cut by it (a proposal's crop
        // is sized for a far marker): look again with a crop sized for the box.
        const double found = std::max(v.bbox_px[2] - v.bbox_px[0], v.bbox_px[3] - v.bbox_px[1]);
        if (found > 0.5 * crop.width) {
          const cv::Rect again = square_around(centre_of(v), options_.crop_factor * found);
          for (const ImageDetection& w : detect(again, options_.crop_size))
            if ((centre_of(w) - centre_of(v)).norm() <= std::max(8.0, 0.5 * found)) {
              if (w.confidence >= options_.acquire_confidence) v = w;
              break;
            }
        }
        double score = v.confidence;
        const auto& b = v.bbox_px;
        if (fit_enabled && std::min(b[2] - b[0], b[3] - b[1]) >= options_.fit.min_box_px) {
          // The wedge, found by the pattern fit from 12 px up.
          const MarkerFit fit = fit_in(gray_mean(bgr, marker_fit_region(b, bgr.size()), gray_), b);
          const bool wedge = (fit.found && fit.direction_deg) || evidence ||
                             (options_.wedge_evidence && wedge_on_frame(b));
          if (wedge) score += 1.0;
          if (!wedge && std::min(b[2] - b[0], b[3] - b[1]) >= options_.wedge_required_px) return std::nullopt;
        } else if (fit_enabled && options_.wedge_evidence && (evidence || wedge_on_frame(b))) {
          score += 1.0;  // under the fit's 12 px
        } else if (b[2] - b[0] >= options_.wedge_check_px && b[3] - b[1] >= options_.wedge_check_px) {
          const double margin = 0.15 * std::max(b[2] - b[0], b[3] - b[1]);
          const cv::Rect region(static_cast<int>(b[0] - margin), static_cast<int>(b[1] - margin),
                                static_cast<int>(b[2] - b[0] + 2 * margin), static_cast<int>(b[3] - b[1] + 2 * margin));
          ++result.work.profile_checks;
          if (profile_checker_v2(gray_mean(bgr, region, gray_), b).direction_deg) score += 1.0;
        }
        return Verified{v, score};
      }
      return std::nullopt;
    };
    std::vector<Verified> verified;
    const bool use_proposals = options_.native_proposals && last_marker_px_ <= options_.proposals_max_marker_px &&
                               (options_.full_frame_after <= 0 || proposal_misses_ < options_.full_frame_after);
    if (use_proposals) {
      // The best few ring proposals of the native frame not rejected lately.
      result.used_full_frame = false;
      rejected_.erase(std::remove_if(rejected_.begin(), rejected_.end(),
                                     [&](const Rejected& r) {
                                       return frame_index_ - r.frame > options_.rejected_memory_frames;
                                     }),
                      rejected_.end());
      ++result.work.ring_searches;
      const std::vector<RingProposal> proposals = proposer_.find(gray_mean(bgr, cv::Rect(0, 0, bgr.cols, bgr.rows), gray_));
      int tried = 0;
      for (const RingProposal& p : proposals) {
        const Eigen::Vector2d centre(p.center_px[0], p.center_px[1]);
        const bool seen = std::any_of(rejected_.begin(), rejected_.end(), [&](const Rejected& r) {
          return (r.centre - centre).norm() < std::max(3.0, 0.5 * std::max(r.width_px, p.width_px));
        });
        // A proposal within a box's size of a box already verified is that
        // object again: a far marker's rings respond at points up to 10 px
        // apart (the 6 px scale fits its parts).
        const bool verified_already = std::any_of(verified.begin(), verified.end(), [&](const Verified& v) {
          const auto& b = v.detection.bbox_px;
          return (centre - centre_of(v.detection)).norm() < std::max(b[2] - b[0], b[3] - b[1]);
        });
        if (seen || verified_already) continue;
        const double side = std::max<double>(options_.min_crop_px, options_.crop_factor * p.width_px);
        const int input = side <= 1.34 * options_.verify_input_size ? options_.verify_input_size : options_.crop_size;
        if (auto v = verify(centre, std::max(p.width_px, side / options_.crop_factor), input))
          verified.push_back(*v);
        else
          rejected_.push_back({centre, p.width_px, frame_index_});
        if (++tried >= options_.proposals_verified_per_frame) break;
      }
      // A candidate with the wedge outranks every one without it, so only
      // the best tier can win: those with the wedge if any has it.
      const auto has_wedge = [](const Verified& v) { return v.score - v.detection.confidence >= 1.0; };
      if (std::any_of(verified.begin(), verified.end(), has_wedge))
        verified.erase(std::remove_if(verified.begin(), verified.end(),
                                      [&](const Verified& v) { return !has_wedge(v); }),
                       verified.end());
      // Several of it passed (a decoy or a disc beside the marker): rank them
      // again on the tracking crop's input, where the network tells them
      // apart better than at native resolution.
      if (verified.size() > 1)
        for (Verified& v : verified) {
          const double bonus = v.score - v.detection.confidence;
          const double size = std::max(v.detection.bbox_px[2] - v.detection.bbox_px[0],
                                       v.detection.bbox_px[3] - v.detection.bbox_px[1]);
          if (auto again = verify(centre_of(v.detection), std::max(size, options_.min_crop_px / options_.crop_factor),
                                  options_.crop_size))
            v.score = again->detection.confidence + bonus;
          else
            v.score = bonus;
        }
      proposal_misses_ = verified.empty() ? proposal_misses_ + 1 : 0;
    } else {
      // The paper's full frame, squashed to 320 x 320: its best candidates,
      // however weak, each verified on a crop.
      const std::vector<ImageDetection> candidates =
          detect(window, input_size, options_.candidate_confidence);
      for (int k = 0; k < std::min<int>(options_.acquire_candidates, static_cast<int>(candidates.size())); ++k) {
        const ImageDetection& c = candidates[k];
        const double size = 0.5 * ((c.bbox_px[2] - c.bbox_px[0]) + (c.bbox_px[3] - c.bbox_px[1]));
        if (auto v = verify(centre_of(c), size, options_.crop_size)) verified.push_back(*v);
      }
      proposal_misses_ = 0;
    }
    double best = -1.0;
    for (const Verified& v : verified)
      if (v.score > best) best = v.score, chosen_detection = v.detection;
    if (chosen_detection) rejected_.clear();
  }
  result.times.detect_ms = ms_since(t);
  const ImageDetection* chosen = chosen_detection ? &*chosen_detection : nullptr;

  if (chosen && searching && !options_.full_frame_every_frame) {
    drop_track();  // a fresh start where it was found
  }
  if (chosen) {
    const auto& b = chosen->bbox_px;
    const Eigen::Vector2d box_centre((b[0] + b[2]) / 2, (b[1] + b[3]) / 2);
    Eigen::Vector2d centre = box_centre;
    const double size = 0.5 * ((b[2] - b[0]) + (b[3] - b[1]));
    double noise = options_.kalman.measurement_px + 0.05 * size;
    result.confidence = chosen->confidence;
    const bool large = (b[2] - b[0]) >= options_.large_box_px && (b[3] - b[1]) >= options_.large_box_px;
    std::optional<double> measured_direction;
    double direction_noise_deg = 0.0;
    const bool use_fit = fit_enabled &&
                         std::min(b[2] - b[0], b[3] - b[1]) >= options_.fit.min_box_px;
    // One gray region for both: the fit reads more around the box.
    t = Clock::now();
    const double margin = 0.15 * std::max(b[2] - b[0], b[3] - b[1]);
    const cv::Rect profile_region(static_cast<int>(b[0] - margin), static_cast<int>(b[1] - margin),
                                  static_cast<int>(b[2] - b[0] + 2 * margin), static_cast<int>(b[3] - b[1] + 2 * margin));
    const bool profile = large && options_.checker != CheckerMode::kNone;
    const bool need_evidence = fit_enabled && options_.wedge_evidence && !confirmed_;
    const cv::Mat* gray = nullptr;
    if (profile || use_fit || need_evidence)
      gray = &gray_mean(bgr, use_fit || need_evidence ? marker_fit_region(b, bgr.size()) | profile_region : profile_region,
                        gray_);
    result.times.preprocess_ms += ms_since(t);
    // The fit first: from 12 px up it gives the centre and the heading. On
    // a large box Profile Checker v2 (the paper's) is the fallback where the
    // fit fails: measured on the benchmark set's 250-560 px markers, v2's
    // centre was 1.5-18 px off where the fit's was 0.4-1.8, and a detector's
    // box shifted by 37 px put v2's centre 37 px off and the fit's 0.3.
    bool fitted = false;
    std::optional<double> fitted_extent;  // the sheet's axis-aligned extent, px, where fitted
    if (use_fit) {
      t = Clock::now();
      const MarkerFit fit = fit_at_prediction ? *fit_at_prediction : fit_of_chosen ? *fit_of_chosen : fit_in(*gray, b);
      result.times.profile_ms += ms_since(t);
      fitted = fit.found && std::hypot(fit.center_px[0] - box_centre.x(), fit.center_px[1] - box_centre.y()) <
                                0.25 * std::max(b[2] - b[0], b[3] - b[1]);
      if (fitted) {
        centre = {fit.center_px[0], fit.center_px[1]};
        const double a = fit.rotation_deg * M_PI / 180.0;
        fitted_extent = fit.width_px * (std::abs(std::cos(a)) + std::abs(std::sin(a)));
        noise = options_.fit_centre_noise_px;
        result.refined = true;
        measured_direction = fit.direction_deg;
        // Measured on rendered markers: about 1 degree at 20 px, 0.1 at 100.
        direction_noise_deg = (0.5 + 20.0 / fit.width_px) / std::max(0.3, fit.direction_confidence);
      }
    }
    if (profile && !fitted) {
      t = Clock::now();
      ++result.work.profile_checks;
      const ProfileResult checked =
          options_.checker == CheckerMode::kV2 ? profile_checker_v2(*gray, b) : profile_checker_v1(*gray, b);
      result.times.profile_ms += ms_since(t);
      // A refined centre far from the box centre is a misfit (clutter, fog):
      // keep the box's.
      const bool plausible =
          checked.found && std::hypot(checked.center_px[0] - centre.x(), checked.center_px[1] - centre.y()) <
                               0.15 * std::max(b[2] - b[0], b[3] - b[1]);
      if (plausible) {
        centre = {checked.center_px[0], checked.center_px[1]};
        noise = options_.checker == CheckerMode::kV2 ? options_.kalman.refined_measurement_px : noise;
        result.refined = true;
        measured_direction = checked.direction_deg;
        direction_noise_deg = 1.5;
      }
    }
    if (measured_direction) {
      if (heading_.update(*measured_direction, direction_noise_deg)) {
        result.direction_measured = true;
        last_heading_frame_ = frame_index_;
      } else {
        result.direction_gated = true;
      }
    }
    // A look-alike holding the track: large enough to show the wedge, wholly
    // in the frame, and no wedge for several detections in a row, where its
    // rings fitted (a decoy) or, on a track that has not shown the wedge
    // (a white ring, a disc), where they did not. A marker that has shown
    // its wedge and then fails the fit is going behind a cover (its box
    // still found): the track coasts through that.
    if (measured_direction) ++wedge_detections_;
    if (wedge_detections_ >= options_.wedge_confirmed_detections) confirmed_ = true;
    if (need_evidence && !confirmed_) {
      // The wedge's evidence summed over the last detections.
      t = Clock::now();
      ++result.work.wedge_profiles;
      const WedgeProfile seen = wedge_profile(*gray, b);
      if (seen.valid) {
        recent_profiles_.push_back(seen);
        if (static_cast<int>(recent_profiles_.size()) > options_.wedge_evidence_detections)
          recent_profiles_.pop_front();
      }
      WedgeProfile sum;
      for (const WedgeProfile& p : recent_profiles_) {
        for (int k = 0; k < kWedgeBins; ++k) sum.ring[k] += p.ring[k], sum.disc[k] += p.disc[k];
        sum.contrast += p.contrast;
        sum.width_px += p.width_px / static_cast<double>(recent_profiles_.size());
      }
      if (!recent_profiles_.empty() && shows_wedge(sum)) confirmed_ = true;
      result.times.profile_ms += ms_since(t);
    }
    if (!confirmed_) ++unconfirmed_detections_;
    // Held this long without showing the wedge: a look-alike.
    const bool never_confirmed = fit_enabled && options_.wedge_evidence && !confirmed_ &&
                                 unconfirmed_detections_ >= options_.unconfirmed_drop_detections;
    const bool wedge_visible = fit_enabled && (fitted || !confirmed_) &&
                               std::min(b[2] - b[0], b[3] - b[1]) >= options_.wedge_required_px && b[0] >= 2 &&
                               b[1] >= 2 && b[2] <= bgr.cols - 3 && b[3] <= bgr.rows - 3;
    no_wedge_frames_ = wedge_visible && !measured_direction ? no_wedge_frames_ + 1 : 0;
    if ((options_.decoy_drop_frames > 0 && no_wedge_frames_ >= options_.decoy_drop_frames) || never_confirmed) {
      rejected_.push_back({box_centre, size, frame_index_});
      drop_track();
      last_marker_px_ = 0.0;
      TrackResult lost;
      lost.times = result.times;
      lost.work = result.work;
      lost.used_full_frame = result.used_full_frame;
      lost.state = TrackState::kLost;
      ++frame_index_;
      lost.times.total_ms = ms_since(start);
      return lost;
    }
    t = Clock::now();
    // The fitted sheet gives the box too: the detector's box size is the
    // network's guess (a 14 px marker at 50 m came out 30 px tall on two
    // frames of three), the fit's is the pattern's.
    const double measured_size = fitted_extent ? *fitted_extent : size;
    kalman_.update(centre, measured_size, noise);
    last_marker_px_ = measured_size;
    result.times.kalman_ms += ms_since(t);
    predicted_frames_ = 0;
    last_detection_s_ = time_s;
    if (chosen->confidence > 0.0) {  // (0: the fit at the prediction stood in)
      recent_confidences_.push_back(chosen->confidence);
      if (static_cast<int>(recent_confidences_.size()) > options_.weak_track_detections)
        recent_confidences_.pop_front();
    }
    result.state = TrackState::kDetected;
    // The refined centre is the measurement the filter trusts most; report
    // the filtered centre, which also smooths the box centre of small boxes.
    const Eigen::Vector2d filtered = kalman_.centre();
    result.center_px = std::array<double, 2>{filtered.x(), filtered.y()};
    const double half_w = fitted_extent ? *fitted_extent / 2 : (b[2] - b[0]) / 2;
    const double half_h = fitted_extent ? *fitted_extent / 2 : (b[3] - b[1]) / 2;
    result.bbox_px = std::array<double, 4>{filtered.x() - half_w, filtered.y() - half_h, filtered.x() + half_w,
                                           filtered.y() + half_h};
  } else if (kalman_.initialised() && time_s - last_detection_s_ <= options_.max_predicted_s + 1e-9 &&
             kalman_.centre().x() >= 0 && kalman_.centre().y() >= 0 && kalman_.centre().x() < bgr.cols &&
             kalman_.centre().y() < bgr.rows) {
    // (A prediction that left the frame ends the track: nothing there can
    // be seen, and no box is output for it.)
    ++predicted_frames_;
    result.state = TrackState::kPredicted;
    const Eigen::Vector2d c = kalman_.centre();
    const double half = kalman_.size() / 2;
    result.center_px = std::array<double, 2>{c.x(), c.y()};
    result.bbox_px = std::array<double, 4>{c.x() - half, c.y() - half, c.x() + half, c.y() + half};
  } else {
    drop_track();
    result.state = TrackState::kLost;
  }
  // A track whose recent detections are weak, and that has not shown the
  // wedge, is held but not shown. (A marker that has shown it is boxed
  // weakly as a cover slides over it: it stays shown, and coasts.)
  if (result.state != TrackState::kLost && !recent_confidences_.empty() && !confirmed_) {
    double mean = 0.0;
    for (double c : recent_confidences_) mean += c;
    mean /= static_cast<double>(recent_confidences_.size());
    if (mean < options_.weak_track_confidence || (fit_enabled && options_.wedge_evidence)) {
      result.state = TrackState::kLost;
      result.center_px.reset();
      result.bbox_px.reset();
      result.confidence = 0.0;
      result.refined = false;
      result.direction_measured = false;
    }
  }
  if (result.state != TrackState::kLost && heading_.initialised() &&
      frame_index_ - last_heading_frame_ <= options_.heading_hold_frames) {
    result.direction_deg = heading_.heading_deg();
    result.direction_confidence = std::clamp(1.0 - heading_.sigma_deg() / 20.0, 0.0, 1.0);
  }
  ++frame_index_;
  result.times.total_ms = ms_since(start);
  return result;
}

}  // namespace ldy::tracker
