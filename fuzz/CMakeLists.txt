# libFuzzer targets (clang only: configure with CXX=clang++ and
# -DPALLETPLAN_FUZZ=ON; scripts/fuzz.sh does). Every palletplan library of
# the build is then instrumented for coverage (-fsanitize=fuzzer-no-link)
# under ASan + UBSan; each target links -fsanitize=fuzzer. The seed corpora
# are tests/data (scripts/fuzz.sh picks the files of each kind).
foreach(target order_json plan_json truss_json proto_convert plan_checks)
  add_executable(${target}_fuzz ${target}_fuzz.cc)
  target_link_libraries(${target}_fuzz PRIVATE palletplan::api palletplan::physics)
  palletplan_expose_headers(${target}_fuzz fuzz PRIVATE)
  target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()

# The seed corpora from tests/data (scripts/fuzz.sh runs it).
add_executable(make_seeds make_seeds.cc)
target_link_libraries(make_seeds PRIVATE palletplan::api)
