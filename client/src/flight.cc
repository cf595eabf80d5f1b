// FlightPath: the built-in orbit and the text format of flight.h.
#include "planet/client/flight.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace planet::client {
namespace {

using Vec3 = std::array<double, 3>;

Vec3 Normalized(const Vec3& v) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {v[0] / n, v[1] / n, v[2] / n};
}

}  // namespace

FlightPath FlightPath::DefaultOrbit(double seconds) {
  const Vec3 e1 = Normalized({1, 0.3, 0.2});
  // e2 ⟂ e1: the cross product of e1 with a vector off its line, normalised.
  const Vec3 up = {0, 0, 1};
  const Vec3 e2 = Normalized({e1[1] * up[2] - e1[2] * up[1], e1[2] * up[0] - e1[0] * up[2],
                              e1[0] * up[1] - e1[1] * up[0]});
  constexpr double kPi = 3.14159265358979323846;
  std::vector<CameraKey> keys;
  const int steps = 600;
  for (int i = 0; i <= steps; ++i) {
    const double u = static_cast<double>(i) / steps;
    const double radius = 1 + 2 * std::pow(0.0005, u);  // 3 → 1.001
    // Ground speed in proportion to the altitude (as a landing aircraft): φ' = k (r - 1), so
    // φ(u) = 2k (1 - q^u) / -ln q for altitude 2 q^u; k puts the whole flight at a quarter orbit.
    const double q = 0.0005, k = (kPi / 2) * -std::log(q) / (2 * (1 - q));
    const double angle = 2 * k * (1 - std::pow(q, u)) / -std::log(q);
    const Vec3 down = {-(std::cos(angle) * e1[0] + std::sin(angle) * e2[0]),
                       -(std::cos(angle) * e1[1] + std::sin(angle) * e2[1]),
                       -(std::cos(angle) * e1[2] + std::sin(angle) * e2[2])};
    const Vec3 ahead = {-std::sin(angle) * e1[0] + std::cos(angle) * e2[0],
                        -std::sin(angle) * e1[1] + std::cos(angle) * e2[1],
                        -std::sin(angle) * e1[2] + std::cos(angle) * e2[2]};
    const double tilt = 70.0 * kPi / 180.0 * (1 - (radius - 1) / 2);
    CameraKey key;
    key.t = seconds * u;
    for (int c = 0; c < 3; ++c) {
      key.position[c] = -down[c] * radius;
      key.forward[c] = down[c] * std::cos(tilt) + ahead[c] * std::sin(tilt);
    }
    keys.push_back(key);
  }
  return FlightPath(std::move(keys));
}

generator::StatusOr<FlightPath> FlightPath::Parse(std::string_view text) {
  std::vector<CameraKey> keys;
  std::istringstream lines{std::string(text)};
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream fields(line);
    std::vector<double> values;
    for (double v; fields >> v;) values.push_back(v);
    const bool trailing = !fields.eof();
    const std::string where = "camera path line " + std::to_string(number);
    if (values.empty() && !trailing) continue;
    if (trailing || (values.size() != 4 && values.size() != 7)) {
      return generator::Status::InvalidArgument(where + ": want `t x y z [fx fy fz]`");
    }
    CameraKey key{values[0], {values[1], values[2], values[3]}, {0, 0, 0}};
    if (values.size() == 7) key.forward = {values[4], values[5], values[6]};
    for (double v : values) {
      if (!std::isfinite(v)) return generator::Status::InvalidArgument(where + ": not finite");
    }
    if (std::hypot(key.position[0], key.position[1], key.position[2]) <= 1) {
      return generator::Status::InvalidArgument(where + ": the camera must be outside radius 1");
    }
    if (!keys.empty() && key.t <= keys.back().t) {
      return generator::Status::InvalidArgument(where + ": times must increase");
    }
    keys.push_back(key);
  }
  if (keys.empty()) return generator::Status::InvalidArgument("camera path without keys");
  return FlightPath(std::move(keys));
}

generator::StatusOr<FlightPath> FlightPath::Load(const std::string& file) {
  std::ifstream in(file);
  if (!in) return generator::Status::NotFound("cannot read camera path " + file);
  std::stringstream text;
  text << in.rdbuf();
  return Parse(text.str());
}

proto::Camera FlightPath::At(double t, const proto::Camera& lens) const {
  size_t i = 0;
  while (i + 1 < keys_.size() && keys_[i + 1].t <= t) ++i;
  const CameraKey& a = keys_[i];
  const CameraKey& b = keys_[std::min(i + 1, keys_.size() - 1)];
  const double u = (b.t > a.t) ? std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0) : 0.0;
  proto::Camera camera = lens;
  for (int c = 0; c < 3; ++c) {
    camera.position[c] = a.position[c] + (b.position[c] - a.position[c]) * u;
    camera.forward[c] = a.forward[c] + (b.forward[c] - a.forward[c]) * u;
  }
  if (camera.forward == std::array<double, 3>{0, 0, 0}) {
    camera.forward = {-camera.position[0], -camera.position[1], -camera.position[2]};
  }
  return camera;
}

}  // namespace planet::client
