# The include-rule check against small trees made here: a tree that keeps the rules passes,
# and each kind of broken rule fails with a message naming the file, the line and the
# include. (The project's own tree is checked by the test include_rules_hold.)
#
#   cmake -DCHECKER=cmake/ctrlsweep_include_rules.cmake -DSCRATCH=<dir> -P include_rules_test.cmake
cmake_minimum_required(VERSION 3.25)
foreach(required IN ITEMS CHECKER SCRATCH)
  if(NOT DEFINED ${required})
    message(FATAL_ERROR "include_rules_test: -D${required}=... is required")
  endif()
endforeach()

# A tree with one file per room that includes only what the rules allow.
function(write_good_tree root)
  file(REMOVE_RECURSE "${root}")
  file(WRITE "${root}/engine/common/input_error.hpp" "#pragma once\n#include <stdexcept>\n")
  file(WRITE "${root}/engine/numerics/polynomial.hpp"
       "#pragma once\n#include <vector>\n\n#include <Eigen/Core>\n\n#include \"engine/common/input_error.hpp\"\n")
  file(WRITE "${root}/engine/transient/step_response.hpp"
       "#pragma once\n#include \"engine/numerics/polynomial.hpp\"\n")
  file(WRITE "${root}/engine/transient/step_response.cpp"
       "#include \"engine/transient/step_response.hpp\"\n\n#include <cmath>\n#include <sundials/sundials_context.h>\n")
  file(WRITE "${root}/engine/catalog/scenario_catalog.cpp"
       "#include \"engine/transient/step_response.hpp\"\n#include <fmt/format.h>\n")
  file(WRITE "${root}/storage/database.hpp" "#pragma once\n#include <sqlite3.h>\n#include \"engine/numerics/polynomial.hpp\"\n")
  file(WRITE "${root}/sweeps/runner.cpp" "#include \"storage/database.hpp\"\n#include <omp.h>\n")
endfunction()

function(run_checker root out_rc out_text)
  execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${root} -P ${CHECKER}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(${out_rc} ${rc} PARENT_SCOPE)
  set(${out_text} "${out}${err}" PARENT_SCOPE)
endfunction()

set(good "${SCRATCH}/good")
write_good_tree("${good}")
run_checker("${good}" rc text)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "include_rules_test: a tree that keeps the rules was rejected:\n${text}")
endif()

# Each case: a file (path, contents) added to a good tree, and the message expected.
set(cases
  "wrong_room|engine/numerics/roots.cpp|#include <cmath>\\n#include \"engine/transient/step_response.hpp\"\\n|engine/numerics/roots.cpp:2: \"engine/transient/step_response.hpp\" runs the wrong way: engine/numerics/ may include only the rooms common, numerics"
  "engine_uses_storage|engine/transient/store.cpp|#include \"storage/database.hpp\"\\n|engine/transient/store.cpp:1: \"storage/database.hpp\" runs the wrong way: engine/ may include only engine"
  "storage_uses_sweeps|storage/writer.cpp|\\n#include \"sweeps/runner.hpp\"\\n|storage/writer.cpp:2: \"sweeps/runner.hpp\" runs the wrong way: storage/ may include only engine"
  "relative_climb|engine/transient/metrics.cpp|#include \"../numerics/polynomial.hpp\"\\n|engine/transient/metrics.cpp:1: \"../numerics/polynomial.hpp\" is not rooted"
  "bare_name|engine/transient/metrics.cpp|#include \"step_response.hpp\"\\n|engine/transient/metrics.cpp:1: \"step_response.hpp\" is not rooted"
  "engine_sqlite|engine/numerics/cache.cpp|#include <sqlite3.h>\\n|engine/numerics/cache.cpp:1: <sqlite3.h>: the engine uses only"
  "engine_openmp|engine/numerics/parallel.cpp|#include <omp.h>\\n|engine/numerics/parallel.cpp:1: <omp.h>: the engine uses only"
  "outside_a_room|engine/loose.hpp|#pragma once\\n|engine/loose.hpp:0: an engine source outside a room"
  "unknown_room|engine/extras/x.hpp|#pragma once\\n|engine/extras/ is not a room of the engine"
  "angle_project|storage/writer.cpp|#include <sweeps/runner.hpp>\\n|storage/writer.cpp:1: <sweeps/runner.hpp>: include project headers with quotes"
  "bracket_in_comment|engine/numerics/roots.cpp|// a LBRACKET 2 without its end\\n#include <array>\\n#include \"engine/transient/step_response.hpp\"\\n|engine/numerics/roots.cpp:3: \"engine/transient/step_response.hpp\" runs the wrong way"
  "macro_include|engine/numerics/roots.cpp|#include ROOTS_HEADER\\n|engine/numerics/roots.cpp:1: an include the check cannot read"
  "c_header|engine/numerics/roots.h|#pragma once\\n#include \"storage/database.hpp\"\\n|engine/numerics/roots.h:2: \"storage/database.hpp\" runs the wrong way"
)
foreach(case IN LISTS cases)
  string(REPLACE "|" ";" fields "${case}")
  list(GET fields 0 name)
  list(GET fields 1 path)
  list(GET fields 2 contents)
  list(GET fields 3 expected)
  string(REPLACE "\\n" "\n" contents "${contents}")
  string(REPLACE "LBRACKET" "[" contents "${contents}")  # a literal bracket would join the list's items
  set(root "${SCRATCH}/${name}")
  write_good_tree("${root}")
  file(WRITE "${root}/${path}" "${contents}")
  run_checker("${root}" rc text)
  if(rc EQUAL 0)
    message(FATAL_ERROR "include_rules_test: case ${name}: the check passed a tree with ${path}:\n${contents}")
  endif()
  string(FIND "${text}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "include_rules_test: case ${name}: expected the message\n  ${expected}\ngot:\n${text}")
  endif()
  message(STATUS "case ${name}: rejected as expected")
endforeach()
file(REMOVE_RECURSE "${SCRATCH}")
