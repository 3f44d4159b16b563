# One static library; each subfolder is one concern (see docs/DESIGN.md "Layout").
file(GLOB_RECURSE PBVS_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pbvs STATIC ${PBVS_LIB_SOURCES})
target_include_directories(pbvs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${VISP_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(pbvs PUBLIC Eigen3::Eigen pbvs_lcm_types PRIVATE OpenSSL::Crypto yaml-cpp ${VISP_LIBRARIES} ${OpenCV_LIBS})
target_compile_definitions(pbvs PRIVATE PBVS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
