# transcription/: the single- and multiple-shooting transcriptions' derivatives and the interval
# Hessian, by finite differences (finite_differences.h here). No solver is needed: these are built
# with or without IPOPT. The starts they are evaluated at come from optimize/.
foreach(name gradient_test multiple_shooting_test interval_hessian_test free_step_test tendon_test)
  gaitopt_gtest(transcription_${name} ${name}.cc LIBS gaitopt_transcription gaitopt_optimize LABEL quick)
endforeach()
