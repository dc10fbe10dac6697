# Checks that function multi-versioning appears only in common/target_clones.h, whose macro
# compiles it out of sanitizer builds (docs/reliability.md, "Sanitizers and target_clones"):
#   cmake -DROOT=<source root> -P cmake/check_target_clones.cmake
# Fails (non-zero exit, one line per finding) on any other source file that uses an attribute
# which makes the dynamic loader run a resolver before main: target_clones, target_version,
# ifunc, or a per-function target (attribute, [[gnu::target]], #pragma GCC target). Build trees
# (folders named build* or holding a CMakeCache.txt), out/, data/, models/ and hidden folders
# are skipped.
cmake_minimum_required(VERSION 3.16)
if(NOT DEFINED ROOT)
  message(FATAL_ERROR "usage: cmake -DROOT=<source root> -P check_target_clones.cmake")
endif()
set(allowed "common/target_clones.h")
set(patterns
    "target_clones[ \t]*\\("
    "target_version[ \t]*\\("
    "ifunc[ \t]*\\("
    "gnu::target[ \t]*\\("
    "#[ \t]*pragma[ \t]+GCC[ \t]+target")
# A `target(...)` among an attribute's parameters: __attribute__((noinline, target("avx2"))).
set(attribute_target "__attribute__[ \t]*\\(.*[(, \t](__)?target(__)?[ \t]*\\(")

set(files "")
file(GLOB top_entries RELATIVE "${ROOT}" LIST_DIRECTORIES true "${ROOT}/*")
foreach(entry IN LISTS top_entries)
  # Build trees, data and this check's own fixtures are not the project's sources.
  if(IS_DIRECTORY "${ROOT}/${entry}" AND NOT entry MATCHES "^(build.*|out|data|models|\\..*)$"
     AND NOT EXISTS "${ROOT}/${entry}/CMakeCache.txt")
    file(GLOB_RECURSE found RELATIVE "${ROOT}" "${ROOT}/${entry}/*.h" "${ROOT}/${entry}/*.cc"
         "${ROOT}/${entry}/*.hpp" "${ROOT}/${entry}/*.cpp" "${ROOT}/${entry}/*.c")
    list(FILTER found EXCLUDE REGEX "^tests/target_clones/")
    list(APPEND files ${found})
  endif()
endforeach()
if(NOT files)
  message(FATAL_ERROR "${ROOT}: no .h/.cc files found")
endif()

set(findings "")
foreach(file IN LISTS files)
  if(file STREQUAL allowed)
    continue()
  endif()
  # Lines as a CMake list: ';' and brackets would split or merge list items, so they go first.
  file(READ "${ROOT}/${file}" text)
  string(REGEX REPLACE "[][;\\]" "_" text "${text}")
  string(REPLACE "\n" ";" lines "${text}")
  set(number 0)
  foreach(line IN LISTS lines)
    math(EXPR number "${number} + 1")
    set(found OFF)
    foreach(pattern IN LISTS patterns attribute_target)
      if(line MATCHES "${pattern}")
        set(found ON)
      endif()
    endforeach()
    if(found)
      string(APPEND findings "${file}:${number}: function multi-versioning outside "
             "${allowed}: use WARMSTART_TARGET_CLONES, which sanitizer builds compile out\n")
    endif()
  endforeach()
endforeach()
if(findings)
  message(FATAL_ERROR "${findings}")
endif()
list(LENGTH files count)
message("target_clones: ${count} files, multi-versioning only in ${allowed}")
