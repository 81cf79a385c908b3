# The CLI checks: gaitopt as a user runs it, the command layer (app/) behind it, with their helpers
# here (cli_check.cmake, the *_test.sh scripts, check_values.py and its data/). Each test works in
# its own directory work/NAME of this folder's build tree.
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)

# The CLI as a user runs it (the command layer, app/, through cli/main.cc): exit status, the one-line
# error, and no file left behind (cli_check.cmake), in its own empty directory work/NAME of the
# calling folder's build tree. Labelled slow unless named in the quick list at the end. A test that
# does work (not exit 2, not --help) with optimize, map, slopes, boundaries or run uses every core
# (--jobs 0 is their default; run has no --jobs) unless it says --jobs 1: PROCESSORS 2.
function(gaitopt_cli_test name expect_status expect_regex)
  gaitopt_test_dir(work ${name})
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} -DGAITOPT=$<TARGET_FILE:gaitopt> -DEXPECT_STATUS=${expect_status}
                   -DEXPECT_FILE=${GAITOPT_EXPECT_FILE} -DENV_PATH=${GAITOPT_ENV_PATH}
                   "-DEXPECT_REGEX=${expect_regex}" -DWORK_DIR=${work}
                   "-DARGS=${ARGN}" -P ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/cli_check.cmake)
  set(processors 1)
  set(subcommand "")
  if(ARGN)
    list(GET ARGN 0 subcommand)
  endif()
  string(REPLACE ";" " " args " ${ARGN} ")
  if(NOT expect_status STREQUAL "2" AND subcommand MATCHES "^(optimize|map|slopes|boundaries|run)$"
     AND NOT args MATCHES " --help " AND NOT args MATCHES " --jobs 1 ")
    set(processors 2)
  endif()
  set_tests_properties(cli.${name} PROPERTIES LABELS slow PROCESSORS ${processors})
endfunction()

set(ok --step 0.5 -o gait.json)
gaitopt_cli_test(speed_nan 2 "speed = nan" optimize --speed nan ${ok})
gaitopt_cli_test(speed_inf 2 "speed = inf" optimize --speed inf ${ok})
gaitopt_cli_test(speed_zero 2 "speed = 0" optimize --speed 0 ${ok})
gaitopt_cli_test(speed_negative 2 "speed = -1" optimize --speed -1 ${ok})
gaitopt_cli_test(speed_not_a_number 2 "speed" optimize --speed fast ${ok})
gaitopt_cli_test(step_too_long 2 "step = 2.5" optimize --speed 1 --step 2.5 -o gait.json)
gaitopt_cli_test(step_zero 2 "step = 0" optimize --speed 1 --step 0 -o gait.json)
gaitopt_cli_test(knots_one 2 "N = 1" optimize --speed 1 ${ok} --knots 1)
gaitopt_cli_test(knots_mixed 2 "N = 0" optimize --speed 1 ${ok} --knots 8,0,16)
gaitopt_cli_test(starts_zero 2 "starts = 0" optimize --speed 1 ${ok} --starts 0)
# Grids that repeat or are out of order, and a --max-knots below the finest grid with refinement
# asked for, are refused (docs/optimizing.md, "The answer and its error"), on every subcommand.
gaitopt_cli_test(knots_repeated 2 "^gaitopt: error: --knots: N = 8 repeats" optimize --speed 1 ${ok} --knots 8,8)
gaitopt_cli_test(knots_decreasing 2 "^gaitopt: error: --knots: N = 8 follows N = 16" optimize --speed 1 ${ok} --knots 16,8)
gaitopt_cli_test(max_knots_below_finest 2 "^gaitopt: error: --max-knots = 4 is below the finest grid of --knots, N = 32"
                 optimize --speed 1 ${ok} --max-knots 4)
gaitopt_cli_test(map_knots_decreasing 2 "--knots: N = 8 follows N = 16" map --speeds 0.5 --step-lengths 0.5 --knots 16,8 --out map)
gaitopt_cli_test(map_max_knots_below_finest 2 "--max-knots = 16 is below the finest grid of --knots, N = 32"
                 map --speeds 0.5 --step-lengths 0.5 --max-knots 16 --out map)
gaitopt_cli_test(run_knots_repeated 2 "--knots: N = 16 repeats" run --knots 8,16,16 --out out)
gaitopt_cli_test(slopes_knots_decreasing 2 "--knots: N = 8 follows N = 32" slopes --knots 32,8 --out s)
gaitopt_cli_test(force_max_negative 2 "force-max = -5" optimize --speed 1 ${ok} --force-max -5)
gaitopt_cli_test(min_stance_negative 2 "min-stance = -0.1" optimize --speed 1 ${ok} --min-stance -0.1)
gaitopt_cli_test(smoothing_speed_negative 2 "smoothing-speed = -1" optimize --speed 1 ${ok} --smoothing-speed -1)
gaitopt_cli_test(unknown_flag 2 "bogus" optimize --speed 1 ${ok} --bogus 3)
gaitopt_cli_test(missing_step 2 "step" optimize --speed 1 -o gait.json)
gaitopt_cli_test(no_subcommand 2 "A subcommand is required" )
gaitopt_cli_test(unknown_subcommand 2 "unknown subcommand 'frobnicate' .one of: optimize, simulate, render" frobnicate --speed 1)
gaitopt_cli_test(version 0 "^gaitopt [0-9]+[.][0-9]+[.][0-9]+ [(]git " --version)
gaitopt_cli_test(unwritable_output 2 "does not exist" optimize --speed 1 --step 0.5 -o missing/dir/gait.json)
gaitopt_cli_test(help 0 "--speed" optimize --help)
# optimize refines as the map does by default (issue 11), on every core.
gaitopt_cli_test(optimize_defaults 0 "--force-max FLOAT=100000 .*--refine FLOAT=2e-05 .*--max-knots INT=256 .*--jobs INT=0 .*--solver TEXT=auto " optimize --help)
set(GAITOPT_EXPECT_FILE gait.json)
# C at N = 6 on the end-refined grid: 0.0242311, as the multiple-shooting transcription of the
# same problem gives it from the walking-, running- and pendular-like starts with 2, 3 and 6
# segments (an independent NLP, agreeing to 1e-9); the optimal collisional gait at (0.5, 0.5), the
# walk, 0.019913 (docs/collisional.md).
gaitopt_cli_test(small_solve 0 "status +converged.*max violation +[0-9.]+e-(1[0-9]|[2-9][0-9])\n.*gait +walking .*cost C +0\\.02423[01] .*analytic optimum +0\\.019913 +\\(walking.*answer +C \\(finest grid\\) 0\\.02423[01] \\(no estimated error\\) +\\(\\+2\\.2e-01 relative"
                 optimize --speed 0.5 --step 0.5 --knots 6 --starts 1 -o gait.json)
set(GAITOPT_EXPECT_FILE "")
gaitopt_cli_test(infeasible_bound 3 "status +infeasible.*cost C +none" optimize --speed 0.5 --step 0.5 --knots 8 --starts 2 --force-max 0.5)
# --solver (issue 12): a name this build does not have is one line, exit 2, no file, on every
# subcommand that takes it.
gaitopt_cli_test(solver_unknown 2 "^gaitopt: error: --solver snopt: unknown solver" optimize --speed 0.5 ${ok} --solver snopt)
gaitopt_cli_test(map_solver_unknown 2 "--solver snopt: unknown solver" map --speeds 0.5 --step-lengths 0.5 --solver snopt --out map)
gaitopt_cli_test(run_solver_unknown 2 "--solver snopt: unknown solver" run --solver snopt --out out)
if(GAITOPT_HAVE_IPOPT)
  # The small solve above by IPOPT: the same C at N = 6 as SLSQP's (0.0242311), IPOPT's status
  # printed as the solver's.
  set(GAITOPT_EXPECT_FILE gait.json)
  gaitopt_cli_test(ipopt_small_solve 0 "status +converged +\\(ipopt: Solve.*cost C +0\\.02423[01] "
                   optimize --speed 0.5 --step 0.5 --knots 6 --starts 1 --solver ipopt -o gait.json)
  set(GAITOPT_EXPECT_FILE "")
  gaitopt_cli_test(ipopt_infeasible_bound 3 "status +infeasible.*cost C +none"
                   optimize --speed 0.5 --step 0.5 --knots 8 --starts 2 --force-max 0.5 --solver ipopt)
  # --ipopt-option: IPOPT's own options, checked against its registry before any work.
  gaitopt_cli_test(ipopt_option_unknown 2 "^gaitopt: error: --ipopt-option bogus=1: IPOPT has no option 'bogus'"
                   optimize --speed 0.5 ${ok} --solver ipopt --ipopt-option bogus=1)
  gaitopt_cli_test(ipopt_option_not_a_number 2 "--ipopt-option tol=abc: tol takes a number"
                   optimize --speed 0.5 ${ok} --solver ipopt --ipopt-option tol=abc)
  gaitopt_cli_test(ipopt_option_out_of_range 2 "--ipopt-option tol=-1: outside the range IPOPT allows for tol"
                   map --speeds 0.5 --step-lengths 0.5 --solver ipopt --ipopt-option tol=-1 --out map)
  gaitopt_cli_test(ipopt_option_bad_string 2 "--ipopt-option mu_strategy=fast: not one of the values"
                   run --solver ipopt --ipopt-option mu_strategy=fast --out out)
  gaitopt_cli_test(ipopt_option_no_value 2 "--ipopt-option max_iter: expected NAME=VALUE"
                   optimize --speed 0.5 ${ok} --solver ipopt --ipopt-option max_iter)
  gaitopt_cli_test(ipopt_option_without_ipopt 2 "--ipopt-option max_iter=2: needs --solver ipopt or auto"
                   optimize --speed 0.5 ${ok} --solver slsqp --ipopt-option max_iter=2)
  # An option that takes effect: two iterations are not enough, and SLSQP's fallback reaches
  # SLSQP's C at N = 6.
  gaitopt_cli_test(ipopt_option_max_iter 0 "status +converged +\\(slsqp: .*cost C +0\\.02423[01] "
                   optimize --speed 0.5 --step 0.5 --knots 6 --starts 1 --solver ipopt --ipopt-option max_iter=2)
  # Every IPOPT solve fails at one iteration and SLSQP takes over: the summary says so in a sentence
  # (the gait file's warnings too: tests/app/exit_codes_test.sh).
  gaitopt_cli_test(ipopt_fallback_said 0 "status +converged +\\(slsqp: .*\n  solver fallback +ipopt failed on 3 of its solves and SLSQP took over 2 \\(N = 6, 12\\), a grid's best among them; SLSQP's solve is reported"
                   optimize --speed 0.5 --step 0.5 --knots 6,12 --starts 1 --refine 0 --solver ipopt --ipopt-option max_iter=1)
  # A single default optimize finds the global optimum to 1e-4 near the pendular/impulsive boundary
  # and in the slow corner, within its own error bar (default_optimum_test.py). With IPOPT only:
  # without it, auto is SLSQP, which ends in impulsive running at (1.02, 1.5).
  gaitopt_test_dir(default_optimum_work default_optimum)
  add_test(NAME cli.default_optimum
           COMMAND ${GAITOPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/default_optimum_test.py $<TARGET_FILE:gaitopt>
                   ${default_optimum_work})
  set_tests_properties(cli.default_optimum PROPERTIES LABELS slow PROCESSORS 2)
  # A default map cut into pieces of 2 is as right as whole chains (map_pieces_test.py).
  gaitopt_test_dir(map_pieces_work map_pieces)
  add_test(NAME cli.map_pieces
           COMMAND ${GAITOPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/map_pieces_test.py $<TARGET_FILE:gaitopt>
                   ${map_pieces_work})
  set_tests_properties(cli.map_pieces PROPERTIES LABELS slow PROCESSORS 2)
else()
  gaitopt_cli_test(ipopt_missing 2 "--solver ipopt: this build has no IPOPT" optimize --speed 0.5 ${ok} --solver ipopt)
endif()

# The swing cost at a fixed D changes no cell of a map and is recorded and rechecked (swing_cost_test.py).
gaitopt_test_dir(swing_cost_work swing_cost)
add_test(NAME cli.swing_cost
         COMMAND ${GAITOPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/swing_cost_test.py $<TARGET_FILE:gaitopt>
                 ${swing_cost_work})
set_tests_properties(cli.swing_cost PROPERTIES LABELS slow PROCESSORS 2)
# Bad swing costs and free-step ranges: one line, exit 2.
gaitopt_cli_test(swing_cost_negative 2 "--swing-cost c = -1: must be finite and >= 0"
                 optimize --speed 0.5 ${ok} --swing-cost -1)
gaitopt_cli_test(swing_cost_exponent 2 "--swing-cost k = 0: must be finite and positive"
                 map --swing-cost 0.1,0 --out unused)
gaitopt_cli_test(swing_cost_three 2 "--swing-cost: At Most 2 required" slopes --swing-cost 1,2,3)
gaitopt_cli_test(free_step_with_step 2 "--free-step: the step length is what it finds; leave out --step"
                 collisional --speed 0.5 --step 0.5 --free-step --swing-cost 0.01)
gaitopt_cli_test(free_step_too_fast 2 "--speed = 5000: the arc-time solution needs V <= 1000"
                 collisional --speed 5000 --free-step --swing-cost 0.01)
gaitopt_cli_test(free_step_too_slow 2 "--free-step: no collisional gait at V = 0.001000 for any step in"
                 collisional --speed 0.001 --free-step --swing-cost 0.01)
gaitopt_cli_test(free_step_reversed 2 "--free-step: '1:0.5' must satisfy 0 < A < B < 2"
                 collisional --speed 0.5 --free-step 1:0.5 --swing-cost 0.01)

# Values against known answers with stated tolerances (tests/cli/check_values.py; the analytic side
# from docs/collisional.md evaluated independently in tests/analytic/collisional_ref.py).
set(check_values ${GAITOPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_values.py)

# simulate: a gait file made once by the CLI itself (${fixture_gait}, named in tests/CMakeLists.txt
# for figures/ too), then the bad inputs around it.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fixture)
add_test(NAME cli.make_fixture_gait
         COMMAND $<TARGET_FILE:gaitopt> optimize --speed 0.5 --step 0.5 --knots 8 --starts 1 -q -o ${fixture_gait})
set_tests_properties(cli.make_fixture_gait PROPERTIES FIXTURES_SETUP gait_file)
set(GAITOPT_EXPECT_FILE report.json)
# The fixture walk (0.5, 0.5), N = 8, m = 2: periodic to < 1e-8, MuJoCo's work within 1e-6 of the
# optimizer's (sim.h's agreements), the README's walking multipliers 1.53 / 1.19 / 0.84 (1.532 /
# 1.192 / 0.839 at this N), open-loop unstable, and no warning after the MuJoCo count.
gaitopt_cli_test(simulate_ok 0 "periodicity residual +[0-9.]+e-(09|1[0-9]) .*relative error [0-9.]+e-(0[7-9]|1[0-9])[)].*Floquet multipliers +1[+]0i, 1[.]53[0-9]*[+]0i, 1[.]19[0-9]*[+]0i, 0[.]8[34][0-9]*[+]0i.*stability +open-loop unstable: [^\n]* by 1[.]53[0-9]* per step.*MuJoCo warnings +0\n$"
                 simulate ${fixture_gait} --steps 2 -o report.json)
set(GAITOPT_EXPECT_FILE "")
gaitopt_cli_test(simulate_missing_model 2 "cannot load MJCF" simulate ${fixture_gait} --model /nonexistent/m.xml -o report.json)
gaitopt_cli_test(simulate_malformed_model 2 "malformed.xml: cannot load MJCF" simulate ${fixture_gait} --model ${data}/malformed.xml -o report.json)
gaitopt_cli_test(simulate_negative_steps 2 "steps = -3" simulate ${fixture_gait} --steps -3 -o report.json)
gaitopt_cli_test(simulate_bad_timestep 2 "timestep" simulate ${fixture_gait} --timestep 0 -o report.json)
gaitopt_cli_test(simulate_other_schema 2 "schema 'gaitopt.gait/0'" simulate ${data}/other_schema.json -o report.json)
gaitopt_cli_test(simulate_missing_field 2 "missing field 'speed'" simulate ${data}/missing_speed.json -o report.json)
gaitopt_cli_test(simulate_nan_field 2 "'speed' is not a number" simulate ${data}/nan_speed.json -o report.json)
gaitopt_cli_test(simulate_missing_gait 2 "cannot open gait file" simulate /nonexistent/gait.json -o report.json)
# A gait file whose cost (shown in the video) or label was edited is refused by simulate and render.
add_test(NAME cli.edited_gait_refused COMMAND ${check_values} edited_gait $<TARGET_FILE:gaitopt> ${fixture_gait}
                                              ${work}/edited_gait_refused)
set_tests_properties(cli.edited_gait_refused PROPERTIES FIXTURES_REQUIRED gait_file)
set_tests_properties(cli.simulate_ok cli.simulate_missing_model cli.simulate_malformed_model cli.simulate_negative_steps
                     cli.simulate_bad_timestep PROPERTIES FIXTURES_REQUIRED gait_file)
# The open-loop unstable walk (0.4, 0.7) replayed for 40 steps says where it leaves the orbit and the model.
set(unstable_gait ${CMAKE_CURRENT_BINARY_DIR}/fixture/unstable_walk.json)
add_test(NAME cli.make_fixture_unstable_gait
         COMMAND $<TARGET_FILE:gaitopt> optimize --speed 0.4 --step 0.7 --knots 8 --starts 1 -q -o ${unstable_gait})
set_tests_properties(cli.make_fixture_unstable_gait PROPERTIES FIXTURES_SETUP unstable_gait_file)
set(GAITOPT_EXPECT_FILE report.json)
gaitopt_cli_test(simulate_diverges 0 "stability +open-loop unstable: [^\n]* by 2[.][89][0-9]* per step.*warning: step [0-9]+: the touchdown state departs from the periodic orbit.*warning: step [0-9]+: the mass goes below the ground"
                 simulate ${unstable_gait} --steps 40 -o report.json)
set_tests_properties(cli.simulate_diverges PROPERTIES FIXTURES_REQUIRED unstable_gait_file)
gaitopt_cli_test(optimize_simulate 0 "gait +walking.*periodicity residual" optimize --speed 0.5 --step 0.5 --knots 8 --starts 1 --simulate --report report.json)
set(GAITOPT_EXPECT_FILE "")

# The map: analytic subcommands, bad ranges, and a kill-and-resume run.
add_test(NAME cli.collisional_keys COMMAND ${check_values} collisional $<TARGET_FILE:gaitopt>)
gaitopt_cli_test(collisional_bad_step 2 "step = 2" collisional --speed 0.7 --step 2)
gaitopt_cli_test(collisional_huge_speed 2 "--speed = 1e.308: the arc-time solution needs V <= 1000" collisional
                 --speed 1e308 --step 0.5)
# On a slope (issue 13): the slope's collisional gaits against the independent reference, and
# passive walking's speed at (D, G) = (0.5, -0.1), docs/collisional.md S18.
add_test(NAME cli.collisional_slope_reference
         COMMAND ${GAITOPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/collisional_slope_check.py $<TARGET_FILE:gaitopt>)
gaitopt_cli_test(collisional_slope_passive 0 "\"speed\": 0.5696" collisional --speed 0.5 --step 0.5 --slope -0.1)
gaitopt_cli_test(collisional_bad_slope 2 "--slope = 0.6: must lie in .-0.5, 0.5. radians" collisional --speed 0.5
                 --step 0.5 --slope 0.6)
# A map on a slope: labels against the slope's collisional map; the cells file names the slope,
# so a resume under another slope is refused.
gaitopt_cli_test(map_tiny_slope 0 "labels agree with the analytic map on 100.0%" map --slope -0.05 --speeds 0.7
                 --step-lengths 1.0 --curve-steps 1.0 --knots 6 --starts 1 --refine 0 --out ms --no-figures)
gaitopt_cli_test(boundaries_slope 0 "^step,walk_to_pendular" boundaries --slope 0.05 --step-lengths 0.6)
gaitopt_cli_test(optimize_bad_slope 2 "--slope = -0.7: must lie in .-0.5, 0.5. radians" optimize --speed 0.5 ${ok}
                 --slope -0.7)
gaitopt_cli_test(optimize_work_weights_one 2 "--work-weights: expected two numbers B1,B2, got 1" optimize --speed 0.5
                 ${ok} --work-weights 1)
gaitopt_cli_test(optimize_work_weights_negative 2 "--work-weights B2 = -1: must be finite and >= 0" optimize
                 --speed 0.5 ${ok} --work-weights 1,-1)
gaitopt_cli_test(boundaries_list 0 "step,walk_to_pendular,pendular_to_impulsive,walk_feasibility\n0.5,0.86[0-9]+,1.00[0-9]+,0.95[0-9]+\n1,0.43[0-9]+,"
                 boundaries --steps 0.5,1.0)
gaitopt_cli_test(map_stop_below_start 2 "--speeds: stop 0 is below start 1" map --speeds 1:0:5 --out m)
# A sweep's axis repeating a value (solved twice) or out of order is refused.
gaitopt_cli_test(map_repeated_speed 2 "--speeds: 0.5 is repeated; the values must be increasing" map
                 --speeds 0.5,0.5,0.6 --out m)
gaitopt_cli_test(map_decreasing_steps 2 "--step-lengths: 0.5 follows 1.0; the values must be increasing" map
                 --step-lengths 1.0,0.5 --out m)
gaitopt_cli_test(map_repeated_curve_step 2 "--curve-steps: 1.0 is repeated" map --curve-steps 0.5,1.0,1.0 --out m)
gaitopt_cli_test(map_repeated_range 2 "--speeds: 0.5 is repeated" map --speeds 0.5:0.5:3 --out m)
gaitopt_cli_test(run_repeated_map_step 2 "--map-steps: 0.5 is repeated" run --out r --map-steps 0.5,0.5)
gaitopt_cli_test(map_zero_cells 2 "zero cells" map --steps 0.5:1:0 --out m)
gaitopt_cli_test(map_not_a_number 2 "'fast' is not a finite number" map --speeds fast,1 --out m)
gaitopt_cli_test(map_piece_length_negative 2 "--piece-length = -1: must be >= 0" map --piece-length -1 --out m)
gaitopt_cli_test(map_bad_range_form 2 "not start:stop:count" map --speeds 0.1:1 --out m)
gaitopt_cli_test(map_step_out_of_range 2 "step 2.5 must lie in" map --steps 0.5,2.5 --out m)
gaitopt_cli_test(map_smoothing_not_finite 2 "smoothing = nan" map --smoothing nan --out m)
gaitopt_cli_test(map_bad_refine 2 "--refine = -1: must be in" map --refine -1 --out m)
gaitopt_cli_test(map_bad_max_knots 2 "--max-knots = 1: must be in" map --max-knots 1 --out m)
gaitopt_cli_test(map_bad_end_refinement 2 "--end-refinement = -1: must lie in 0..10" map --end-refinement -1 --out m)
gaitopt_cli_test(map_knots_below_end_refinement 2 "--knots = 4: must be at least 2 m = 6"
                 map --knots 4,8 --end-refinement 3 --out m)
# An end-refined gait (T11) through the whole path: solved, then replayed in MuJoCo on its grid.
set(GAITOPT_EXPECT_FILE report.json)
gaitopt_cli_test(optimize_end_refined_simulate 0 "gait +walking.*periodicity residual"
                 optimize --speed 0.5 --step 0.5 --knots 8 --starts 1 --end-refinement 2 --simulate --report report.json)
set(GAITOPT_EXPECT_FILE "")
# Refinement through the CLI: a tolerance never met adds grids up to --max-knots.
gaitopt_cli_test(optimize_refine 0 "N = 32 .finest."
                 optimize --speed 0.5 --step 0.5 --knots 4,8,16 --starts 1 --refine 1e-12 --max-knots 32)
gaitopt_cli_test(boundaries_bad 2 "count '0'" boundaries --steps 0.5:1:0 -o b.csv)
# --step-lengths is the name of the step-length lists (--steps, the old name, is still accepted).
gaitopt_cli_test(boundaries_step_lengths 0 "^step,walk_to_pendular,pendular_to_impulsive,walk_feasibility\n0.5,0.862[0-9]+,1.006[0-9]+,0.951[0-9]+\n$"
                 boundaries --step-lengths 0.5)
gaitopt_cli_test(map_step_lengths_checked 2 "step 2.5 must lie in" map --step-lengths 0.5,2.5 --out m)
# The installed program: `cmake --install` to a fresh prefix, run from there with its own data.
add_test(NAME cli.install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR}
                                  ${work}/install)
# gaitopt map under mpirun -np 2 and -np 3 against the threaded map, and a killed job resumed on
# another number of ranks (mpi_map_test.sh; skipped without MPI).
add_test(NAME cli.map_mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_map_test.sh $<TARGET_FILE:gaitopt>
                                      ${work}/map_mpi ${GAITOPT_HAVE_MPI})
set_tests_properties(cli.map_mpi PROPERTIES SKIP_RETURN_CODE 77)
# docs/slurm/map96.sbatch on a small grid, srun standing in as mpirun -np 2 (skipped without MPI).
add_test(NAME docs.slurm_script COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_script_test.sh $<TARGET_FILE:gaitopt>
                                        ${work}/slurm_script ${GAITOPT_HAVE_MPI})
set_tests_properties(docs.slurm_script PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME cli.map_resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/map_resume_test.sh $<TARGET_FILE:gaitopt>
                                          ${work}/map_resume)
# A 3 x 2 map with its figures: labels, costs, Fig. 4 data and summary.json against the reference,
# and the README's C_inf of the walk (0.5, 0.5) and the pendular run (0.7, 1.0).
add_test(NAME cli.map_tiny_with_figures
         COMMAND ${check_values} map $<TARGET_FILE:gaitopt> ${work}/map_tiny_with_figures)

# gaitopt slopes: three slopes at (0.5, 0.5) with Margaria's weights against the Python reference and
# S2a-S2c (check_values.py slopes), and its bad input (exit 2 before any solve).
add_test(NAME cli.slopes_small
         COMMAND ${check_values} slopes $<TARGET_FILE:gaitopt> ${work}/slopes_small)
gaitopt_cli_test(slopes_speed_without_step 2 "--speed and --step go together" slopes --speed 0.5 --out s)
gaitopt_cli_test(slopes_too_steep 2 "--slopes: G = 0.6 must satisfy .G. < 0.5 rad" slopes --slopes 0,0.6 --out s)
gaitopt_cli_test(slopes_bad_range 2 "--slopes: count '0' must be a whole number" slopes --slopes 0:0.1:0 --out s)
gaitopt_cli_test(slopes_one_weight 2 "--work-weights: expected two numbers B1,B2, got 1" slopes --work-weights 1
                 --out s)
gaitopt_cli_test(slopes_negative_weight 2 "--work-weights B2 = -1: must be finite and >= 0" slopes --work-weights
                 1,-1 --out s)
gaitopt_cli_test(slopes_bad_step 2 "step" slopes --speed 0.5 --step 2.5 --out s)
gaitopt_cli_test(slopes_unwritable 2 "cannot create output directory" slopes --out /proc/gaitopt-slopes)

# render: a short clip, and the bad inputs.
set(GAITOPT_EXPECT_FILE walk.png)
# One step of the walk at (0.5, 0.5) lasts 1 time unit: the default slow motion of 4 s per unit
# gives a 4 s video, 121 frames at 30 fps.
gaitopt_cli_test(render_ok 0 "walk.mp4: 121 frames, 320x240 at 30 fps, slow motion 4 s per time unit" render
                 ${fixture_gait} -o walk.mp4 --still walk.png --steps 1 --width 320 --height 240 --fps 30)
# --slowmo overrides: 2 s per unit, 61 frames.
set(GAITOPT_EXPECT_FILE walk.mp4)
gaitopt_cli_test(render_slowmo 0 "walk.mp4: 61 frames, 64x48 at 30 fps, slow motion 2 s per time unit" render
                 ${fixture_gait} -o walk.mp4 --steps 1 --width 64 --height 48 --slowmo 2)
# An output name that starts with '-' is a file for ffmpeg, not an option.
set(GAITOPT_EXPECT_FILE -report.mp4)
gaitopt_cli_test(render_dash_output 0 "-report.mp4: 9 frames" render ${fixture_gait} -o -report.mp4 --steps 1
                 --width 64 --height 48 --fps 2)
set(GAITOPT_EXPECT_FILE "")
gaitopt_cli_test(render_huge_size 2 "frame size 100000x100000 exceeds the largest frame 1280x720" render
                 ${fixture_gait} -o x.mp4 --width 100000 --height 100000)
gaitopt_cli_test(render_slowmo_negative 2 "slowmo = -1: must be finite and positive" render ${fixture_gait}
                 -o x.mp4 --slowmo -1)
set(GAITOPT_EXPECT_FILE "")
gaitopt_cli_test(render_bad_output 2 "does not exist" render ${fixture_gait} -o missing/dir/walk.mp4)
# render writes an MP4: another extension, or no name (-o "", <empty>: cli_check.cmake), is
# refused before any frame.
gaitopt_cli_test(render_png_output 2 "-o/--output x.png: render writes an MP4, the name must end in .mp4 .--still"
                 render ${fixture_gait} -o x.png)
gaitopt_cli_test(render_avi_output 2 "-o/--output x.avi: render writes an MP4, the name must end in .mp4"
                 render ${fixture_gait} -o x.avi)
gaitopt_cli_test(render_empty_output 2 "-o/--output is empty: render writes an MP4" render ${fixture_gait}
                 -o <empty>)
gaitopt_cli_test(render_bad_gait 2 "cannot open gait file" render /nonexistent/gait.json -o walk.mp4)
gaitopt_cli_test(render_other_schema 2 "schema" render ${data}/other_schema.json -o walk.mp4)
gaitopt_cli_test(render_odd_size 2 "must be even" render ${fixture_gait} -o walk.mp4 --width 321)
set(GAITOPT_ENV_PATH /nonexistent)
# ffmpeg missing is the environment's failure, not bad input: exit 1, nothing on stdout (the
# message, one line naming ffmpeg, and that no file is left: tests/app/exit_codes_test.sh).
gaitopt_cli_test(render_no_ffmpeg 1 "^$" render ${fixture_gait} -o walk.mp4)
set(GAITOPT_ENV_PATH "")
set_tests_properties(cli.render_ok cli.render_bad_output cli.render_odd_size cli.render_no_ffmpeg
                     cli.render_slowmo cli.render_dash_output cli.render_huge_size cli.render_slowmo_negative
                     PROPERTIES FIXTURES_REQUIRED gait_file)
# The rendered files as ffprobe reads them: the impulsive run's default video (>= 4 s, every
# stance on screen is tested in render_test), the still at --width x --height, odd output names.
set(impulsive_gait ${CMAKE_CURRENT_BINARY_DIR}/fixture/impulsive.json)
add_test(NAME cli.make_fixture_impulsive
         COMMAND $<TARGET_FILE:gaitopt> optimize --speed 1.5 --step 0.5 --knots 8 --starts 1 -q -o ${impulsive_gait})
set_tests_properties(cli.make_fixture_impulsive PROPERTIES FIXTURES_SETUP impulsive_gait)
add_test(NAME cli.render_files COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_files_test.sh $<TARGET_FILE:gaitopt>
                                       ${fixture_gait} ${impulsive_gait} ${work}/render_files)
set_tests_properties(cli.render_files PROPERTIES FIXTURES_REQUIRED "gait_file;impulsive_gait")
add_test(NAME cli.run_tiny_report COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_report_test.sh $<TARGET_FILE:gaitopt>
                                          ${work}/run_tiny_report ${GAITOPT_PYTHON})
# Below V ~ D/30 the closed-form walk is undefined: the solve still runs and says so.
gaitopt_cli_test(very_slow_speed 0 "analytic walking +none" optimize --speed 0.01 --step 0.5 --knots 8)
gaitopt_cli_test(speed_absurdly_small 2 "step period D/V above 1000" optimize --speed 1e-9 ${ok})

# A step period shorter than the minimum stance names the period and the stance, not --min-stance alone.
gaitopt_cli_test(speed_absurdly_large 2 "--speed = 1e\\+308 with step = 0.5 gives a step period D/V = 5e-309, not longer than the minimum stance time min-stance = 0.001"
                 optimize --speed 1e308 ${ok})
add_test(NAME cli.optimize_answer_warnings_failure_jobs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/optimize_cli_test.sh $<TARGET_FILE:gaitopt> ${GAITOPT_PYTHON}
                 ${work}/optimize_cli)

# The full synopsis (docs/commands.md), the README's tour ("Use") and every subcommand's --help: the
# same flags, the same defaults (the script finds docs/commands.md next to README.md).
add_test(NAME readme.synopsis COMMAND ${GAITOPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/readme_synopsis_test.py
                                      $<TARGET_FILE:gaitopt> ${PROJECT_SOURCE_DIR}/README.md)
# The figure scripts run without a shell: an output directory with a quote that starts with '-' works.
set(GAITOPT_EXPECT_FILE "-it's/fig3_map.png")
gaitopt_cli_test(map_figures_odd_directory 0 "wrote -it's/.fig3_map.png, fig4_costs.png"
                 map --speeds 0.5,1.5 --step-lengths 0.5 --curve-steps 0.5 --knots 6 --starts 1 --refine 0 --out "-it's")
set(GAITOPT_EXPECT_FILE "")

# A thread count past any machine is bad input, not an abort when threads cannot start.
gaitopt_cli_test(boundaries_too_many_jobs 2 "--jobs = 1000000: must lie in 0..1024" boundaries --jobs 1000000)
gaitopt_cli_test(optimize_too_many_jobs 2 "--jobs = 5000: must lie in 0..1024" optimize --speed 0.5 ${ok} --jobs 5000)
# run checks what its later stages read before the first: exit 2 at once, nothing written.
gaitopt_cli_test(run_odd_width 2 "frame size 641x480 must be even" run --out r --width 641)
gaitopt_cli_test(run_bad_map_speeds 2 "--map-speeds: 'x' is not a finite number" run --out r --map-speeds x)
gaitopt_cli_test(run_bad_fps 2 "--fps = 0: must be in .1, 240." run --out r --fps 0)

# The tiers (tests/CMakeLists.txt). The scripts above are slow; of the single commands, quick are a
# few bad inputs of each subcommand, --version and --help, one small solve by each solver, and a
# replay of the fixture gait (which makes the fixture first).
set_tests_properties(cli.make_fixture_unstable_gait cli.make_fixture_impulsive cli.collisional_slope_reference cli.install
                     cli.map_mpi docs.slurm_script cli.map_resume cli.map_tiny_with_figures cli.slopes_small
                     cli.render_files cli.run_tiny_report cli.optimize_answer_warnings_failure_jobs readme.synopsis
                     PROPERTIES LABELS slow)
set(_quick cli.version cli.help cli.optimize_defaults cli.no_subcommand cli.unknown_subcommand cli.speed_nan
    cli.knots_mixed cli.unwritable_output cli.small_solve cli.solver_unknown cli.make_fixture_gait cli.simulate_ok
    cli.simulate_missing_gait cli.simulate_other_schema cli.edited_gait_refused cli.collisional_keys
    cli.collisional_bad_slope cli.map_zero_cells cli.map_bad_range_form cli.boundaries_bad cli.slopes_too_steep
    cli.render_odd_size cli.render_no_ffmpeg cli.run_bad_fps cli.optimize_too_many_jobs cli.knots_repeated
    cli.knots_decreasing cli.max_knots_below_finest cli.map_knots_decreasing cli.run_knots_repeated)
if(GAITOPT_HAVE_IPOPT)
  list(APPEND _quick cli.ipopt_small_solve cli.ipopt_option_unknown cli.ipopt_fallback_said)
else()
  list(APPEND _quick cli.ipopt_missing)
endif()
set_tests_properties(${_quick} PROPERTIES LABELS quick)
# Several cores: the fixtures' and scripts' solves on every core (--jobs 0, the default), --jobs 2,
# `gaitopt run`, and mpirun with 2 and 3 ranks (this machine has 2 cores; ctest caps PROCESSORS at -j).
set_tests_properties(cli.make_fixture_gait cli.make_fixture_unstable_gait cli.make_fixture_impulsive cli.install
                     docs.slurm_script cli.map_resume cli.map_tiny_with_figures cli.slopes_small cli.render_files
                     cli.run_tiny_report cli.optimize_answer_warnings_failure_jobs PROPERTIES PROCESSORS 2)
set_tests_properties(cli.map_mpi PROPERTIES PROCESSORS 3)

# optimize --free-step against the analytic free step, the fixed steps and its readers (free_step_test.py).
gaitopt_test_dir(free_step_work free_step)
add_test(NAME cli.free_step
         COMMAND ${GAITOPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/free_step_test.py $<TARGET_FILE:gaitopt>
                 ${free_step_work})
set_tests_properties(cli.free_step PROPERTIES LABELS slow PROCESSORS 2)
# Bad free steps for optimize: one line, exit 2, nothing written.
gaitopt_cli_test(optimize_free_step_with_step 2 "--free-step: the step length is what it finds; leave out --step"
                 optimize --speed 0.5 --step 0.5 --free-step --swing-cost 0.01)
gaitopt_cli_test(optimize_free_step_reversed 2 "--free-step: '1.5:0.5' must satisfy 0 < A < B < 2"
                 optimize --speed 0.5 --free-step 1.5:0.5 --swing-cost 0.01)
gaitopt_cli_test(optimize_free_step_outside 2 "--free-step: '0.5:2.5' must satisfy 0 < A < B < 2"
                 optimize --speed 0.5 --free-step 0.5:2.5 --swing-cost 0.01)
gaitopt_cli_test(optimize_free_step_word 2 "--free-step"
                 optimize --speed 0.5 --free-step long --swing-cost 0.01)
gaitopt_cli_test(optimize_no_step 2 "--step: required .or --free-step." optimize --speed 0.5)

# gaitopt choose against the analytic free step, its gait changes, exponent, files and figure (choose_test.py).
gaitopt_test_dir(choose_work choose)
add_test(NAME cli.choose
         COMMAND ${GAITOPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/choose_test.py $<TARGET_FILE:gaitopt> ${choose_work})
set_tests_properties(cli.choose PROPERTIES LABELS slow PROCESSORS 2)
gaitopt_cli_test(choose_no_swing_cost 2 "--swing-cost is required" choose --out unused)
gaitopt_cli_test(choose_reversed 2 "--free-step: '1.5:0.5' must satisfy 0 < A < B < 2"
                 choose --swing-cost 0.01 --free-step 1.5:0.5 --out unused)
gaitopt_cli_test(choose_bad_speed 2 "--speed = -0.5: must be finite and positive"
                 choose --swing-cost 0.01 --speeds -0.5,0.5 --out unused)
gaitopt_cli_test(choose_speeds_out_of_order 2 "--speeds: 0.3 follows 1.5"
                 choose --swing-cost 0.01 --speeds 1.5,0.3 --out unused)

# The series tendon (docs/tendon.md): the zero-muscle-work gait at Srinivasan's case on both
# solvers, the replay's own muscle work, the rechecks, a stiff tendon on one grid (tendon_test.py).
gaitopt_test_dir(tendon_work tendon)
add_test(NAME cli.tendon COMMAND ${GAITOPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tendon_test.py $<TARGET_FILE:gaitopt>
                                 ${tendon_work})
set_tests_properties(cli.tendon PROPERTIES LABELS slow PROCESSORS 2)
# Bad stiffnesses: one line, exit 2, on every subcommand that takes one.
gaitopt_cli_test(tendon_zero 2 "--tendon-stiffness = 0: must be positive" optimize --speed 0.5 ${ok}
                 --tendon-stiffness 0)
gaitopt_cli_test(tendon_negative 2 "--tendon-stiffness = -3: must be positive" map --tendon-stiffness -3
                 --out unused)
gaitopt_cli_test(tendon_nan 2 "--tendon-stiffness = nan: must be positive" slopes --tendon-stiffness nan)
gaitopt_cli_test(tendon_word 2 "Could not convert: --tendon-stiffness = stiff" choose --swing-cost 0.01
                 --tendon-stiffness stiff)
gaitopt_cli_test(tendon_run_zero 2 "--tendon-stiffness = 0: must be positive" run --tendon-stiffness 0)
gaitopt_cli_test(run_tendon_gait_two 2 "--tendon-gait: expected V,D,k .or 0 for none., got 2 numbers" run
                 --tendon-gait 0.5,1 --out out)
gaitopt_cli_test(run_tendon_gait_stiffness 2 "--tendon-gait: --tendon-stiffness = -1: must be positive" run
                 --tendon-gait 0.39,1.38,-1 --out out)
