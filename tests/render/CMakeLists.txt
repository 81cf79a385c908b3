# render/: the video and the still, by OSMesa and ffmpeg. Its tests write distinct file names under
# the program's TEST_TMPDIR.
gaitopt_gtest(render_test render_test.cc LIBS render)
set(_quick FindOnPathTest.*:DefaultSlowmoTest.*:RenderTest.StillIsAPng:RenderTest.FailuresLeaveNoFileBehind)
set(_threaded RenderTest.TheStopFlagEndsTheVideoWithInterruptedAndNoFile:RenderTest.ThreadsGiveTheSameFramesInTheSameOrder)  # 3 threads
gaitopt_gtest_tests(render_test quick FILTER ${_quick})
gaitopt_gtest_tests(render_test slow PROCESSORS 2 FILTER ${_threaded})
gaitopt_gtest_tests(render_test slow FILTER -${_quick}:${_threaded})
