# CLI tests of `dustcake table ...`, the example consumer and the installed package (label unit).
set(_tdir ${CMAKE_BINARY_DIR}/test_tables)
set(_run ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/table_run.cmake)
set(_cli $<TARGET_FILE:dustcake_cli>)
add_test(NAME cli.table.demo COMMAND ${CMAKE_COMMAND} -E make_directory ${_tdir})
add_test(NAME cli.table.demo_write COMMAND ${_cli} table demo -o ${_tdir}/demo.h5 --csv ${_tdir}/demo.csv)
set_tests_properties(cli.table.demo PROPERTIES FIXTURES_SETUP table_dir LABELS unit)
set_tests_properties(cli.table.demo_write PROPERTIES FIXTURES_SETUP table_demo FIXTURES_REQUIRED table_dir LABELS unit)

function(dustcake_table_test name)
  cmake_parse_arguments(T "FAIL" "MATCH;FILE;ABSENT" "CMD" ${ARGN})
  string(REPLACE ";" "|" cmdq "${T_CMD}")
  set(extra)
  if(T_FAIL)
    list(APPEND extra -DEXPECT_FAIL=1)
  endif()
  if(T_MATCH)
    list(APPEND extra "-DMATCH=${T_MATCH}")
  endif()
  if(T_FILE)
    list(APPEND extra -DFILE=${T_FILE})
  endif()
  if(T_ABSENT)
    list(APPEND extra -DABSENT=${T_ABSENT})
  endif()
  add_test(NAME cli.table.${name} COMMAND ${CMAKE_COMMAND} "-DCMD=${cmdq}" ${extra} -P ${_run})
  set_tests_properties(cli.table.${name} PROPERTIES FIXTURES_REQUIRED table_demo LABELS unit)
endfunction()

dustcake_table_test(check_h5 CMD ${_cli} table check ${_tdir}/demo.h5 MATCH "OK, readable by dustcake_table \\(porous-aggregate-table 2.0.0")
dustcake_table_test(check_csv CMD ${_cli} table check ${_tdir}/demo.csv MATCH "OK")
dustcake_table_test(check_json CMD ${_cli} table check ${_tdir}/demo.h5 --json MATCH "\"valid\": true")
dustcake_table_test(check_bad_grid FAIL CMD ${_cli} table check ${CMAKE_CURRENT_SOURCE_DIR}/cli/data/bad_grid.csv
                    MATCH "strictly increasing")
dustcake_table_test(check_not_a_table FAIL CMD ${_cli} table check ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt
                    MATCH "schema")
dustcake_table_test(check_missing FAIL CMD ${_cli} table check ${_tdir}/nonexistent.h5 MATCH "cannot open")
dustcake_table_test(eval_text CMD ${_cli} table eval ${_tdir}/demo.h5 -q compressive_strength --phi 0.32
                    MATCH "compressive_strength\\(phi = 0.32\\) = 1000 Pa \\+- 100 Pa\n  d/dphi = [0-9.]+ Pa\n  rho = 640 kg m-3; inside")
# (model value 1000 Pa exactly at phi = 0.32; PCHIP between nodes is within 1e-7 of it; human output has 6 digits,
# the uncertainty 3; eval_rho_json keeps every digit)
dustcake_table_test(eval_rho_json CMD ${_cli} table eval ${_tdir}/demo.csv -q sound_speed --rho 0.64g/cm^3 --json
                    MATCH "\"unit\": \"m s-1\".*\"phi\": 0.3199999.*\"in_valid_range\": true")
dustcake_table_test(eval_above_grid CMD ${_cli} table eval ${_tdir}/demo.h5 -q compressive_strength --phi 0.7 --json
                    MATCH "\"value\": \"inf\".*\"in_grid\": false")
dustcake_table_test(eval_unknown_quantity FAIL CMD ${_cli} table eval ${_tdir}/demo.h5 -q viscosity --phi 0.2
                    MATCH "compressive_strength, tensile_strength")
dustcake_table_test(eval_bad_phi FAIL CMD ${_cli} table eval ${_tdir}/demo.h5 -q compressive_strength --phi -0.2 MATCH "phi")
dustcake_table_test(show CMD ${_cli} table show ${_tdir}/demo.h5 --plot ${_tdir}/demo_plot.svg
                    MATCH "fit sirono_geretshauser" FILE ${_tdir}/demo_plot.svg)
dustcake_table_test(show_quantity_plot CMD ${_cli} table show ${_tdir}/demo.csv --quantity bulk_modulus
                    --plot ${_tdir}/demo.bulk_modulus.svg FILE ${_tdir}/demo.bulk_modulus.svg)
# (without --plot, `table show` writes no file: cli.usage.show.no_file)
dustcake_table_test(miluphcuda CMD ${_cli} table miluphcuda ${_tdir}/demo.h5 --sml 1mm -o ${_tdir}/demo.cfg
                    FILE ${_tdir}/demo.cfg)
dustcake_table_test(consumer_h5 CMD $<TARGET_FILE:dustcake_example_consumer> ${_tdir}/demo.h5 MATCH "ok")
dustcake_table_test(consumer_csv CMD $<TARGET_FILE:dustcake_example_consumer> ${_tdir}/demo.csv MATCH "ok")
dustcake_table_test(consumer_bad FAIL CMD $<TARGET_FILE:dustcake_example_consumer>
                    ${CMAKE_CURRENT_SOURCE_DIR}/cli/data/bad_grid.csv MATCH "strictly increasing")

find_package(Python3 COMPONENTS Interpreter REQUIRED)
foreach(q compressive_strength sound_speed)
  add_test(NAME cli.table.eval_same_as_reader_${q}
           COMMAND ${CMAKE_COMMAND} -DCLI=${_cli} -DCONSUMER=$<TARGET_FILE:dustcake_example_consumer> -DPYTHON=${Python3_EXECUTABLE}
                   -DTABLE=${_tdir}/demo.h5 -DQ=${q} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/table_same_numbers.cmake)
  set_tests_properties(cli.table.eval_same_as_reader_${q} PROPERTIES FIXTURES_REQUIRED table_demo LABELS unit)
endforeach()

add_test(NAME cli.table.install_find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSOURCE=${CMAKE_SOURCE_DIR}
                 -DWORK=${CMAKE_BINARY_DIR}/test_install_consumer -DTABLE=${_tdir}/demo.h5
                 -DCC=${CMAKE_C_COMPILER} -DPKG_CONFIG=${PKG_CONFIG_EXECUTABLE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/table_install_consumer.cmake)
set_tests_properties(cli.table.install_find_package PROPERTIES FIXTURES_REQUIRED table_demo LABELS unit)

if(TARGET dustcake_fortran_example)
  dustcake_table_test(fortran_consumer CMD $<TARGET_FILE:dustcake_fortran_example> ${_tdir}/demo.h5 MATCH "phi =  0.30  Sigma = .*ok")
endif()

# h5py reads a table as docs/table-format.md shows (str attributes, the seal); skipped without h5py.
# -DDUSTCAKE_PYTHON=<a python with h5py> (e.g. a venv with `pip install h5py`) picks the interpreter.
find_package(Python3 COMPONENTS Interpreter QUIET)
set(DUSTCAKE_PYTHON "${Python3_EXECUTABLE}" CACHE FILEPATH "Python for the h5py test (skipped without h5py)")
if(DUSTCAKE_PYTHON)
  add_test(NAME cli.table.h5py_read COMMAND ${DUSTCAKE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/scripts/h5py_read.py ${_tdir}/demo.h5)
  set_tests_properties(cli.table.h5py_read PROPERTIES FIXTURES_REQUIRED table_demo LABELS unit SKIP_RETURN_CODE 77)
endif()
# Schema 2.x bound points (the demo's tensile strength above its "simulated" range is marked a lower bound).
dustcake_table_test(eval_lower_bound CMD ${_cli} table eval ${_tdir}/demo.h5 -q tensile_strength --phi 0.55 --json
                    MATCH "\"lower_bound\": true")
dustcake_table_test(eval_not_bound CMD ${_cli} table eval ${_tdir}/demo.h5 -q tensile_strength --phi 0.3 --json
                    MATCH "\"lower_bound\": false")
# The formerly shipped tables as they were written (schema 1.0.0, kept in tests/data/tables-1.0.0/ since the shipped
# tables were rebuilt): still read, checked by both readers, quantities under their 2.x names, the initial structure
# from /material preparation.
set(_shipped ${CMAKE_CURRENT_SOURCE_DIR}/data/tables-1.0.0)
foreach(m silica-pd08 ice-wada)
  dustcake_table_test(old_${m}_check CMD ${_cli} table check ${_shipped}/${m}/table.h5
                      MATCH "OK, readable by dustcake_table \\(porous-aggregate-table 1.0.0")
  dustcake_table_test(old_${m}_check_csv CMD ${_cli} table check ${_shipped}/${m}/table.csv MATCH "OK")
  dustcake_table_test(old_${m}_renamed CMD ${_cli} table eval ${_shipped}/${m}/table.h5 -q tensile_strength_isotropic
                      --phi 0.3 --json MATCH "\"unit\": \"Pa\".*\"in_valid_range\": true")
  dustcake_table_test(old_${m}_show CMD ${_cli} table show ${_shipped}/${m}/table.h5 --no-plot
                      MATCH "initial       rbd.*shear_strength_von_mises")
  dustcake_table_test(old_${m}_compare CMD ${_cli} table compare ${_shipped}/${m}/table.h5 --law kataoka2013,tatsuuma2023
                      --json MATCH "\"law\": \"kataoka2013\".*\"ratio\".*\"law\": \"tatsuuma2023\"")
  dustcake_table_test(old_${m}_compare_tensile CMD ${_cli} table compare ${_shipped}/${m}/table.h5 --law tatsuuma2019
                      --quantity tensile_strength_isotropic MATCH "compared with tensile_strength_isotropic.*ratio")
  dustcake_table_test(old_${m}_compare_absent FAIL CMD ${_cli} table compare ${_shipped}/${m}/table.h5 --law tatsuuma2019
                      MATCH "--quantity")
endforeach()
# The old shipped silica snippet's Sigma drops 8x at miluphcuda's plateau and its fit sits on its bound: refused, with
# the size of the jump; the ice fit (re-assessed against the file's own samples) is written.
dustcake_table_test(old_silica_miluphcuda_refused FAIL CMD ${_cli} table miluphcuda ${_shipped}/silica-pd08/table.h5
                    MATCH "degenerate.*phimax.*at its upper bound.*drops at miluphcuda's plateau.*ratio 0.128")
dustcake_table_test(old_silica_miluphcuda_forced CMD ${_cli} table miluphcuda ${_shipped}/silica-pd08/table.h5 --force
                    MATCH "WARNING \\(forced\\).*porsirono_pm")
dustcake_table_test(old_ice_miluphcuda CMD ${_cli} table miluphcuda ${_shipped}/ice-wada/table.h5
                    MATCH "Sigma rises there.*assessed now against the file's compressive_strength samples")
dustcake_table_test(compare_unknown_law FAIL CMD ${_cli} table compare ${_shipped}/ice-wada/table.h5 --law nolaw MATCH "kataoka2013")
# The shipped standard tables (tables/): neither model fits silica's whole range (both reasons named, and the hint);
# on a phi range the P-alpha snippet is written, says it is P-alpha and why, and what lies outside its range.
set(_cur ${CMAKE_SOURCE_DIR}/tables)
dustcake_table_test(silica_miluphcuda_both_refused FAIL CMD ${_cli} table miluphcuda ${_cur}/silica-pd08/table.h5
                    MATCH "sirono_geretshauser is degenerate.*no P-alpha snippet.*palpha_jutzi.*chi2/dof.*--miluphcuda-phi-range")
dustcake_table_test(silica_miluphcuda_palpha_range CMD ${_cli} table miluphcuda ${_cur}/silica-pd08/table.h5
                    --miluphcuda-phi-range 0.3:0.4
                    MATCH "P-alpha porosity model.*NOT REPRESENTED outside phi.*model: palpha.*type = 6;.*crushcurve_style = 0;")
dustcake_table_test(silica_miluphcuda_json CMD ${_cli} table miluphcuda ${_cur}/silica-pd08/table.h5
                    --miluphcuda-phi-range 0.3:0.4 -o ${_tdir}/silica_palpha.cfg --json
                    MATCH "\"model\": \"palpha\".*\"why\": .*\"palpha\": .*\"passes\": true.*\"crushcurve_style\": 0")
# Refused on the whole range, the refusal lists the 0.1-wide phi ranges whose snippet passes, each with its figures
# and the command that writes it: at least 0.3:0.4 (P-alpha style 0, docs/validation.md); nothing is written to -o; under
# --json one object, the error with the refusal's keys and passing_ranges.
dustcake_table_test(silica_miluphcuda_passing_ranges FAIL CMD ${_cli} table miluphcuda ${_cur}/silica-pd08/table.h5
                    -o ${_tdir}/silica_refused.cfg
                    MATCH "miluphcuda snippet not written.*phi ranges whose snippet passes \\([0-9]+ of 8 scanned, width 0.1, LO every 0.05.*phi 0.3:0.4: palpha \\(palpha_jutzi, crushcurve_style 0\\), chi2/dof = [0-9.]+, max \\|ln\\(Sigma_fit/Sigma_table\\)\\| = [0-9.]+ \\(a factor [0-9.]+, at phi = [0-9.]+\\): dustcake table miluphcuda [^ ]*/tables/silica-pd08/table.h5 --miluphcuda-phi-range 0.3:0.4 -o [^ ]*/silica_refused_phi0.3-0.4.cfg"
                    ABSENT ${_tdir}/silica_refused.cfg)
# (no unbalanced \\[ in MATCH: CMake would join the list elements after it, ABSENT, into the regex)
dustcake_table_test(silica_miluphcuda_passing_ranges_json FAIL CMD ${_cli} table miluphcuda ${_cur}/silica-pd08/table.h5
                    -o ${_tdir}/silica_refused_json.cfg --json
                    ABSENT ${_tdir}/silica_refused_json.cfg
                    MATCH "\"error\": \"miluphcuda snippet not written.*\"exit_code\": 1,.*\"written\": null,[^a-z]*\"refused\": true,.*\"passing_ranges\": ..*\"phi_range\": .[^0-9]*0.3,[^0-9]*0.4[^0-9]*.,[^a-z]*\"model\": \"palpha\",[^a-z]*\"crushcurve_style\": 0,.*\"command\": \"dustcake table miluphcuda [^\"]*/tables/silica-pd08/table.h5 --miluphcuda-phi-range 0.3:0.4 -o [^\"]*/silica_refused_json_phi0.3-0.4.cfg\".*\"passing_ranges_scan\": {[^}]*\"tried\": 8")
dustcake_table_test(miluphcuda_bad_range FAIL CMD ${_cli} table miluphcuda ${_cur}/silica-pd08/table.h5
                    --miluphcuda-phi-range 0.5:0.4 MATCH "invalid --miluphcuda-phi-range = 0.5:0.4.*LO:HI")
dustcake_table_test(miluphcuda_bad_model FAIL CMD ${_cli} table miluphcuda ${_cur}/silica-pd08/table.h5
                    --miluphcuda-model tillotson MATCH "invalid --miluphcuda-model = tillotson.*auto.*sirono or palpha")
dustcake_table_test(lab_miluphcuda_auto_sirono CMD ${_cli} table miluphcuda ${_cur}/silica-lab/table.h5
                    -o ${_tdir}/lab.cfg --json MATCH "\"model\": \"sirono\"")
