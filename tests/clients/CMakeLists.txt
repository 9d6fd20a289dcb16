# palletctl_summary_test: the human summaries, on hand-made messages.
# palletctl_plan_flags_test: the planner flags into PlanOptions.
# palletctl end to end: each test runs the palletctl binary against a palletd
# started on 127.0.0.1 port 0 (tests/clients/python/ is the service
# engineer's external Python client test).
if(TARGET palletctl_lib)
  add_executable(palletctl_summary_test summary_test.cc)
  target_link_libraries(palletctl_summary_test PRIVATE palletplan::palletctl_lib GTest::gtest_main)
  gtest_discover_tests(palletctl_summary_test DISCOVERY_TIMEOUT 30)
  add_executable(palletctl_plan_flags_test plan_flags_test.cc)
  target_link_libraries(palletctl_plan_flags_test PRIVATE palletplan::palletctl_lib GTest::gtest_main)
  gtest_discover_tests(palletctl_plan_flags_test DISCOVERY_TIMEOUT 30)
endif()

if(TARGET palletctl AND TARGET palletd)
  add_executable(palletctl_e2e_test palletctl_e2e_test.cc subprocess.cc)
  target_link_libraries(palletctl_e2e_test PRIVATE
    palletplan::convert nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(palletctl_e2e_test PRIVATE
    PALLETPLAN_TEST_DATA="${PALLETPLAN_TEST_DATA}"
    PALLETD_PATH="$<TARGET_FILE:palletd>"
    PALLETCTL_PATH="$<TARGET_FILE:palletctl>")
  add_dependencies(palletctl_e2e_test palletd palletctl)
  gtest_discover_tests(palletctl_e2e_test DISCOVERY_TIMEOUT 30)

  # docker/'s runtime stage installs `install-deps.sh --runtime`: it must
  # cover every shared library of the two binaries it ships.
  add_test(NAME RuntimeDeps.CoverPalletdAndPalletctl
    COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-runtime-deps.sh
            $<TARGET_FILE:palletd> $<TARGET_FILE:palletctl>)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()
