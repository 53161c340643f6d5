# Builds the link fuzzer with clang++ (libFuzzer + ASan + UBSan), writes the
# seed corpus and runs the fuzzer for a bounded time. Used as a ctest.
# Inputs: CLANGXX, SOURCE, INCLUDE_DIR, SEEDS_EXE, WORK_DIR, SECONDS.
file(REMOVE_RECURSE ${WORK_DIR}/seeds)
file(MAKE_DIRECTORY ${WORK_DIR}/seeds ${WORK_DIR}/corpus ${WORK_DIR}/artifacts)
execute_process(COMMAND ${CLANGXX} -std=c++14 -g -O1 -Wall -Wextra -Wshadow -Werror
                        -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                        -I${INCLUDE_DIR} ${SOURCE} -o ${WORK_DIR}/link_fuzzer
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "link fuzzer does not build with ${CLANGXX} (is libclang-rt-14-dev installed?):\n${err}")
endif()
execute_process(COMMAND ${SEEDS_EXE} ${WORK_DIR}/seeds RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fuzz seed generator failed")
endif()
# corpus/ collects what the fuzzer finds (kept between runs); seeds/ is read-only input.
execute_process(COMMAND ${WORK_DIR}/link_fuzzer ${WORK_DIR}/corpus ${WORK_DIR}/seeds
                        -max_total_time=${SECONDS} -max_len=512 -print_final_stats=1
                        -artifact_prefix=${WORK_DIR}/artifacts/
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE log)
string(REGEX MATCH "stat::number_of_executed_units: *[0-9]+" execs "${log}")
string(REGEX MATCH "Done [0-9]+ runs in [0-9]+ second\\(s\\)" done "${log}")
string(REGEX MATCHALL "cov: [0-9]+ ft: [0-9]+ corp: [0-9]+/[0-9]+[a-zA-Z]*" covs "${log}")
set(cov "")
if(covs)
  list(GET covs -1 cov)
endif()
message(STATUS "link fuzzer: ${done}; ${execs}; last ${cov}")
if(NOT rc EQUAL 0)
  string(LENGTH "${log}" len)
  if(len GREATER 6000)
    math(EXPR start "${len} - 6000")
    string(SUBSTRING "${log}" ${start} 6000 log)
  endif()
  message(FATAL_ERROR "link fuzzer failed (rc ${rc}); crash input in ${WORK_DIR}/artifacts:\n${log}")
endif()
