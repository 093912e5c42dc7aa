// The errors, the arm models (URDF), forward kinematics, projection, pixel intrinsics, obstacles
// and the tasks of the Python module.
#include "bindings.hpp"

namespace vpc::python {

Pose to_pose(const Eigen::Matrix4d& T, const char* what) {
  VPC_CHECK(T.allFinite(), what,
            "a pose with a value that is not finite; expected a 4x4 matrix "
            "of finite values");
  VPC_CHECK(T.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 0.0), what,
            "a pose whose last row is not (0, 0, 0, 1); expected a 4x4 homogeneous transform");
  Pose p = Pose::Identity();
  p.matrix() = T;
  return p;
}

std::vector<Vec3> to_points(const Eigen::Ref<const Eigen::MatrixXd>& points, const char* what) {
  VPC_CHECK(points.cols() == 3, what,
            "points of shape (" + std::to_string(points.rows()) + ", " +
                std::to_string(points.cols()) + "); expected shape (N, 3), metres");
  std::vector<Vec3> out(static_cast<std::size_t>(points.rows()));
  for (Index i = 0; i < points.rows(); ++i) out[static_cast<std::size_t>(i)] = points.row(i);
  return out;
}

Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> to_array(
    const std::vector<Vec3>& points) {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> a(static_cast<Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) a.row(static_cast<Index>(i)) = points[i];
  return a;
}

void bind_errors(py::module_& m) {
  // Translators run newest first: the base class is registered first.
  py::register_exception<vpc::Error>(m, "Error", PyExc_ValueError);
  py::register_exception<vpc::InvalidArgument>(m, "InvalidArgument", m.attr("Error"));
  py::register_exception<vpc::ModelError>(m, "ModelError", m.attr("Error"));
  py::register_exception<vpc::GeometryError>(m, "GeometryError", m.attr("Error"));
}

namespace {

using Model = ArmModel<double>;
using Data = ArmData<double>;
using Points2 = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

void bind_arm(py::module_& m) {
  py::enum_<CameraAxes>(m, "CameraAxes", "The convention of the camera frame's axes.")
      .value("Auto", CameraAxes::Auto, "the tip must be named as an optical frame")
      .value("Optical", CameraAxes::Optical, "z along the optical axis, x right, y down")
      .value("XForward", CameraAxes::XForward, "x forward, z up (a ROS camera link)");
  py::enum_<JointType>(m, "JointType")
      .value("Revolute", JointType::Revolute)
      .value("Continuous", JointType::Continuous)
      .value("Prismatic", JointType::Prismatic);

  py::class_<Model>(m, "ArmModel",
                    "One arm: the URDF chain from its base link to its camera frame, with its "
                    "joint limits and collision shapes.")
      .def_static(
          "from_urdf_file",
          [](const std::string& path, const std::string& base_link, const std::string& tip_link,
             const PackageMap& packages, bool collision, CameraAxes camera_axes) {
            UrdfOptions o;
            o.packages = packages;
            o.collision = collision;
            o.camera_axes = camera_axes;
            return Model::from_urdf_file(path, base_link, tip_link, o);
          },
          py::arg("path"), py::arg("base_link"), py::arg("tip_link"),
          py::arg("packages") = PackageMap{}, py::arg("collision") = true,
          py::arg("camera_axes") = CameraAxes::Auto,
          "Reads the chain base_link -> tip_link of a URDF file. `packages` maps ROS package "
          "names to folders (package://NAME/... mesh names). Raises vpc.ModelError naming the "
          "file, the link or the joint.")
      .def_static(
          "from_urdf_string",
          [](const std::string& xml, const std::string& base_link, const std::string& tip_link,
             const std::string& base_dir, bool collision, CameraAxes camera_axes) {
            UrdfOptions o;
            o.base_dir = base_dir;
            o.collision = collision;
            o.camera_axes = camera_axes;
            return Model::from_urdf_string(xml, base_link, tip_link, o);
          },
          py::arg("xml"), py::arg("base_link"), py::arg("tip_link"), py::arg("base_dir") = "",
          py::arg("collision") = true, py::arg("camera_axes") = CameraAxes::Auto)
      .def_property_readonly("dof", &Model::dof)
      .def_property_readonly("base_link", &Model::base_link)
      .def_property_readonly("tip_link", &Model::tip_link)
      .def_property_readonly("joint_names",
                             [](const Model& a) {
                               std::vector<std::string> names;
                               for (Index i = 0; i < a.dof(); ++i) names.push_back(a.joint_name(i));
                               return names;
                             })
      .def_property_readonly("lower_limits", &Model::lower_limits, "rad or m")
      .def_property_readonly("upper_limits", &Model::upper_limits, "rad or m")
      .def_property_readonly("velocity_limits", &Model::velocity_limits, "the URDF's, rad/s")
      .def_property_readonly("world_T_base",
                             [](const Model& a) { return to_matrix(a.world_T_base()); })
      .def(
          "placed",
          [](const Model& a, const Eigen::Matrix4d& T) {
            return a.placed(to_pose(T, "ArmModel.placed"));
          },
          py::arg("world_T_base"), "The same arm with its base link at this 4x4 pose.")
      .def("__repr__", [](const Model& a) {
        return "ArmModel(" + a.base_link() + " -> " + a.tip_link() + ", " +
               std::to_string(a.dof()) + " joints)";
      });

  py::class_<Data>(m, "ArmData", "Forward kinematics of an arm at one joint vector.")
      .def_property_readonly(
          "base_T_tip", [](const Data& d) { return to_matrix(d.base_T_tip); },
          "the camera frame in the common base frame, 4x4")
      .def_property_readonly(
          "origins", [](const Data& d) { return Eigen::MatrixXd(d.origins); },
          "the joint origins in the base frame, 3 x dof")
      .def_property_readonly("base_T_joint", [](const Data& d) {
        std::vector<Eigen::Matrix4d> T;
        for (const Pose& p : d.base_T_joint) T.push_back(p.matrix());
        return T;
      });

  m.def(
      "forward_kinematics",
      [](const Model& a, const Eigen::Ref<const VecX>& q) {
        Data d(a);
        forward_kinematics(a, q, d);
        return d;
      },
      py::arg("model"), py::arg("q"), "The arm's frames at joints q (paper eq. 3).");
  m.def(
      "camera_jacobian",
      [](const Model& a, const Data& d) {
        Matrix6X<double> J;
        camera_jacobian(a, d, J);
        return J;
      },
      py::arg("model"), py::arg("data"),
      "The 6 x dof Jacobian of the camera twist (v, w) in the camera frame.");

  py::class_<DisabledPair>(m, "DisabledPair",
                           "Two links of one arm never checked for self-collision.")
      .def(py::init([](std::string a, std::string b, std::string why) {
             return DisabledPair{std::move(a), std::move(b), std::move(why)};
           }),
           py::arg("link1"), py::arg("link2"), py::arg("reason") = "User")
      .def_readwrite("link1", &DisabledPair::link1)
      .def_readwrite("link2", &DisabledPair::link2)
      .def_readwrite("reason", &DisabledPair::reason);
  m.def("read_srdf_disabled_pairs", &read_srdf_disabled_pairs, py::arg("path"),
        py::arg("known_links"), "The <disable_collisions> pairs of an SRDF file.");

  py::class_<ArmTask>(m, "ArmTask", "One controlled arm and the target it must reach in its image.")
      .def(py::init([](const Model& model, const VecX& s_star, const VecX& z_star,
                       std::optional<std::vector<DisabledPair>> self_disabled) {
             return ArmTask(model, s_star, z_star, std::move(self_disabled));
           }),
           py::arg("model"), py::arg("s_star"), py::arg("z_star"),
           py::arg("self_disabled") = py::none(),
           "s_star: 2N normalised features; z_star: N depths, metres.")
      .def_readwrite("model", &ArmTask::model)
      .def_readwrite("s_star", &ArmTask::s_star)
      .def_readwrite("z_star", &ArmTask::z_star)
      .def_readwrite("self_disabled", &ArmTask::self_disabled);
}

void bind_camera(py::module_& m) {
  py::enum_<ProjectionStatus>(m, "ProjectionStatus")
      .value("Ok", ProjectionStatus::Ok)
      .value("NonFiniteInput", ProjectionStatus::NonFiniteInput)
      .value("BehindCamera", ProjectionStatus::BehindCamera)
      .value("TooClose", ProjectionStatus::TooClose);
  m.def(
      "project",
      [](const Vec3& p) {
        Vec2 s = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
        const ProjectionStatus st = project(p, &s);
        return py::make_tuple(st, s);
      },
      py::arg("cam_p"),
      "Projects a camera-frame point to normalised coordinates (paper eq. 1): (status, s); s is "
      "NaN unless the status is Ok.");

  using Pixels = PixelIntrinsics<double>;
  py::class_<Pixels>(m, "PixelIntrinsics", "A pinhole camera's intrinsics, pixels.")
      .def(py::init(&Pixels::make), py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"),
           "Raises ValueError naming a focal length that is not > 0 or a value not finite.")
      .def_readonly("fx", &Pixels::fx)
      .def_readonly("fy", &Pixels::fy)
      .def_readonly("cx", &Pixels::cx)
      .def_readonly("cy", &Pixels::cy)
      .def(
          "to_pixels", [](const Pixels& k, const Vec2& s) { return k.to_pixels(s); }, py::arg("s"),
          "One normalised point to pixels.")
      .def(
          "to_normalized", [](const Pixels& k, const Vec2& px) { return k.to_normalized(px); },
          py::arg("px"), "One pixel point to normalised coordinates.")
      .def(
          "features",
          [](const Pixels& k, const Eigen::Ref<const Points2>& px) {
            VecX s(2 * px.rows());
            for (Index i = 0; i < px.rows(); ++i) s.segment<2>(2 * i) = k.to_normalized(px.row(i));
            return s;
          },
          py::arg("pixels"),
          "An (N, 2) array of pixel points as the 2N normalised features the controller takes.")
      .def(
          "project_to_pixels",
          [](const Pixels& k, const Vec3& p) {
            Vec2 px = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
            const ProjectionStatus st = k.project_to_pixels(p, &px);
            return py::make_tuple(st, px);
          },
          py::arg("cam_p"), "(status, pixels) of a camera-frame point.")
      .def("__repr__", [](const Pixels& k) {
        return "PixelIntrinsics(fx=" + detail::to_text(k.fx) + ", fy=" + detail::to_text(k.fy) +
               ", cx=" + detail::to_text(k.cx) + ", cy=" + detail::to_text(k.cy) + ")";
      });
}

void bind_obstacles(py::module_& m) {
  py::enum_<ObstacleShape>(m, "ObstacleShape")
      .value("Sphere", ObstacleShape::Sphere)
      .value("Box", ObstacleShape::Box)
      .value("Cylinder", ObstacleShape::Cylinder)
      .value("Capsule", ObstacleShape::Capsule);
  py::class_<Obstacle>(m, "Obstacle", "A static or moving obstacle, in the common base frame.")
      .def_static("sphere", &Obstacle::sphere, py::arg("center"), py::arg("radius"),
                  py::arg("name") = "sphere", "radius 0: the paper's point obstacle.")
      .def_static(
          "box",
          [](const Eigen::Matrix4d& T, const Vec3& half, std::string name) {
            return Obstacle::box(to_pose(T, "Obstacle.box"), half, std::move(name));
          },
          py::arg("pose"), py::arg("half_extents"), py::arg("name") = "box")
      .def_static(
          "cylinder",
          [](const Eigen::Matrix4d& T, double r, double l, std::string name) {
            return Obstacle::cylinder(to_pose(T, "Obstacle.cylinder"), r, l, std::move(name));
          },
          py::arg("pose"), py::arg("radius"), py::arg("length"), py::arg("name") = "cylinder",
          "Along the local z axis.")
      .def_static(
          "capsule",
          [](const Eigen::Matrix4d& T, double r, double l, std::string name) {
            return Obstacle::capsule(to_pose(T, "Obstacle.capsule"), r, l, std::move(name));
          },
          py::arg("pose"), py::arg("radius"), py::arg("length"), py::arg("name") = "capsule",
          "Its axis segment along the local z axis (a branch).")
      .def(
          "with_motion",
          [](const Obstacle& o, py::function f) {
            return o.with_motion([f = PythonCallable(std::move(f))](double t) {
              return to_pose(f.call<Eigen::Matrix4d>(t), "Obstacle motion");
            });
          },
          py::arg("pose_of_t"),
          "The same obstacle moving: pose_of_t(t) gives its 4x4 pose at time t, seconds.")
      .def(
          "pose_at", [](const Obstacle& o, double t) { return to_matrix(o.pose_at(t)); },
          py::arg("t"))
      .def_readonly("name", &Obstacle::name)
      .def_readonly("shape", &Obstacle::shape)
      .def_readonly("radius", &Obstacle::radius)
      .def_readonly("half_extents", &Obstacle::half_extents)
      .def_readonly("length", &Obstacle::length)
      .def("__repr__", [](const Obstacle& o) {
        return "Obstacle(" + std::string(to_string(o.shape)) + " '" + o.name + "')";
      });
}

/// A DistanceSet with its own copies of the models it points to.
struct OwnedDistanceSet {
  std::vector<Model> models;
  std::unique_ptr<DistanceSet> set;
};

void bind_distances(py::module_& m) {
  py::class_<OwnedDistanceSet>(m, "DistanceSet",
                               "The distances of eq. (16) between the arms' links (the paper's "
                               "segments, Fig. 1) and to the obstacles: a safety monitor.")
      .def(py::init(
               [](std::vector<Model> models, std::vector<Obstacle> obstacles, double link_radius) {
                 OwnedDistanceSet o{std::move(models), nullptr};
                 std::vector<const Model*> pointers;
                 for (const Model& a : o.models) pointers.push_back(&a);
                 DistanceSetOptions options;
                 options.link_radius = link_radius;
                 o.set = std::make_unique<DistanceSet>(pointers, std::move(obstacles), options);
                 return o;
               }),
           py::arg("models"), py::arg("obstacles") = std::vector<Obstacle>{},
           py::arg("link_radius") = 0.0)
      .def_property_readonly("size", [](const OwnedDistanceSet& o) { return o.set->size(); })
      .def_property_readonly("labels",
                             [](const OwnedDistanceSet& o) {
                               std::vector<std::string> l;
                               for (Index i = 0; i < o.set->size(); ++i)
                                 l.push_back(o.set->label(i));
                               return l;
                             })
      .def(
          "distances",
          [](const OwnedDistanceSet& o, const std::vector<VecX>& q, double t) {
            VPC_CHECK(q.size() == o.models.size(), "DistanceSet.distances",
                      std::to_string(q.size()) + " joint vectors; expected one per arm (" +
                          std::to_string(o.models.size()) + ")");
            std::vector<Data> data;
            std::vector<const Data*> pointers;
            Index dof = 0;
            for (std::size_t a = 0; a < q.size(); ++a) {
              data.emplace_back(o.models[a]);
              dof += o.models[a].dof();
            }
            for (std::size_t a = 0; a < q.size(); ++a) {
              forward_kinematics(o.models[a], q[a], data[a]);
              pointers.push_back(&data[a]);
            }
            VecX d(o.set->size());
            MatX J(o.set->size(), dof);
            o.set->compute(pointers, t, d, J);
            return d;
          },
          py::arg("q"), py::arg("t") = 0.0,
          "Every distance at the arms' joints q (one array per arm), metres, in labels' order.");
}

void bind_pr2(py::module_& m) {
  m.def("paper_to_urdf", &paper_to_urdf, py::arg("q_paper"),
        "PR2 joints from the paper's convention to the URDF's (7 or 14 values).");
  m.def("urdf_to_paper", &urdf_to_paper, py::arg("q_urdf"));
  m.def("pr2_paper_q_init", &pr2_paper_q_init, "q_init of sections 5.1-5.4 (paper convention).");
  m.def("pr2_paper_q_star_5_2", &pr2_paper_q_star_5_2);
  m.def("pr2_paper_q_star_5_3", &pr2_paper_q_star_5_3);
  m.def("pr2_paper_q_star_5_4", &pr2_paper_q_star_5_4);
  m.def("pr2_paper_q_init_5_5", &pr2_paper_q_init_5_5);
  m.def("pr2_paper_q_star_5_5", &pr2_paper_q_star_5_5);
}

}  // namespace

void bind_models(py::module_& m) {
  bind_arm(m);
  bind_camera(m);
  bind_obstacles(m);
  bind_distances(m);
  bind_pr2(m);
}

}  // namespace vpc::python
