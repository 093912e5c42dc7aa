// Example 02: the interaction matrix of a point (paper eq. 7) predicts how its image moves.
//
// Task: a camera moves with the twist T = (v, w) (camera frame). The image point s of a static
// scene point moves with s_dot = L(s, z) T. Compare that prediction with the image motion obtained
// by moving the camera for 1 ms and projecting again.
#include <cstdio>

#include <vpc/camera/interaction_matrix.hpp>
#include <vpc/camera/pinhole_camera.hpp>

int main() {
  const vpc::Vec3 cam_p(0.2, -0.1, 0.8);
  vpc::Vec6 T;
  T << 0.05, 0.0, 0.1, 0.0, 0.2, -0.1;  // v (m/s), w (rad/s)
  const vpc::Vec2 s = vpc::project_or_throw(cam_p);
  const vpc::Mat26 L = vpc::interaction_matrix(s, cam_p.z());
  const vpc::Vec2 s_dot = L * T;

  const double h = 1e-3;
  const vpc::Vec3 w = T.tail<3>();
  const vpc::Mat3 R = Eigen::AngleAxisd(w.norm() * h, w.normalized()).toRotationMatrix();
  const vpc::Vec3 moved = R.transpose() * (cam_p - h * T.head<3>());
  const vpc::Vec2 s_dot_measured = (vpc::project_or_throw(moved) - s) / h;

  std::printf("s = (%+.4f %+.4f), z = %.2f m\n", s.x(), s.y(), cam_p.z());
  std::printf("predicted s_dot L*T      = (%+.5f %+.5f)\n", s_dot.x(), s_dot.y());
  std::printf("measured over 1 ms       = (%+.5f %+.5f)\n", s_dot_measured.x(), s_dot_measured.y());
  return (s_dot - s_dot_measured).norm() < 1e-3 ? 0 : 1;
}
