# render/: the video and the still, by OSMesa and ffmpeg.
gaitopt_gtest(render_test render_test.cc LIBS render)
