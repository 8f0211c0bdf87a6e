# Unit tests (cmocka, label unit), CLI tests (label cli).
function(wvbi_unit_test name)
  add_executable(${name} unit/${name}.c)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE wvbi_lib wvbi::cmocka)
  add_test(NAME ${name} COMMAND ${name})
  # the third-party leaks LeakSanitizer is told of (libsumo's xerces and ICU): tests/fuzz/lsan.supp
  set_tests_properties(${name} PROPERTIES LABELS unit
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/fuzz/lsan.supp:print_suppressions=0")
endfunction()

wvbi_unit_test(test_core)
wvbi_unit_test(test_bridge_fe)
wvbi_unit_test(test_bridge_modes)
wvbi_unit_test(test_bridge_ccx) # runs ccx (Debian package calculix-ccx)
wvbi_unit_test(test_scenario)
wvbi_unit_test(test_pavement)
wvbi_unit_test(test_wind)
wvbi_unit_test(test_engine)
wvbi_unit_test(test_aero)
wvbi_unit_test(test_assess)
wvbi_unit_test(test_stats)
wvbi_unit_test(test_traffic)
wvbi_unit_test(test_vehicle)
wvbi_unit_test(test_parsers) # hostile input (issue 13, tests/fuzz)
wvbi_unit_test(test_io)
wvbi_unit_test(test_recording) # recordings parsed once per process (src/traffic/recording.c)
wvbi_unit_test(test_adapt)
wvbi_unit_test(test_results)
wvbi_unit_test(test_study)
wvbi_unit_test(test_sweep) # the request parser the CLI and Python share, the plan's case folders
target_compile_definitions(test_study PRIVATE WVBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(test_sweep PRIVATE WVBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_test(NAME cli_errors COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_errors.sh $<TARGET_FILE:wvbi>
         ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME cli_modes COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_modes.sh $<TARGET_FILE:wvbi>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_errors cli_modes PROPERTIES LABELS cli)
target_compile_definitions(test_scenario PRIVATE WVBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(test_bridge_ccx PRIVATE WVBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(test_recording PRIVATE WVBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME cli_pavement COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_pavement.sh $<TARGET_FILE:wvbi>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_pavement PROPERTIES LABELS cli)
add_test(NAME cli_wind COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_wind.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_wind PROPERTIES LABELS cli)
add_test(NAME cli_run COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_run.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_run PROPERTIES LABELS cli)
add_test(NAME cli_sumo COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sumo.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_sumo PROPERTIES LABELS cli TIMEOUT 900)
add_test(NAME cli_baselines COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_baselines.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_baselines PROPERTIES LABELS cli TIMEOUT 300)
add_test(NAME cli_long_ids COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_long_ids.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_long_ids PROPERTIES LABELS cli TIMEOUT 300)
# SUMO's clock: a sumocfg's begin, traffic.warmup_s, an empty window (issue 28, item 7).
add_test(NAME cli_clock COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_clock.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_clock PROPERTIES LABELS cli TIMEOUT 300)
# Nonsense axes refused by check and run (issue 28, item 8).
add_test(NAME cli_axis COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_axis.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_axis PROPERTIES LABELS cli TIMEOUT 300)
add_test(NAME cli_stale COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_stale.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_stale PROPERTIES LABELS cli TIMEOUT 300)
add_test(NAME cli_check COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_check.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_check PROPERTIES LABELS cli TIMEOUT 300)
add_test(NAME cli_sumo_matrix COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sumo_matrix.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_sumo_matrix PROPERTIES LABELS cli TIMEOUT 600)
add_test(NAME cli_network COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_network.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_network PROPERTIES LABELS cli TIMEOUT 600)
add_test(NAME cli_counts COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_counts.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_counts PROPERTIES LABELS cli TIMEOUT 600)
add_test(NAME cli_payload COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_payload.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_payload PROPERTIES LABELS cli TIMEOUT 600)
add_test(NAME cli_osm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_osm.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_osm PROPERTIES LABELS cli TIMEOUT 600)
add_test(NAME cli_sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sweep.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_sweep PROPERTIES LABELS cli TIMEOUT 900)
add_test(NAME cli_ccx_bridge COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_ccx_bridge.sh
         $<TARGET_FILE:wvbi-ccx-modes> $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_ccx_bridge PROPERTIES LABELS cli TIMEOUT 120)
# The parsers on hostile input (issue 13, found by tests/fuzz): exit 2 and a message, never a crash or a hang.
add_test(NAME cli_parsers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_parsers.sh $<TARGET_FILE:wvbi>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_parsers PROPERTIES LABELS cli TIMEOUT 300)

# The parsers fuzzed for 2 minutes (tests/fuzz/README.md): the libFuzzer harnesses
# and the CLI mutator on the fuzz tree (clang, ASan+UBSan) built in <build>/fuzz;
# `make fuzz` runs them longer. Any crash, sanitizer report, hang, bad exit code
# or non-finite result fails it.
add_test(NAME fuzz COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 120 --seed 1)
set_tests_properties(fuzz PROPERTIES LABELS fuzz TIMEOUT 900)

# Every file the build uses and every program the tests run comes from a package
# that scripts/install-deps.sh pulls in (hard Depends only).
add_test(NAME deps_closure COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deps/test_closure.sh ${PROJECT_BINARY_DIR}
         ${PROJECT_SOURCE_DIR})
set_tests_properties(deps_closure PROPERTIES LABELS deps SKIP_RETURN_CODE 77)

# Includes point down the layers only (docs/design.md, "Layers").
add_test(NAME layers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/structure/test_layers.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layers PROPERTIES LABELS structure)
# Numbers are read and printed through core (decimal, the C locale): no strtod, no %g in the library.
add_test(NAME number_calls COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/structure/test_numbers.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(number_calls PROPERTIES LABELS structure)
# Every exported symbol carries its folder's prefix (wvbi_<module>_).
add_test(NAME symbols COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/structure/test_symbols.sh ${PROJECT_BINARY_DIR}
         ${PROJECT_SOURCE_DIR})
set_tests_properties(symbols PROPERTIES LABELS structure)
# README.md, CONTRIBUTING.md and docs/ point inside the repository, at files and headings that exist
# (tests/structure/check_links.py); no text cites the unpublished reference by section.
add_test(NAME doc_links COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/structure/test_links.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(doc_links PROPERTIES LABELS structure)

# Installed to a temporary prefix and used as a library: C (pkg-config and
# find_package) and Python.
add_test(NAME install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install PROPERTIES LABELS install TIMEOUT 600)
# docs/scenario.md's key tables against the schema, both ways; each command's --help against the README.
add_test(NAME format COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/structure/test_format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(format PROPERTIES LABELS structure)
add_test(NAME doc_keys COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/structure/test_docs.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(doc_keys PROPERTIES LABELS structure)
add_test(NAME cli_help COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_help.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_help PROPERTIES LABELS cli)
# Every public header stands alone and includes twice.
add_test(NAME headers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/structure/test_headers.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(headers PROPERTIES LABELS structure)
# Built without SUMO, MPI and OpenMP: convoy and replay still run, SUMO is refused clearly.
add_test(NAME build_options COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_options.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(build_options PROPERTIES LABELS cli TIMEOUT 900)
# Results and WVBI_PHYSICS_VERSION change together.
add_test(NAME golden COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden/test_golden.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(golden PROPERTIES LABELS cli)
# The pedestrian comfort tables (data/comfort/*.csv) match the equations they
# are said to come from (docs/pedestrian-limits.md).
add_test(NAME ped_curves COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/data/check_ped_curves.py
         ${PROJECT_SOURCE_DIR})
set_tests_properties(ped_curves PROPERTIES LABELS data)
# The regressions of the hardening issue (one block per item).
add_test(NAME cli_hardening COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_hardening.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_hardening PROPERTIES LABELS cli TIMEOUT 600)
# One writer per --out (issue 26): a second sweep or run into a held folder is refused.
add_test(NAME cli_out_lock COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_out_lock.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_out_lock PROPERTIES LABELS cli TIMEOUT 300)
# Children die with their parent (issue 26): SIGTERM, Ctrl-C and SIGKILL during a CalculiX solve.
add_test(NAME cli_children COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_children.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_children PROPERTIES LABELS cli TIMEOUT 300)
# Numbers and messages (issue 26, item 6): decimal numbers, readable sizes, long paths, replay rows, close axes.
add_test(NAME cli_numbers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_numbers.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_numbers PROPERTIES LABELS cli TIMEOUT 300)

# The paper against wvbi (scripts/validate.py): the 2-record smoke version of
# make validate, every row produced with finite numbers and a verdict (written in
# the build tree, <build>/validate-smoke/validation.md).
add_test(NAME cli_validate_smoke COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/validate.py --smoke
         --wvbi $<TARGET_FILE:wvbi> --src ${PROJECT_SOURCE_DIR} --work ${PROJECT_BINARY_DIR}/validate-smoke)
set_tests_properties(cli_validate_smoke PROPERTIES LABELS cli TIMEOUT 900)

# make validate: long validations, not part of make test.
# The paper against wvbi with N_r = 100 / 20 records: rewrites docs/validation.md
# (about 20 min on two free cores, 45 on a busy machine; work files in <build>/validate).
add_test(NAME validate_paper COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/validate.py
         --wvbi $<TARGET_FILE:wvbi> --src ${PROJECT_SOURCE_DIR} --work ${PROJECT_BINARY_DIR}/validate
         --report ${PROJECT_SOURCE_DIR}/docs/validation.md)
set_tests_properties(validate_paper PROPERTIES LABELS validate TIMEOUT 3600)
add_test(NAME validate_sigkill COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sigkill.sh $<TARGET_FILE:wvbi> ${PROJECT_SOURCE_DIR} 20)
set_tests_properties(validate_sigkill PROPERTIES LABELS validate TIMEOUT 3600)
