# The Slurm backend against a real one-node cluster on this machine
# (tools/slurm_cluster.sh), started once for all its tests by a fixture and
# stopped after them. The start exits 77 (skipped) only when Slurm's Debian
# packages are not installed; tools/deps.sh installs them, so CI runs these.
set(CDDR_SLURM_DIR ${CMAKE_CURRENT_BINARY_DIR}/cluster)
set(CDDR_SLURM_SCRIPT ${CMAKE_SOURCE_DIR}/tools/slurm_cluster.sh)

add_test(NAME Slurm.ClusterStart COMMAND ${CDDR_SLURM_SCRIPT} start --dir ${CDDR_SLURM_DIR})
add_test(NAME Slurm.ClusterStop COMMAND ${CDDR_SLURM_SCRIPT} stop --dir ${CDDR_SLURM_DIR})
set_tests_properties(Slurm.ClusterStart PROPERTIES FIXTURES_SETUP slurm_cluster
  SKIP_RETURN_CODE 77 TIMEOUT 60)
set_tests_properties(Slurm.ClusterStop PROPERTIES FIXTURES_CLEANUP slurm_cluster TIMEOUT 60)

add_executable(test_sweep_slurm ${CMAKE_CURRENT_SOURCE_DIR}/../test_sweep_slurm.cpp)
target_link_libraries(test_sweep_slurm PRIVATE cddr_runner GTest::gtest GTest::gtest_main)
target_compile_options(test_sweep_slurm PRIVATE -Wall -Wextra)
# The script writer's own tests need no cluster.
gtest_discover_tests(test_sweep_slurm TEST_FILTER "SlurmScript.*" DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "CDDR_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
# The time-limit test mostly waits (60..95 s for Slurm's one-minute limit):
# a high COST makes ctest start it first, beside the others, rather than
# last, where it was the whole suite's tail (ctest runs in the order of
# declaration when it has no timings of its own yet, as in a fresh clone).
gtest_discover_tests(test_sweep_slurm TEST_FILTER "SlurmCluster.TaskOverItsTimeLimitIsTimedOut"
  DISCOVERY_TIMEOUT 60
  PROPERTIES FIXTURES_REQUIRED slurm_cluster TIMEOUT 180 COST 1000
  ENVIRONMENT "CDDR_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
gtest_discover_tests(test_sweep_slurm TEST_FILTER "SlurmCluster.*:-SlurmCluster.TaskOverItsTimeLimitIsTimedOut"
  DISCOVERY_TIMEOUT 60
  PROPERTIES FIXTURES_REQUIRED slurm_cluster TIMEOUT 180
  ENVIRONMENT "CDDR_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
# The fixture's cluster, whatever SLURM_CONF the caller has.
target_compile_definitions(test_sweep_slurm PRIVATE CDDR_TEST_SLURM_CONF="${CDDR_SLURM_DIR}/slurm.conf")

# `cddr sweep --backend slurm` through the program: the local/Slurm equality,
# a cancelled task, --resume, an unreachable controller.
add_executable(test_sweep_backends ${CMAKE_CURRENT_SOURCE_DIR}/../test_sweep_backends.cpp)
target_link_libraries(test_sweep_backends PRIVATE cddr_runner GTest::gtest GTest::gtest_main)
target_compile_options(test_sweep_backends PRIVATE -Wall -Wextra)
target_compile_definitions(test_sweep_backends PRIVATE CDDR_BINARY="$<TARGET_FILE:cddr>"
  CDDR_TEST_SLURM_CONF="${CDDR_SLURM_DIR}/slurm.conf")
add_dependencies(test_sweep_backends cddr)
gtest_discover_tests(test_sweep_backends DISCOVERY_TIMEOUT 60
  PROPERTIES FIXTURES_REQUIRED slurm_cluster TIMEOUT 180
  ENVIRONMENT "CDDR_SOURCE_DIR=${CMAKE_SOURCE_DIR}")

# For other tests of the Slurm backend (e.g. the local/Slurm sweep equality
# test): FIXTURES_REQUIRED slurm_cluster and SLURM_CONF=${CDDR_SLURM_CONF}.
set(CDDR_SLURM_CONF ${CDDR_SLURM_DIR}/slurm.conf PARENT_SCOPE)
