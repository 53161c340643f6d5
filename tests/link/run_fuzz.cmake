# Builds a fuzzer with clang++ (libFuzzer + ASan + UBSan), writes the seed
# corpus and runs the fuzzer for a bounded time. Used as a ctest (link_fuzz,
# fw_fuzz). Inputs: CLANGXX, SOURCE and INCLUDE_DIR ('|'-separated lists),
# SEEDS_EXE, WORK_DIR, SECONDS; optional NAME (default link), STD (default
# c++14), MAX_LEN (default 512 bytes), DEFINES ('|'-separated NAME=VALUE
# compile definitions the sources need, e.g. the firmware library's).
if(NOT NAME)
  set(NAME link)
endif()
if(NOT STD)
  set(STD c++14)
endif()
if(NOT MAX_LEN)
  set(MAX_LEN 512)
endif()
string(REPLACE "|" ";" sources "${SOURCE}")
string(REPLACE "|" ";" include_dirs "${INCLUDE_DIR}")
list(TRANSFORM include_dirs PREPEND -I)
string(REPLACE "|" ";" defines "${DEFINES}")
list(TRANSFORM defines PREPEND -D)
set(exe ${WORK_DIR}/${NAME}_fuzzer)
file(REMOVE_RECURSE ${WORK_DIR}/seeds)
file(MAKE_DIRECTORY ${WORK_DIR}/seeds ${WORK_DIR}/corpus ${WORK_DIR}/artifacts)
string(TIMESTAMP t0 "%s")
execute_process(COMMAND ${CLANGXX} -std=${STD} -g -O1 -Wall -Wextra -Wshadow -Werror
                        -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                        ${defines} ${include_dirs} ${sources} -o ${exe}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NAME} fuzzer does not build with ${CLANGXX} (is libclang-rt-14-dev installed?):\n${err}")
endif()
execute_process(COMMAND ${SEEDS_EXE} ${WORK_DIR}/seeds RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fuzz seed generator failed")
endif()
string(TIMESTAMP t1 "%s")
math(EXPR build_s "${t1} - ${t0}")
message(STATUS "${NAME} fuzzer built in ${build_s} s")
# corpus/ collects what the fuzzer finds (kept between runs); seeds/ is read-only input.
execute_process(COMMAND ${exe} ${WORK_DIR}/corpus ${WORK_DIR}/seeds
                        -max_total_time=${SECONDS} -max_len=${MAX_LEN} -print_final_stats=1
                        -artifact_prefix=${WORK_DIR}/artifacts/
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE log)
string(REGEX MATCH "stat::number_of_executed_units: *[0-9]+" execs "${log}")
string(REGEX MATCH "Done [0-9]+ runs in [0-9]+ second\\(s\\)" done "${log}")
string(REGEX MATCHALL "cov: [0-9]+ ft: [0-9]+ corp: [0-9]+/[0-9]+[a-zA-Z]*" covs "${log}")
set(cov "")
if(covs)
  list(GET covs -1 cov)
endif()
message(STATUS "${NAME} fuzzer: ${done}; ${execs}; last ${cov}")
if(NOT rc EQUAL 0)
  string(LENGTH "${log}" len)
  if(len GREATER 6000)
    math(EXPR start "${len} - 6000")
    string(SUBSTRING "${log}" ${start} 6000 log)
  endif()
  message(FATAL_ERROR "${NAME} fuzzer failed (rc ${rc}); crash input in ${WORK_DIR}/artifacts:\n${log}")
endif()
