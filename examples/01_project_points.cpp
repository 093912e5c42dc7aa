// Example 01: project a target of four points into a camera (paper eq. 1).
//
// Task: a square target of side 0.1 m stands 1 m in front of the camera, slightly off the optical
// axis. Compute its normalised image points s = (x/z, y/z), the same points in pixels for a
// 640x480 camera, and recover the 3D points from the image and the depth (back-projection).
// Notation: cam_p is a point in the camera frame (z forward, x right, y down).
#include <cstdio>

#include <vpc/camera/pinhole_camera.hpp>

int main() {
  const vpc::Vec3 centre(0.05, -0.02, 1.0);
  const double half = 0.05;
  const vpc::Vec3 corners[4] = {
      centre + vpc::Vec3(-half, -half, 0), centre + vpc::Vec3(half, -half, 0),
      centre + vpc::Vec3(half, half, 0), centre + vpc::Vec3(-half, half, 0)};
  const auto K = vpc::PixelIntrinsics<double>::make(525.0, 525.0, 319.5, 239.5);
  for (const vpc::Vec3& cam_p : corners) {
    vpc::Vec2 s, px;
    if (vpc::project(cam_p, &s) != vpc::ProjectionStatus::Ok) return 1;
    px = K.to_pixels(s);
    const vpc::Vec3 back = vpc::back_project(s, cam_p.z());
    std::printf(
        "cam_p (%+.3f %+.3f %.3f) -> s (%+.4f %+.4f) -> px (%6.1f %6.1f) -> back (%+.3f %+.3f "
        "%.3f)\n",
        cam_p.x(), cam_p.y(), cam_p.z(), s.x(), s.y(), px.x(), px.y(), back.x(), back.y(),
        back.z());
  }
  // A point behind the camera has no image: a status, not an inf.
  vpc::Vec2 s;
  const auto status = vpc::project(vpc::Vec3(0.0, 0.0, -0.5), &s);
  std::printf("point behind the camera: %s\n", vpc::to_string(status));
  return status == vpc::ProjectionStatus::BehindCamera ? 0 : 1;
}
