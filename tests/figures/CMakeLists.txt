# The figures: gaitopt plot (image size, bad input) and the layout rules of scripts/figure_layout.py
# (no legend on data, every text inside the figure, the flight on the time axis) on small data.
# After tests/cli/ (the fixture gait ${fixture_gait}, gaitopt_cli_test). Each test works under this
# folder's build tree: the fixtures' files in work/, each plot test in work/NAME.
set(figures_work ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${figures_work})
# An impulsive run on two grids: its stance is 1e-3 of a step of 1/3 (the zoomed time axis).
set(figures_impulsive_gait ${figures_work}/impulsive.json)
add_test(NAME figures.make_impulsive_gait
         COMMAND $<TARGET_FILE:gaitopt> optimize --speed 1.5 --step 0.5 --knots 8,16 --starts 1 -q -o ${figures_impulsive_gait})
set_tests_properties(figures.make_impulsive_gait PROPERTIES FIXTURES_SETUP figures_impulsive_gait)
# The map and slopes below are made afresh each run: a folder left by an earlier build (of other
# defaults) would be refused, or resumed instead of solved.
add_test(NAME figures.clean_work COMMAND ${CMAKE_COMMAND} -E rm -rf ${figures_work}/map ${figures_work}/slopes
                                          ${figures_work}/choose ${figures_work}/tendon_map)
set_tests_properties(figures.clean_work PROPERTIES FIXTURES_SETUP figures_clean)
# A 2 x 2 map with both Fig. 4 panels, without refinement (the figures need its CSV files, not accuracy).
add_test(NAME figures.make_tiny_map
         COMMAND $<TARGET_FILE:gaitopt> map --speeds 0.5,1.5 --steps 0.5,1.0 --curve-steps 0.5,1.0 --knots 6
                 --starts 1 --refine 0 --no-figures --out ${figures_work}/map)
set_tests_properties(figures.make_tiny_map PROPERTIES FIXTURES_SETUP tiny_map FIXTURES_REQUIRED figures_clean)

# gaitopt slopes at its two default points on three slopes, one coarse grid (Fig. 5 needs its files).
add_test(NAME figures.make_tiny_slopes
         COMMAND $<TARGET_FILE:gaitopt> slopes --slopes -0.2,0,0.2 --knots 6 --starts 1 --refine 0 --no-figures
                 --out ${figures_work}/slopes)
set_tests_properties(figures.make_tiny_slopes PROPERTIES FIXTURES_SETUP tiny_slopes FIXTURES_REQUIRED figures_clean)

# gaitopt choose at four speeds, one walking, pendular and impulsive each, on coarse grids (Fig. 6 needs its files).
add_test(NAME figures.make_tiny_choose
         COMMAND $<TARGET_FILE:gaitopt> choose --speeds 0.3,0.5,0.9,1.5 --swing-cost 0.01 --knots 8,16 --refine 0
                 --no-figures --out ${figures_work}/choose)
set_tests_properties(figures.make_tiny_choose PROPERTIES FIXTURES_SETUP tiny_choose FIXTURES_REQUIRED figures_clean)

# A tendon map (k = 10) at D = 1 with its Fig. 4 panel, for Fig. 7 and the tendon's Fig. 3 and 4.
add_test(NAME figures.make_tiny_tendon_map
         COMMAND $<TARGET_FILE:gaitopt> map --tendon-stiffness 10 --speeds 0.5,1.5 --steps 1.0 --curve-steps 1.0
                 --knots 6 --starts 1 --refine 0 --no-figures --out ${figures_work}/tendon_map)
set_tests_properties(figures.make_tiny_tendon_map PROPERTIES FIXTURES_SETUP tiny_tendon_map
                     FIXTURES_REQUIRED figures_clean LABELS slow PROCESSORS 2)

add_test(NAME figures.layout
         COMMAND ${GAITOPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_figures.py --scripts
                 ${PROJECT_SOURCE_DIR}/scripts --map ${figures_work}/map --gait ${fixture_gait} --gait ${figures_impulsive_gait}
                 --slopes ${figures_work}/slopes --choose ${figures_work}/choose --tendon-map ${figures_work}/tendon_map)
set_tests_properties(figures.layout PROPERTIES FIXTURES_REQUIRED
                     "tiny_map;figures_impulsive_gait;gait_file;tiny_slopes;tiny_choose;tiny_tendon_map")

function(gaitopt_plot_test name width height)
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} -DGAITOPT=$<TARGET_FILE:gaitopt> -DWORK_DIR=${figures_work}/${name}
                   -DOUTPUT=profile.png -DEXPECT_WIDTH=${width} -DEXPECT_HEIGHT=${height}
                   "-DEXPECT_REGEX=profile.png: impulsive_running at V = 1.5, D = 0.5; 2 grids \\(N = 8, 16\\); ${width}x${height} pixels"
                   "-DARGS=${ARGN}" -P ${CMAKE_CURRENT_SOURCE_DIR}/plot_check.cmake)
  set_tests_properties(cli.${name} PROPERTIES FIXTURES_REQUIRED figures_impulsive_gait LABELS slow)
endfunction()
gaitopt_plot_test(plot_default_size 1000 900 ${figures_impulsive_gait} -o profile.png)
gaitopt_plot_test(plot_size 640 480 ${figures_impulsive_gait} -o profile.png --width 640 --height 480)

gaitopt_cli_test(plot_missing_gait 2 "/nonexistent/gait.json: cannot open gait file" plot /nonexistent/gait.json -o p.png)
gaitopt_cli_test(plot_other_schema 2 "schema 'gaitopt.gait/0'" plot ${data}/other_schema.json -o p.png)
gaitopt_cli_test(plot_not_json 2 "malformed.xml" plot ${data}/malformed.xml -o p.png)
gaitopt_cli_test(plot_no_grid_solutions 2 "no converged grid in 'grid_solutions'" plot ${data}/no_grid_solutions.json -o p.png)
gaitopt_cli_test(plot_unwritable 2 "missing/dir/p.png: directory missing/dir does not exist"
                 plot ${fixture_gait} -o missing/dir/p.png)
gaitopt_cli_test(plot_output_directory 2 "the image name must end in .png, .svg or .pdf" plot ${fixture_gait} -o .)
gaitopt_cli_test(plot_bad_extension 2 "-o p.jpg: the image name must end in" plot ${fixture_gait} -o p.jpg)
gaitopt_cli_test(plot_bad_width 2 "--width = 50: must lie in 100..10000 pixels" plot ${fixture_gait} -o p.png --width 50)
gaitopt_cli_test(plot_huge_height 2 "--height = 100000: must lie in" plot ${fixture_gait} -o p.png --height 100000)
gaitopt_cli_test(plot_no_output 2 "output is required" plot ${fixture_gait})
set_tests_properties(cli.plot_unwritable cli.plot_output_directory cli.plot_bad_extension cli.plot_bad_width
                     cli.plot_huge_height cli.plot_no_output PROPERTIES FIXTURES_REQUIRED gait_file)

# The scripts' own interface: --help prints the usage and exits 0 (it once ended in a traceback).
foreach(script figures fig2_profiles fig5_slope fig6_choose fig7_tendon answer_error_figure)
  add_test(NAME figures.${script}_help COMMAND ${GAITOPT_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/${script}.py --help)
  set_tests_properties(figures.${script}_help PROPERTIES PASS_REGULAR_EXPRESSION "^usage: ${script}.py \\[-h\\]"
                       LABELS slow)
endforeach()

# The tiers: figures.fig2_profiles_help (the figure scripts' interface) and a bad plot input are
# quick, the rest slow. The map, slopes and the impulsive run's solves run on every core.
set_tests_properties(figures.clean_work figures.make_impulsive_gait figures.make_tiny_map figures.make_tiny_slopes
                     figures.layout PROPERTIES LABELS slow)
set_tests_properties(figures.make_impulsive_gait figures.make_tiny_map figures.make_tiny_slopes PROPERTIES PROCESSORS 2)
set_tests_properties(figures.fig2_profiles_help cli.plot_missing_gait cli.plot_bad_extension PROPERTIES LABELS quick)
