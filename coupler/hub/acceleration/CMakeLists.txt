# sphdem_acceleration: what the implicit schemes call inside a window's fixed-point iterations —
# constant relaxation, Aitken, IQN-ILS (one file each, made by name in AccelerationRegistry) and
# the block-wise convergence measure. The hub owns them; included as "acceleration/...".
add_library(sphdem_acceleration STATIC
  Acceleration.cpp
  AccelerationRegistry.cpp
  Aitken_Kuttler2008.cpp
  BlockLayout.cpp
  BlockScaling.cpp
  ConstantRelaxation.cpp
  ConvergenceMeasure.cpp
  IqnIls_Degroote2009.cpp
  ParameterCheck.cpp)
target_include_directories(sphdem_acceleration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(sphdem_acceleration PUBLIC sphdem_common Eigen3::Eigen)
