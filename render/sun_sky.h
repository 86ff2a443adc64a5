// Time-of-day lighting: the sun's position from date, time and place (NOAA's
// implementation of Meeus' algorithms, good to ~0.01 deg for 1800-2100), and
// the sun's colour and sky light from Preetham et al.'s analytic clear-sky
// model (SIGGRAPH 1999), driven by turbidity and dimmed by cloud cover.
#pragma once

#include <string>

#include <Eigen/Core>

namespace ldy::render {

struct SolarPosition {
  double elevation_deg = 0.0;  // above the horizon, refraction included
  double azimuth_deg = 0.0;    // clockwise from north
  double declination_deg = 0.0;
  double equation_of_time_min = 0.0;
  // Unit vector toward the sun, world frame (x east, y north, z up).
  Eigen::Vector3d direction_world() const;
};

struct CivilTime {
  int year = 2017, month = 9, day = 20;
  double hours = 14.0;        // local clock time, 0..24
  double utc_offset_h = 9.0;  // local = UTC + offset (Seoul: +9)
};

// Parses "YYYY-MM-DD" and "HH:MM[:SS]"; returns an error message or empty.
std::string parse_date(const std::string& text, CivilTime& out);
std::string parse_clock(const std::string& text, double& hours_out);

SolarPosition solar_position(const CivilTime& time, double latitude_deg, double longitude_deg,
                             bool refraction = true);

// Linear RGB (Rec. 709 / sRGB primaries) in lux-like units of illuminance.
using Rgb = Eigen::Array3d;

struct SkyLight {
  Rgb sun_normal_lux = Rgb::Zero();  // direct sun on a plane facing the sun
  Rgb sky_horizontal_lux = Rgb::Zero();  // diffuse sky on a horizontal plane
  double sun_angular_radius_deg = 0.265;  // half of the 0.53 deg disc, grown by clouds
  Eigen::Vector3d sun_direction_world = Eigen::Vector3d::UnitZ();
  double sun_elevation_deg = 90.0;
  double sun_azimuth_deg = 0.0;
  double turbidity = 3.0;
  double cloud_cover = 0.0;

  // Total illuminance on a horizontal, unshadowed plane (luminance channel).
  double horizontal_lux() const;
  // Sky radiance (cd/m^2 per channel) seen along a world direction; for rays that miss.
  Rgb sky_radiance(const Eigen::Vector3d& direction_world) const;
};

// turbidity in [1.7, 10]; cloud_cover in [0, 1].
SkyLight make_sky_light(const SolarPosition& sun, double turbidity, double cloud_cover);

// Rec. 709 luminance of a linear RGB triple.
double luminance(const Rgb& rgb);

}  // namespace ldy::render
