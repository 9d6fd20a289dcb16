# The layers: no include cycle between folders, no target including a header
# of a target it does not link (scripts/check-includes.py).
# Debian's interpreter (it has python3-grpcio; the python3 first on PATH may be
# another one): a missing one stops configure.
find_program(PALLETPLAN_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME Layers.IncludesFollowTheLinks
  COMMAND ${PALLETPLAN_DEBIAN_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check-includes.py
    --source-dir ${PROJECT_SOURCE_DIR} --build-dir ${PROJECT_BINARY_DIR})
