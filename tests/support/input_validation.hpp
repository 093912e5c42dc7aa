/// @file
/// @brief The checks and models of the input-validation tests (tests/core): EXPECT_INVALID and its
/// kin pass when a statement throws exactly the documented vpc exception, whose message contains
/// every given text; the failure message shows what was thrown instead.
#pragma once

#include <exception>
#include <initializer_list>
#include <limits>
#include <string>
#include <typeinfo>

#include <gtest/gtest.h>

#include <vpc/vpc.hpp>

#include "support/pr2_setup.hpp"

namespace vpc::test {

inline constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Passes when `f` throws exactly `Exception` (not another vpc::Error) whose message contains
/// every needle; the failure message shows what was thrown instead.
template <typename Exception, typename F>
::testing::AssertionResult throws_with(F&& f, std::initializer_list<std::string> needles) {
  try {
    f();
  } catch (const Exception& e) {
    const std::string what = e.what();
    if (typeid(e) != typeid(Exception)) {
      return ::testing::AssertionFailure() << "thrown type " << typeid(e).name() << ": " << what;
    }
    for (const std::string& needle : needles) {
      if (what.find(needle) == std::string::npos) {
        return ::testing::AssertionFailure()
               << "message lacks \"" << needle << "\"; message: " << what;
      }
    }
    return ::testing::AssertionSuccess();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure()
           << "wrong exception type " << typeid(e).name() << ": " << e.what();
  }
  return ::testing::AssertionFailure() << "no exception thrown";
}

/// The right PR2 arm, built once.
inline const ArmModel<double>& right_arm() {
  static const ArmModel<double> model = pr2_arm("r");
  return model;
}

/// The planar 2-joint arm of models/planar_2dof.urdf, built once.
inline const ArmModel<double>& planar_arm() {
  static const ArmModel<double> model = ArmModel<double>::from_urdf_file(
      models_dir() + "/planar_2dof.urdf", "base", "camera_optical_frame");
  return model;
}

}  // namespace vpc::test

#define EXPECT_INVALID(stmt, ...) \
  EXPECT_TRUE(::vpc::test::throws_with<::vpc::InvalidArgument>([&] { stmt; }, {__VA_ARGS__}))
#define EXPECT_MODEL_ERROR(stmt, ...) \
  EXPECT_TRUE(::vpc::test::throws_with<::vpc::ModelError>([&] { stmt; }, {__VA_ARGS__}))
#define EXPECT_GEOMETRY_ERROR(stmt, ...) \
  EXPECT_TRUE(::vpc::test::throws_with<::vpc::GeometryError>([&] { stmt; }, {__VA_ARGS__}))
