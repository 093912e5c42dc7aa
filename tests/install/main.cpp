// Uses the installed headers through the umbrella header and checks one projection.
#include <cmath>
#include <cstdio>

#include <vpc/vpc.hpp>

int main() {
  vpc::Vec2 s;
  const auto status = vpc::project(vpc::Vec3(0.2, -0.1, 2.0), &s);
  if (status != vpc::ProjectionStatus::Ok || std::abs(s.x() - 0.1) > 1e-15 ||
      std::abs(s.y() + 0.05) > 1e-15) {
    std::puts("vpc consumer: wrong projection");
    return 1;
  }
  std::printf("vpc consumer: projected to (%g, %g)\n", s.x(), s.y());
  return 0;
}
