# The only library that includes Bullet. Its public header speaks Eigen.
add_library(cotransport_physics rigid_assembly.cpp)
target_include_directories(cotransport_physics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cotransport_physics PUBLIC Eigen3::Eigen PRIVATE Bullet::Bullet)
cotransport_layer(cotransport_physics)
