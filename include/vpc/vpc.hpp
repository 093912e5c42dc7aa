/// @file
/// @brief Umbrella header: includes every public header of vpc.
#pragma once

#include <vpc/camera/interaction_matrix.hpp>
#include <vpc/camera/pinhole_camera.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
