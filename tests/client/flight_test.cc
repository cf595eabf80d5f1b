#include "planet/client/flight.h"

#include <gtest/gtest.h>

#include <cmath>

#include "planet/generator/bounds.h"

namespace planet::client {
namespace {

double Radius(const proto::Camera& camera) {
  return std::hypot(camera.position[0], camera.position[1], camera.position[2]);
}

TEST(FlightPath, DefaultOrbitDescendsFromThreeRadiiToAlmostTheGround) {
  const FlightPath path = FlightPath::DefaultOrbit(30);
  EXPECT_DOUBLE_EQ(path.duration(), 30);
  EXPECT_NEAR(Radius(path.At(0)), 3, 1e-9);
  EXPECT_NEAR(Radius(path.At(30)), 1.001, 1e-9);
  EXPECT_NEAR(Radius(path.At(100)), 1.001, 1e-9);  // clamped
  double previous = 4;
  for (double t = 0; t <= 30; t += 0.5) {
    const proto::Camera camera = path.At(t);
    EXPECT_LT(Radius(camera), previous);
    previous = Radius(camera);
    // Never looking away from the planet.
    const double dot = camera.forward[0] * camera.position[0] +
                       camera.forward[1] * camera.position[1] +
                       camera.forward[2] * camera.position[2];
    EXPECT_LT(dot, 0);
  }
}

TEST(FlightPath, ParsesTimedPositionsAndInterpolates) {
  auto path = FlightPath::Parse(
      "# t x y z [fx fy fz]\n"
      "0 0 0 3\n"
      "\n"
      "10 0 0 2   0 1 0  # looking sideways\n");
  ASSERT_TRUE(path.ok()) << path.status().ToString();
  EXPECT_EQ(path->keys().size(), 2u);
  const proto::Camera start = path->At(0);
  EXPECT_EQ(start.forward, (std::array<double, 3>{0, 0, -3}));  // at the centre
  const proto::Camera middle = path->At(5);
  EXPECT_DOUBLE_EQ(middle.position[2], 2.5);
  EXPECT_DOUBLE_EQ(middle.forward[1], 0.5);
}

TEST(FlightPath, RejectsMalformedLines) {
  EXPECT_FALSE(FlightPath::Parse("").ok());
  EXPECT_FALSE(FlightPath::Parse("0 0 0\n").ok());
  EXPECT_FALSE(FlightPath::Parse("0 0 0 3 x\n").ok());
  EXPECT_FALSE(FlightPath::Parse("0 0 0 0.5\n").ok());         // inside the planet
  EXPECT_FALSE(FlightPath::Parse("1 0 0 3\n0 0 0 2\n").ok());  // time going back
  EXPECT_FALSE(FlightPath::Load("/nonexistent/flight.txt").ok());
  const auto bad = FlightPath::Parse("0 0 0 3\n1 2 3\n");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("line 2"), std::string::npos);
}

}  // namespace
}  // namespace planet::client
