# SPDX-License-Identifier: MIT
# The physical world at the pins: the Bullet hinge rig.
add_library(hil_plant STATIC src/hinge_rig.cpp src/rig_params.cpp)
target_include_directories(hil_plant PUBLIC include)
target_link_libraries(hil_plant PUBLIC hil_peripherals PkgConfig::BULLET Eigen3::Eigen)
