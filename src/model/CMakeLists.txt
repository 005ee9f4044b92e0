add_library(cardan_model
  model.cpp
  kinematics.cpp
  dynamics.cpp
  tangent.cpp
  closed_form.cpp
  energy.cpp
  numerical_error.cpp
)
target_include_directories(cardan_model PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cardan_model PUBLIC Eigen3::Eigen cardan_scene PRIVATE cardan_options)
