# evar_add_module(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# One library target per module folder, namespace evar::NAME, headers under src/ so that
# code includes them as "NAME/header.hpp".
function(evar_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(evar_${name} STATIC ${ARG_SOURCES})
  add_library(evar::${name} ALIAS evar_${name})
  target_include_directories(evar_${name} PUBLIC ${CMAKE_SOURCE_DIR}/src)
  target_compile_features(evar_${name} PUBLIC cxx_std_20)
  target_compile_options(evar_${name} PRIVATE -Wall -Wextra -Wpedantic)
  if(ARG_PUBLIC_DEPS)
    target_link_libraries(evar_${name} PUBLIC ${ARG_PUBLIC_DEPS})
  endif()
  if(ARG_PRIVATE_DEPS)
    target_link_libraries(evar_${name} PRIVATE ${ARG_PRIVATE_DEPS})
  endif()
endfunction()

# evar_add_test(MODULE) — builds tests/MODULE/*.cpp into test_MODULE and registers every
# GoogleTest case with CTest. Tests run with the source tree as working directory so that
# ../shared resolves as documented.
function(evar_add_test module)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_executable(test_${module} ${_srcs})
  target_link_libraries(test_${module} PRIVATE evar::${module} GTest::gtest GTest::gtest_main ${ARGN})
  target_compile_definitions(test_${module} PRIVATE
    EVAR_SHARED_DIR="${EVAR_SHARED_DIR}" EVAR_DATA_DIR="${EVAR_DATA_DIR}"
    EVAR_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data")
  gtest_discover_tests(test_${module} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# Phantom cases shared by the case-based suites: generated once per build tree by
# `evardeploy phantom` (CTest fixture `phantom_cases`) into
# ${EVAR_PHANTOM_CASES_DIR}/<preset>-s<seed>/case.json. Every preset × seed below.
set(EVAR_PHANTOM_CASES_DIR ${CMAKE_BINARY_DIR}/phantom-cases)
set(EVAR_PHANTOM_PRESETS bifurcated-20 fenestrated tube oblique low-dose)
set(EVAR_PHANTOM_SEEDS 1 2 3 4 5)
# Single cases beyond that grid (preset:seed), for tests of what only they show
# (low-dose:18, bifurcated-20:18: a chain the wire places a spacing off and its markers put
# right; fenestrated:18: a loose ring off its place that held its close neighbour's refit off;
# fenestrated:24: the chain's loose last ring 7.5 px off, its close refit taken by the spacing;
# fenestrated:21: a marker on the edge of a vertebra's end plate; low-dose:20: no main ring
# trusted to start the refits from; fenestrated:22: a close fit on part of its struts
# within the spacing slack; oblique:11: a ring in a sac on its truth, off the 3D middle of its
# neighbours; oblique:27: two loose proximal rings 16–23 px off, one refused by its markers,
# then refitted where they put it; bifurcated-20:28: a marker at a strut's end, stretched;
# low-dose:31: the wire's place nearest the markers' 1 mm off them; fenestrated:31: two
# markers overlapping in one blob; oblique:14: a ring foreshortened over its neighbours in a
# sac, fitting very closely at 88 % on its own wire; tube:20: a coned distal ring in its
# neck; oblique:16, bifurcated-20:36: loose rings where the lumen changes across them;
# low-dose:35: a deformed model pulled onto a vertebra's edge, wider than the unloaded ring;
# low-dose:44: two opposite markers of an edge-on ring predicted within a marker's diameter).
# An entry preset:seed:patch is drawn with data/phantom/patches/<patch>.json over the preset
# (`--params`) into <preset>-s<seed>-<patch>. narrow-iliac draws the bifurcated presets as they
# were until session 15 (the limb 54–82 % wider than its iliac, docs/phantom.md): every
# bifurcated-family case above was found on them, and so were the scenarios of seeds 1–5
# that the tests name (bifurcated-20:1, :5, oblique:2, low-dose:2, :3, :5). Found on the
# presets as they are now (then drawn with the patch limb-sized-iliac): oblique:4, the
# limb's iliac rings observed through their chain; bifurcated-20:3, a loose ring its markers
# contradict; oblique:3, a chain placed by its markers alone; bifurcated-20:30 and
# low-dose:19, markers told apart by the ring fit's 3D pose; low-dose:27, a deformed model
# narrower than its rigid one where the wire reaches beyond it; oblique:16, with oblique:45
# on the narrow iliac, main rings fitted very closely on their truth ~1 mm off the device's
# spacing.
set(EVAR_PHANTOM_EXTRA_CASES low-dose:18:narrow-iliac bifurcated-20:18:narrow-iliac fenestrated:18 fenestrated:24
    fenestrated:21 low-dose:20:narrow-iliac fenestrated:22 oblique:11:narrow-iliac oblique:27:narrow-iliac
    bifurcated-20:28:narrow-iliac low-dose:31:narrow-iliac fenestrated:31 oblique:14:narrow-iliac tube:20
    oblique:16:narrow-iliac bifurcated-20:36:narrow-iliac low-dose:35:narrow-iliac low-dose:44:narrow-iliac
    oblique:45:narrow-iliac bifurcated-20:1:narrow-iliac bifurcated-20:5:narrow-iliac oblique:2:narrow-iliac
    low-dose:2:narrow-iliac low-dose:3:narrow-iliac low-dose:5:narrow-iliac
    bifurcated-20:30 low-dose:19 low-dose:27 oblique:16)

# evar_add_phantom_case(preset seed [patch])
function(evar_add_phantom_case preset seed)
  set(_dir ${preset}-s${seed})
  set(_test phantom_case.${preset}.s${seed})
  set(_params)
  if(ARGC GREATER 2)
    set(_dir ${_dir}-${ARGV2})
    set(_test ${_test}.${ARGV2})
    set(_params --params ${CMAKE_SOURCE_DIR}/data/phantom/patches/${ARGV2}.json)
  endif()
  add_test(NAME ${_test}
    COMMAND $<TARGET_FILE:evardeploy> phantom --preset ${preset} --seed ${seed} ${_params}
            -o ${EVAR_PHANTOM_CASES_DIR}/${_dir}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(${_test} PROPERTIES FIXTURES_SETUP phantom_cases TIMEOUT 300)
endfunction()

function(evar_add_phantom_cases)
  foreach(preset IN LISTS EVAR_PHANTOM_PRESETS)
    foreach(seed IN LISTS EVAR_PHANTOM_SEEDS)
      evar_add_phantom_case(${preset} ${seed})
    endforeach()
  endforeach()
  foreach(extra IN LISTS EVAR_PHANTOM_EXTRA_CASES)
    string(REPLACE ":" ";" _parts "${extra}")
    list(GET _parts 0 _preset)
    list(GET _parts 1 _seed)
    list(LENGTH _parts _n)
    if(_n GREATER 2)
      list(GET _parts 2 _patch)
      evar_add_phantom_case(${_preset} ${_seed} ${_patch})
    else()
      evar_add_phantom_case(${_preset} ${_seed})
    endif()
  endforeach()
endfunction()

# evar_add_case_test(NAME [libs...]) — builds ${CMAKE_CURRENT_SOURCE_DIR}/cases/*.cpp into
# test_NAME, whose tests run after the phantom cases are generated (they read them through
# tests/support/phantom_cases.hpp).
function(evar_add_case_test name)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cases/*.cpp)
  add_executable(test_${name} ${_srcs})
  target_link_libraries(test_${name} PRIVATE GTest::gtest GTest::gtest_main ${ARGN})
  target_include_directories(test_${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  string(REPLACE ";" "," _presets "${EVAR_PHANTOM_PRESETS}")
  string(REPLACE ";" "," _seeds "${EVAR_PHANTOM_SEEDS}")
  target_compile_definitions(test_${name} PRIVATE
    EVAR_SHARED_DIR="${EVAR_SHARED_DIR}" EVAR_DATA_DIR="${EVAR_DATA_DIR}"
    EVAR_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data"
    EVAR_PHANTOM_CASES_DIR="${EVAR_PHANTOM_CASES_DIR}"
    EVAR_PHANTOM_PRESETS="${_presets}" EVAR_PHANTOM_SEEDS="${_seeds}")
  gtest_discover_tests(test_${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED phantom_cases)
endfunction()
