# SPDX-License-Identifier: MIT
# The physical world at the pins: the Bullet hinge rig, or the paper's linear model.
add_library(hil_plant STATIC src/hinge_rig.cpp src/linear_model_plant.cpp src/rig_params.cpp)
target_include_directories(hil_plant PUBLIC include)
target_link_libraries(hil_plant PUBLIC hil_signals PkgConfig::BULLET Eigen3::Eigen)
