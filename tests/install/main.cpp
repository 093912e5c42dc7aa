// Uses the installed headers through the umbrella header and checks one projection.
//
// vpc/vpc.hpp comes first, before any other header: compiled as C++20 with the project's
// warnings (tests/CMakeLists.txt), this file is also the check that the umbrella header compiles
// alone as C++20.
#include <vpc/vpc.hpp>
// Then the simulation layer's umbrella header, header-only too.
#include <vpc/simulation.hpp>
// Then the standard headers this file uses.
#include <cmath>
#include <cstdio>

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
