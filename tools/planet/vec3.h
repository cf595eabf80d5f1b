// A minimal 3-vector for the renderer's geometry: positions, directions, normals.
#pragma once

#include <cmath>

#include "planet/generator/vertex.h"

namespace planet::tools {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double Dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 Cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double Length(Vec3 a) { return std::sqrt(Dot(a, a)); }
inline Vec3 Normalize(Vec3 a) {
  const double length = Length(a);
  return length > 0 ? (1.0 / length) * a : a;
}
// det(a, b, c): positive when c lies on the left of the great circle a -> b seen from outside.
inline double Det(Vec3 a, Vec3 b, Vec3 c) { return Dot(Cross(a, b), c); }

inline Vec3 Position(const generator::Vertex& v) { return {v.x, v.y, v.z}; }

// The unit direction at longitude `lon` and latitude `lat` (radians); +z is the north pole
// (tetrahedron vertex a), longitude 0 is +x and longitude 90° is +y.
inline Vec3 FromLonLat(double lon, double lat) {
  return {std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)};
}
// Local east and north at (lon, lat): the tangent frame for hill shading and the globe camera.
inline Vec3 EastAt(double lon) { return {-std::sin(lon), std::cos(lon), 0.0}; }
inline Vec3 NorthAt(double lon, double lat) {
  return {-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat)};
}

}  // namespace planet::tools
