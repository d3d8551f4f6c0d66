# esm_sim_arm: the simulated eye-in-hand arm (UR5e by default): kinematics through Orocos KDL
# (Debian liborocos-kdl-dev), the robot file, and the limited resolved-rate motion. No LCM: tested
# in-process.
find_package(orocos_kdl REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core)
add_library(esm_sim_arm
  src/arm_kinematics.cpp
  src/arm_motion.cpp
  src/robot_model.cpp)
target_include_directories(esm_sim_arm PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(esm_sim_arm SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(esm_sim_arm PUBLIC esm_math esm_driver PRIVATE esm_common esm_scene ${orocos_kdl_LIBRARIES} opencv_core esm_warnings)

# The robot files, where data_files.hpp looks for them beside the binaries.
file(GLOB robot_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/../robots/*.yaml)
foreach(file IN LISTS robot_files)
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${ESM_BUILD_DATA_DIR}/robots/${name} COPYONLY)
endforeach()
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/../robots DESTINATION ${CMAKE_INSTALL_DATADIR}/esmservo FILES_MATCHING PATTERN "*.yaml")
