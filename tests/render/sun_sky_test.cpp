#include "render/sun_sky.h"

#include <cmath>

#include <gtest/gtest.h>

namespace ldy::render {
namespace {

struct Reference {
  const char* source;
  CivilTime time;
  double latitude_deg, longitude_deg;
  double elevation_deg, azimuth_deg;  // published values
};

// Published solar-calculator outputs, three dates and places:
// - NREL's SPA paper (Reda and Andreas 2004, table A5.1): Golden, Colorado,
//   2003-10-17 12:30:30 MST; topocentric zenith 50.11162 deg, azimuth 194.34024 deg.
// - Wolfram|Alpha, Vancouver (49.253 N, 123.13 W), 2019-03-31 at 17:00 and 22:00 UTC.
// - The NOAA Solar Calculator, 2012-12-22 12:00 UTC at 41 N and 41 S on the meridian.
const Reference kReferences[] = {
    {"NREL SPA, Golden CO", {2003, 10, 17, 12.5 + 30.0 / 3600, -7.0}, 39.742476, -105.1786,
     90.0 - 50.11162, 194.34024},
    {"Wolfram|Alpha, Vancouver 17:00 UTC", {2019, 3, 31, 17.0, 0.0}, 49.253, -123.13, 28.7791, 120.573},
    {"Wolfram|Alpha, Vancouver 22:00 UTC", {2019, 3, 31, 22.0, 0.0}, 49.253, -123.13, 39.9957, 214.564},
    {"NOAA, 41 N 0 E", {2012, 12, 22, 12.0, 0.0}, 41.0, 0.0, 25.6, 180.3},
    {"NOAA, 41 S 0 E", {2012, 12, 22, 12.0, 0.0}, -41.0, 0.0, 72.44, 359.09},
};

double angle_difference(double a, double b) {
  double d = std::fmod(std::abs(a - b), 360.0);
  return d > 180.0 ? 360.0 - d : d;
}

TEST(SolarPosition, MatchesPublishedCalculatorsWithinTwoTenthsOfADegree) {
  for (const Reference& ref : kReferences) {
    const SolarPosition sun = solar_position(ref.time, ref.latitude_deg, ref.longitude_deg);
    EXPECT_NEAR(sun.elevation_deg, ref.elevation_deg, 0.2) << ref.source;
    EXPECT_LT(angle_difference(sun.azimuth_deg, ref.azimuth_deg), 0.2) << ref.source;
  }
}

TEST(SolarPosition, UtcOffsetIsTheSameInstant) {
  const SolarPosition utc = solar_position({2017, 9, 20, 5.0, 0.0}, 37.5585, 126.9986);
  const SolarPosition seoul = solar_position({2017, 9, 20, 14.0, 9.0}, 37.5585, 126.9986);
  EXPECT_NEAR(utc.elevation_deg, seoul.elevation_deg, 1e-9);
  EXPECT_NEAR(utc.azimuth_deg, seoul.azimuth_deg, 1e-9);
}

TEST(SolarPosition, ParsesDatesAndClockTimes) {
  CivilTime t;
  EXPECT_EQ(parse_date("2017-09-20", t), "");
  EXPECT_EQ(t.month, 9);
  EXPECT_NE(parse_date("2017-02-30", t), "");
  EXPECT_NE(parse_date("20-09-2017x", t), "");
  double h = 0;
  EXPECT_EQ(parse_clock("18:30", h), "");
  EXPECT_DOUBLE_EQ(h, 18.5);
  EXPECT_NE(parse_clock("25:00", h), "");
  EXPECT_NE(parse_clock("noon", h), "");
}

TEST(SkyLight, AfternoonIsBrighterAndBluerThanEvening) {
  const CivilTime afternoon{2017, 9, 22, 14.0, 9.0}, evening{2017, 9, 22, 18.0, 9.0};
  const SkyLight a = make_sky_light(solar_position(afternoon, 37.5585, 126.9986), 3.0, 0.0);
  const SkyLight e = make_sky_light(solar_position(evening, 37.5585, 126.9986), 3.0, 0.0);
  EXPECT_GT(a.sun_elevation_deg, 40.0);
  EXPECT_GT(e.sun_elevation_deg, 0.0);
  EXPECT_LT(e.sun_elevation_deg, 10.0);
  EXPECT_GT(a.horizontal_lux(), 5.0 * e.horizontal_lux());
  // Clear daylight on the ground lies in the tens of kilolux.
  EXPECT_GT(a.horizontal_lux(), 40000.0);
  EXPECT_LT(a.horizontal_lux(), 130000.0);
  // The low sun is reddened: its blue/red ratio is lower.
  EXPECT_LT(e.sun_normal_lux[2] / e.sun_normal_lux[0], a.sun_normal_lux[2] / a.sun_normal_lux[0]);
  // The sky is bluer than the sun.
  EXPECT_GT(a.sky_horizontal_lux[2] / a.sky_horizontal_lux[0], a.sun_normal_lux[2] / a.sun_normal_lux[0]);
}

TEST(SkyLight, CloudsDimTheSunAndSoftenIt) {
  const SolarPosition sun = solar_position({2017, 9, 22, 12.0, 9.0}, 37.5585, 126.9986);
  const SkyLight clear = make_sky_light(sun, 3.0, 0.0);
  const SkyLight cloudy = make_sky_light(sun, 3.0, 0.9);
  EXPECT_LT(cloudy.horizontal_lux(), clear.horizontal_lux());
  EXPECT_LT(luminance(cloudy.sun_normal_lux), 0.3 * luminance(clear.sun_normal_lux));
  EXPECT_GT(cloudy.sun_angular_radius_deg, clear.sun_angular_radius_deg);
  EXPECT_NEAR(clear.sun_angular_radius_deg, 0.265, 1e-12);
}

}  // namespace
}  // namespace ldy::render
