# Unit tests mirror lib/ (lib/a/b.h -> tests/a/b_test.cpp) and build into one gtest binary;
# ctest lists every test case on its own.
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB_RECURSE PBVS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(pbvs_unit_tests ${PBVS_TEST_SOURCES})
target_include_directories(pbvs_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pbvs_unit_tests PRIVATE pbvs GTest::gtest GTest::gtest_main)
if(TARGET pbvs_sim)
  target_link_libraries(pbvs_unit_tests PRIVATE pbvs_sim)
endif()
# Tests render AprilTag bitmaps with the C library directly.
find_library(APRILTAG_LIBRARY apriltag REQUIRED)
target_link_libraries(pbvs_unit_tests PRIVATE ${APRILTAG_LIBRARY})
target_compile_definitions(pbvs_unit_tests PRIVATE
  PBVS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PBVS_BINARY_DIR="${PROJECT_BINARY_DIR}")
gtest_discover_tests(pbvs_unit_tests DISCOVERY_TIMEOUT 60)

# The experiment runner end to end: the real binary on the shipped scenarios (few trials),
# its Markdown, JSON and CSV, and its errors for bad input.
if(TARGET pbvs_experiment)
  add_test(NAME experiment_runner
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/experiment_runner_test.sh
                   $<TARGET_FILE_DIR:pbvs_experiment> ${PROJECT_SOURCE_DIR})
  set_tests_properties(experiment_runner PROPERTIES TIMEOUT 120)
endif()

# tools/pbvs_plot.py on its own: without matplotlib (python3 -S hides dist-packages) it exits
# 3 with its one line; a CSV column that is not there exits 2 naming it.
find_program(PBVS_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(PBVS_PYTHON3 python3)
add_test(NAME plot_script_no_matplotlib
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/metrics/plot_script_test.sh no_matplotlib
                 ${PBVS_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/pbvs_plot.py)
add_test(NAME plot_script_csv_missing_column
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/metrics/plot_script_test.sh csv_missing_column
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/pbvs_plot)

# The Java types jar (for lcm-spy) decodes every project type from a recorded log.
add_executable(pbvs_write_sample_log lcm_types/write_sample_log.cpp)
target_link_libraries(pbvs_write_sample_log PRIVATE pbvs)
if(TARGET pbvs_lcm_java)
  add_test(NAME lcm_types_java_decode
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lcm_types/decode_log_test.sh
                   $<TARGET_FILE:pbvs_write_sample_log>
                   ${PROJECT_BINARY_DIR}/share/java/pbvs_lcm_types.jar
                   ${PROJECT_SOURCE_DIR}/lcm_types)
endif()
add_test(NAME robot_sim_process COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sim/robot_sim_process_test.sh $<TARGET_FILE_DIR:pbvs_robot_sim>)

# pbvs_driver_check passes the robot sim and fails, naming the rule, three drivers broken on
# purpose (robot_driver/broken_driver_main.cpp) and the arm driver template over its emulator.
add_executable(pbvs_broken_driver robot_driver/broken_driver_main.cpp)
target_link_libraries(pbvs_broken_driver PRIVATE pbvs_sim)
add_test(NAME driver_check
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/driver_check_test.sh
                 ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(driver_check PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# Two hosts: two network namespaces joined by a link that loses and reorders packets
# (integration/lossy_link_main.cpp: this kernel has no netem), camera and tracker on one,
# robot, estimator and controller on the other, sim/launch.sh --only on each.
add_executable(pbvs_lossy_link integration/lossy_link_main.cpp)
target_link_libraries(pbvs_lossy_link PRIVATE pbvs)
add_test(NAME two_hosts
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/two_hosts_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(two_hosts PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE)

# Robot sim + camera sim + tracker + exciter as real processes in a private network
# namespace for 20 s, recorded and checked from the log (both tracker front-ends).
foreach(mode dots apriltag)
  add_test(NAME sim_pipeline_${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/sim_pipeline_test.sh
                   ${PROJECT_BINARY_DIR}/bin ${mode} 20)
  set_tests_properties(sim_pipeline_${mode} PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
endforeach()
add_test(NAME tracker_bad_image
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/tracker_bad_image_test.sh
                 ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(tracker_bad_image PROPERTIES TIMEOUT 60)
# pbvs_camera on recorded footage (a folder of the camera sim's images) with the tracker, on
# a live GStreamer pipeline, and its refusals (issue 12, docs/hardware.md).
add_test(NAME camera_driver
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/camera_driver_test.sh
                 ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(camera_driver PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)
# pbvs_calibrate_camera on the camera sim's chessboard, the arm through pbvs_calibration_poses' views.
add_test(NAME calibrate_camera
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/calibrate_camera_test.sh
                 ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(calibrate_camera PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE)
# pbvs_calibrate_hand_eye against a camera sim whose true X_EC is 3 mm and 2.5 deg off
# camera.yaml's.
add_test(NAME calibrate_hand_eye
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/calibrate_hand_eye_test.sh
                 ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(calibrate_hand_eye PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE)

# The closed loop (sim/launch.sh) for 60 s of sim, its replay, the estimator-kill fault
# test, and the launcher's refusals of bad input.
add_test(NAME closed_loop
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/closed_loop_test.sh ${PROJECT_BINARY_DIR} 60)
add_test(NAME launch_bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/launch_bad_input_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(closed_loop PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
# lcm-spy under Xvfb inside the namespace, offline (jchart2d fetched at build time).
add_test(NAME spy_offline
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/spy_offline_test.sh ${PROJECT_BINARY_DIR} 15)
set_tests_properties(spy_offline PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)

# The fault suite (integration/fault_suite.sh): the loop under a hostile bus, killed and
# stopped processes, feature loss and CPU load. Each case is a whole loop, so they run alone.
set(PBVS_FAULT_CASES fuzz one_packet rogue stop watchdog occlusion load)
foreach(case ${PBVS_FAULT_CASES})
  add_test(NAME fault_${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/fault_suite.sh ${PROJECT_BINARY_DIR} ${case})
  set_tests_properties(fault_${case} PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
endforeach()
foreach(process robot_sim camera_sim tracker estimator controller)
  add_test(NAME fault_kill_${process}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/fault_suite.sh ${PROJECT_BINARY_DIR} kill ${process})
  set_tests_properties(fault_kill_${process} PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)
endforeach()
