#include "render/sun_sky.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ldy::render {

namespace {

constexpr double kDeg = M_PI / 180.0;

double wrap360(double a) {
  a = std::fmod(a, 360.0);
  return a < 0 ? a + 360.0 : a;
}

// Julian day of a proleptic Gregorian date at 0h UT (Meeus, ch. 7).
double julian_day(int year, int month, double day) {
  if (month <= 2) {
    year -= 1;
    month += 12;
  }
  const int a = year / 100;
  const int b = 2 - a + a / 4;
  return std::floor(365.25 * (year + 4716)) + std::floor(30.6001 * (month + 1)) + day + b - 1524.5;
}

// NOAA's refraction correction in degrees for a geometric elevation in degrees.
double refraction_deg(double elevation_deg) {
  if (elevation_deg > 85.0) return 0.0;
  const double te = std::tan(elevation_deg * kDeg);
  double arcsec;
  if (elevation_deg > 5.0)
    arcsec = 58.1 / te - 0.07 / (te * te * te) + 0.000086 / std::pow(te, 5);
  else if (elevation_deg > -0.575)
    arcsec = 1735.0 + elevation_deg * (-518.2 + elevation_deg * (103.4 + elevation_deg *
                                                                   (-12.79 + elevation_deg * 0.711)));
  else
    arcsec = -20.774 / te;
  return arcsec / 3600.0;
}

// Perez et al. luminance distribution: F(theta, gamma).
double perez(const double c[5], double cos_theta, double gamma) {
  const double cg = std::cos(gamma);
  return (1.0 + c[0] * std::exp(c[1] / std::max(cos_theta, 0.01))) *
         (1.0 + c[2] * std::exp(c[3] * gamma) + c[4] * cg * cg);
}

struct PreethamSky {
  double theta_sun;
  double zenith_Y, zenith_x, zenith_y;  // kcd/m^2 and CIE xy
  double cY[5], cx[5], cy[5];

  explicit PreethamSky(double T, double sun_zenith) : theta_sun(sun_zenith) {
    const double ts = sun_zenith;
    const double chi = (4.0 / 9.0 - T / 120.0) * (M_PI - 2.0 * ts);
    zenith_Y = std::max((4.0453 * T - 4.9710) * std::tan(chi) - 0.2155 * T + 2.4192, 0.0);
    const double t2 = ts * ts, t3 = t2 * ts;
    zenith_x = T * T * (0.00166 * t3 - 0.00375 * t2 + 0.00209 * ts) +
               T * (-0.02903 * t3 + 0.06377 * t2 - 0.03202 * ts + 0.00394) +
               (0.11693 * t3 - 0.21196 * t2 + 0.06052 * ts + 0.25886);
    zenith_y = T * T * (0.00275 * t3 - 0.00610 * t2 + 0.00317 * ts) +
               T * (-0.04214 * t3 + 0.08970 * t2 - 0.04153 * ts + 0.00516) +
               (0.15346 * t3 - 0.26756 * t2 + 0.06670 * ts + 0.26688);
    const double Y[5] = {0.1787 * T - 1.4630, -0.3554 * T + 0.4275, -0.0227 * T + 5.3251,
                         0.1206 * T - 2.5771, -0.0670 * T + 0.3703};
    const double X[5] = {-0.0193 * T - 0.2592, -0.0665 * T + 0.0008, -0.0004 * T + 0.2125,
                         -0.0641 * T - 0.8989, -0.0033 * T + 0.0452};
    const double Yc[5] = {-0.0167 * T - 0.2608, -0.0950 * T + 0.0092, -0.0079 * T + 0.2102,
                          -0.0441 * T - 1.6537, -0.0109 * T + 0.0529};
    std::copy(Y, Y + 5, cY);
    std::copy(X, X + 5, cx);
    std::copy(Yc, Yc + 5, cy);
  }

  // Linear sRGB radiance in cd/m^2 for a view direction with zenith angle theta
  // and angle gamma to the sun.
  Rgb radiance(double cos_theta, double gamma) const {
    const double Y = zenith_Y * 1000.0 * perez(cY, cos_theta, gamma) / perez(cY, 1.0, theta_sun);
    const double x = zenith_x * perez(cx, cos_theta, gamma) / perez(cx, 1.0, theta_sun);
    const double y = zenith_y * perez(cy, cos_theta, gamma) / perez(cy, 1.0, theta_sun);
    const double X = x / y * Y;
    const double Z = (1.0 - x - y) / y * Y;
    Rgb rgb(3.2406 * X - 1.5372 * Y - 0.4986 * Z, -0.9689 * X + 1.8758 * Y + 0.0415 * Z,
            0.0557 * X - 0.2040 * Y + 1.0570 * Z);
    return rgb.max(0.0);
  }
};

// Direct-beam transmittance at wavelength lambda_um (Preetham, appendix A.2):
// Rayleigh scattering and Angstrom aerosol attenuation for turbidity T.
double beam_transmittance(double lambda_um, double T, double air_mass) {
  const double beta = 0.04608 * T - 0.04586;
  const double tau_rayleigh = 0.008735 * std::pow(lambda_um, -4.08);
  const double tau_aerosol = beta * std::pow(lambda_um, -1.3);
  return std::exp(-air_mass * (tau_rayleigh + tau_aerosol));
}

}  // namespace

Eigen::Vector3d SolarPosition::direction_world() const {
  const double el = elevation_deg * kDeg, az = azimuth_deg * kDeg;
  return Eigen::Vector3d(std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el));
}

std::string parse_date(const std::string& text, CivilTime& out) {
  int y, m, d;
  char tail;
  if (std::sscanf(text.c_str(), "%d-%d-%d%c", &y, &m, &d, &tail) != 3)
    return "expected a date as YYYY-MM-DD, got '" + text + "'";
  static const int kDays[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (y < 1800 || y > 2100) return "year must lie in 1800..2100";
  if (m < 1 || m > 12 || d < 1 || d > kDays[m - 1]) return "no such date: '" + text + "'";
  out.year = y;
  out.month = m;
  out.day = d;
  return {};
}

std::string parse_clock(const std::string& text, double& hours_out) {
  int h, m;
  double s = 0.0;
  char tail;
  const int n = std::sscanf(text.c_str(), "%d:%d:%lf%c", &h, &m, &s, &tail);
  if (n != 2 && n != 3) return "expected a time as HH:MM or HH:MM:SS, got '" + text + "'";
  if (h < 0 || h > 23 || m < 0 || m > 59 || s < 0 || s >= 60)
    return "no such time of day: '" + text + "'";
  hours_out = h + m / 60.0 + s / 3600.0;
  return {};
}

SolarPosition solar_position(const CivilTime& time, double latitude_deg, double longitude_deg,
                             bool refraction) {
  const double ut_hours = time.hours - time.utc_offset_h;
  const double jd = julian_day(time.year, time.month, time.day) + ut_hours / 24.0;
  const double T = (jd - 2451545.0) / 36525.0;

  const double L0 = wrap360(280.46646 + T * (36000.76983 + 0.0003032 * T));
  const double M = 357.52911 + T * (35999.05029 - 0.0001537 * T);
  const double e = 0.016708634 - T * (0.000042037 + 0.0000001267 * T);
  const double Mr = M * kDeg;
  const double C = std::sin(Mr) * (1.914602 - T * (0.004817 + 0.000014 * T)) +
                   std::sin(2 * Mr) * (0.019993 - 0.000101 * T) + std::sin(3 * Mr) * 0.000289;
  const double true_long = L0 + C;
  const double omega = (125.04 - 1934.136 * T) * kDeg;
  const double lambda = (true_long - 0.00569 - 0.00478 * std::sin(omega)) * kDeg;
  const double eps0 = 23.0 + (26.0 + (21.448 - T * (46.815 + T * (0.00059 - T * 0.001813))) / 60.0) / 60.0;
  const double eps = (eps0 + 0.00256 * std::cos(omega)) * kDeg;
  const double decl = std::asin(std::sin(eps) * std::sin(lambda));

  const double y = std::tan(eps / 2) * std::tan(eps / 2);
  const double L0r = L0 * kDeg;
  const double eot_rad = y * std::sin(2 * L0r) - 2 * e * std::sin(Mr) +
                         4 * e * y * std::sin(Mr) * std::cos(2 * L0r) -
                         0.5 * y * y * std::sin(4 * L0r) - 1.25 * e * e * std::sin(2 * Mr);
  const double eot_min = 4.0 * eot_rad / kDeg;

  // Minutes of UT since the (UT) midnight of jd's day, then true solar time.
  const double ut_minutes = std::fmod(ut_hours * 60.0 + 1440.0 * 4, 1440.0);
  const double tst = std::fmod(ut_minutes + eot_min + 4.0 * longitude_deg + 1440.0 * 4, 1440.0);
  const double hour_angle = (tst / 4.0 - 180.0) * kDeg;

  const double lat = latitude_deg * kDeg;
  double cos_zenith = std::sin(lat) * std::sin(decl) + std::cos(lat) * std::cos(decl) * std::cos(hour_angle);
  cos_zenith = std::clamp(cos_zenith, -1.0, 1.0);
  const double zenith = std::acos(cos_zenith);
  const double az = std::atan2(std::sin(hour_angle),
                               std::cos(hour_angle) * std::sin(lat) - std::tan(decl) * std::cos(lat));

  SolarPosition out;
  out.elevation_deg = 90.0 - zenith / kDeg;
  if (refraction) out.elevation_deg += refraction_deg(out.elevation_deg);
  out.azimuth_deg = wrap360(az / kDeg + 180.0);
  out.declination_deg = decl / kDeg;
  out.equation_of_time_min = eot_min;
  return out;
}

double luminance(const Rgb& rgb) { return 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]; }

double SkyLight::horizontal_lux() const {
  return luminance(sun_normal_lux) * std::max(sun_direction_world.z(), 0.0) +
         luminance(sky_horizontal_lux);
}

Rgb SkyLight::sky_radiance(const Eigen::Vector3d& d) const {
  const Eigen::Vector3d dir = d.normalized();
  if (dir.z() <= 0.0 || sun_elevation_deg <= 0.0) return Rgb::Zero();
  const PreethamSky sky(turbidity, (90.0 - sun_elevation_deg) * kDeg);
  const double gamma = std::acos(std::clamp(dir.dot(sun_direction_world), -1.0, 1.0));
  const Rgb clear = sky.radiance(dir.z(), gamma);
  const double grey = luminance(clear);
  return clear * (1.0 - cloud_cover) + Rgb::Constant(grey) * cloud_cover;
}

SkyLight make_sky_light(const SolarPosition& sun, double turbidity, double cloud_cover) {
  SkyLight light;
  light.turbidity = turbidity;
  light.cloud_cover = cloud_cover;
  light.sun_elevation_deg = sun.elevation_deg;
  light.sun_azimuth_deg = sun.azimuth_deg;
  light.sun_direction_world = sun.direction_world();
  if (sun.elevation_deg <= 0.0) return light;  // night is out of scope: no light

  const double zenith_deg = 90.0 - sun.elevation_deg;
  // Kasten and Young's relative air mass.
  const double air_mass =
      1.0 / (std::cos(zenith_deg * kDeg) + 0.50572 * std::pow(96.07995 - zenith_deg, -1.6364));
  // Extraterrestrial solar illuminance (~128 klux), filtered at R, G, B wavelengths.
  constexpr double kSolarIlluminanceLux = 128000.0;
  const Rgb transmittance(beam_transmittance(0.610, turbidity, air_mass),
                          beam_transmittance(0.550, turbidity, air_mass),
                          beam_transmittance(0.465, turbidity, air_mass));
  Rgb sun_clear = kSolarIlluminanceLux * transmittance;

  // Integrate the sky's radiance over the hemisphere, cosine-weighted.
  const PreethamSky sky(turbidity, zenith_deg * kDeg);
  const Eigen::Vector3d s = light.sun_direction_world;
  Rgb sky_clear = Rgb::Zero();
  constexpr int kTheta = 24, kPhi = 48;
  for (int i = 0; i < kTheta; ++i) {
    const double theta = (i + 0.5) / kTheta * 0.5 * M_PI;
    const double d_theta = 0.5 * M_PI / kTheta;
    for (int j = 0; j < kPhi; ++j) {
      const double phi = (j + 0.5) / kPhi * 2.0 * M_PI;
      const Eigen::Vector3d dir(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                std::cos(theta));
      const double gamma = std::acos(std::clamp(dir.dot(s), -1.0, 1.0));
      const double solid_angle = std::sin(theta) * d_theta * (2.0 * M_PI / kPhi);
      sky_clear += sky.radiance(std::cos(theta), gamma) * std::cos(theta) * solid_angle;
    }
  }

  // Clouds (Kasten and Czeplak 1980): global irradiance falls as 1 - 0.75 c^3.4
  // and the diffuse share grows toward 1; the overcast sky turns neutral.
  const double c = cloud_cover;
  const double sun_h = std::max(s.z(), 0.0);
  const double global_clear = luminance(sun_clear) * sun_h + luminance(sky_clear);
  const double global = global_clear * (1.0 - 0.75 * std::pow(c, 3.4));
  const double diffuse_share_clear = luminance(sky_clear) / std::max(global_clear, 1e-9);
  const double diffuse_share = diffuse_share_clear + (1.0 - diffuse_share_clear) * c * c;
  const double direct_h = global * (1.0 - diffuse_share);
  const double diffuse = global * diffuse_share;
  light.sun_normal_lux =
      sun_h > 1e-6 ? Rgb(sun_clear / luminance(sun_clear) * (direct_h / sun_h)) : Rgb(Rgb::Zero());
  const Rgb sky_colour = sky_clear / std::max(luminance(sky_clear), 1e-9);
  light.sky_horizontal_lux = (sky_colour * (1.0 - c) + Rgb::Constant(c)) * diffuse;
  // The sun's disc is 0.53 deg; thin cloud spreads it into a wider aureole.
  light.sun_angular_radius_deg = 0.265 + 4.0 * c;
  return light;
}

}  // namespace ldy::render
