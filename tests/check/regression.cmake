# ctest driver of the regression check (check/README.md): runs experiments/regression.json and checks it against the committed
# baseline; with DETERMINISM=ON, runs it twice and requires byte-identical CSVs and identical pixels.
# -DTALUS=<talus binary> -DSRC=<source dir> -DOUT=<scratch folder> [-DDETERMINISM=ON]
cmake_minimum_required(VERSION 3.20)
foreach(v TALUS SRC OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "regression.cmake: -D${v}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")

function(talus_run out_dir)
  execute_process(COMMAND "${TALUS}" run experiments/regression.json --out "${out_dir}" --log-level warn
                  WORKING_DIRECTORY "${SRC}" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "talus run experiments/regression.json --out ${out_dir} exited with ${rc}")
  endif()
endfunction()

talus_run("${OUT}/a")
if(NOT DETERMINISM)
  execute_process(COMMAND "${TALUS}" check "${OUT}/a" --baseline "${SRC}/tests/baselines/regression"
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "talus check ${OUT}/a --baseline tests/baselines/regression exited with ${rc}: "
                        "see ${OUT}/a/.check/check.html; if the change is intended, refresh the baseline with\n"
                        "  talus check --update ${OUT}/a --baseline ${SRC}/tests/baselines/regression")
  endif()
  return()
endif()

# determinism: a second run, byte-identical CSVs, identical pixels (zero tolerances)
talus_run("${OUT}/b")
file(GLOB_RECURSE csvs RELATIVE "${OUT}/a" "${OUT}/a/*.csv")
list(LENGTH csvs n)
if(n EQUAL 0)
  message(FATAL_ERROR "no CSV files in ${OUT}/a")
endif()
foreach(f ${csvs})
  if(f MATCHES "^cost\\.csv$")
    continue()  # holds wall times
  endif()
  if(NOT EXISTS "${OUT}/b/${f}")
    message(FATAL_ERROR "${f}: written by the first run only")
  endif()
  file(SHA256 "${OUT}/a/${f}" ha)
  file(SHA256 "${OUT}/b/${f}" hb)
  if(NOT ha STREQUAL hb)
    message(FATAL_ERROR "${f}: the two runs differ (not byte-identical)")
  endif()
endforeach()
file(WRITE "${OUT}/zero.json" [[{
  "timeseries": {"solver_factor": 0, "rtol_floor": 0, "atol_floor": 0, "diagnostics_atol": 0, "time_match": 0},
  "poses": {"length_atol_m": 0, "length_rtol": 0, "angle_atol_deg": 0},
  "claims": {"rtol": 0, "atol": 0},
  "counters": {"warn": 0, "fail": 0},
  "images": {"channel_tolerance": 0, "max_bad_fraction": 0, "video_frames": 1000}
}]])
execute_process(COMMAND "${TALUS}" check "${OUT}/b" --baseline "${OUT}/a" --check-file "${OUT}/zero.json"
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the two runs differ with zero tolerances (exit ${rc}): see ${OUT}/b/.check/check.html")
endif()
message(STATUS "${n} CSV files byte-identical; every compared file (poses, .sto, claims, tables, images, video frames) identical")
