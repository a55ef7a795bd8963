add_executable(spart-nps-arm-kinematics nps_arm_kinematics.cpp)
target_link_libraries(spart-nps-arm-kinematics PRIVATE spart::spart spart_warnings)
