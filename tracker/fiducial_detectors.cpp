#include "tracker/fiducial_detectors.h"

#include <algorithm>
#include <stdexcept>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

namespace ldy::tracker {

namespace {

// The box of the sheet from the black square's corners: scaled about the
// centre by sheet / black square.
FiducialDetection from_corners(const std::array<cv::Point2d, 4>& corners, const cv::Point2d& centre, double scale) {
  FiducialDetection d;
  d.center_px = {centre.x, centre.y};
  double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
  for (const auto& c : corners) {
    const cv::Point2d p = centre + (c - centre) * scale;
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  }
  d.bbox_px = {x0, y0, x1, y1};
  return d;
}

class AprilTagDetector : public FiducialDetector {
 public:
  explicit AprilTagDetector(int threads) : family_(tag36h11_create()), detector_(apriltag_detector_create()) {
    apriltag_detector_add_family(detector_, family_);
    detector_->quad_decimate = 1.0f;
    detector_->nthreads = std::max(1, threads);
  }
  ~AprilTagDetector() override {
    apriltag_detector_destroy(detector_);
    tag36h11_destroy(family_);
  }
  std::optional<FiducialDetection> detect(const cv::Mat& bgr, int id) override {
    cv::Mat gray;
    cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
    image_u8_t image = {gray.cols, gray.rows, static_cast<int32_t>(gray.step), gray.data};
    zarray_t* detections = apriltag_detector_detect(detector_, &image);
    std::optional<FiducialDetection> result;
    for (int i = 0; i < zarray_size(detections); ++i) {
      apriltag_detection_t* det;
      zarray_get(detections, i, &det);
      if (det->id != id || det->hamming > 0) continue;
      // libapriltag's pixel coordinates put the top-left pixel's centre at (0.5, 0.5).
      std::array<cv::Point2d, 4> corners;
      for (int k = 0; k < 4; ++k) corners[k] = {det->p[k][0] - 0.5, det->p[k][1] - 0.5};
      result = from_corners(corners, {det->c[0] - 0.5, det->c[1] - 0.5}, 1.0 / 0.8);
      break;
    }
    apriltag_detections_destroy(detections);
    return result;
  }

 private:
  apriltag_family_t* family_;
  apriltag_detector_t* detector_;
};

class ArucoDetector : public FiducialDetector {
 public:
  ArucoDetector()
      : dictionary_(cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50)),
        parameters_(cv::aruco::DetectorParameters::create()) {}
  std::optional<FiducialDetection> detect(const cv::Mat& bgr, int id) override {
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    cv::aruco::detectMarkers(bgr, dictionary_, corners, ids, parameters_);
    for (size_t i = 0; i < ids.size(); ++i) {
      if (ids[i] != id) continue;
      std::array<cv::Point2d, 4> c;
      cv::Point2d centre(0, 0);
      for (int k = 0; k < 4; ++k) c[k] = corners[i][k], centre += c[k] / 4.0;
      // The centre: where the diagonals cross (exact under perspective).
      const cv::Point2d d1 = c[2] - c[0], d2 = c[3] - c[1], r = c[1] - c[0];
      const double den = d1.x * d2.y - d1.y * d2.x;
      if (std::abs(den) > 1e-9) centre = c[0] + d1 * ((r.x * d2.y - r.y * d2.x) / den);
      return from_corners(c, centre, 1.0 / 0.75);
    }
    return std::nullopt;
  }

 private:
  cv::Ptr<cv::aruco::Dictionary> dictionary_;
  cv::Ptr<cv::aruco::DetectorParameters> parameters_;
};

}  // namespace

std::unique_ptr<FiducialDetector> make_fiducial_detector(const std::string& name, int threads) {
  if (name == "apriltag") return std::make_unique<AprilTagDetector>(threads);
  if (name == "aruco") return std::make_unique<ArucoDetector>();
  throw std::invalid_argument("unknown fiducial method '" + name + "'");
}

}  // namespace ldy::tracker
