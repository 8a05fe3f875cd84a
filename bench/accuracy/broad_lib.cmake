# steadyhand_broad: the BROAD .mat reader and the scoring used by the accuracy benchmark and by
# its CTest regression (tests/accuracy). Included from both; defines the target once.
if(NOT TARGET steadyhand_broad)
  find_package(ZLIB REQUIRED)
  set(STEADYHAND_BROAD_DIR "${PROJECT_SOURCE_DIR}/../shared/data/broad" CACHE PATH
      "BROAD trials (.mat and trials.json); the benchmark and its test skip when it is absent")
  set(_broad_src ${PROJECT_SOURCE_DIR}/bench/accuracy)
  add_library(steadyhand_broad STATIC ${_broad_src}/broad_trial.cpp ${_broad_src}/accuracy_eval.cpp)
  target_include_directories(steadyhand_broad PUBLIC ${_broad_src} ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(steadyhand_broad PUBLIC steadyhand_static Eigen3::Eigen
                                         PRIVATE ZLIB::ZLIB nlohmann_json::nlohmann_json)
  steadyhand_warnings(steadyhand_broad)
endif()
