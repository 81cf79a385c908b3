# Off-screen rendering (OSMesa + MuJoCo's renderer) and video encoding (ffmpeg, run as a program):
# the GL context, the scene, the overlay, the video and the still.
# libmujoco resolves OpenGL at run time, so OSMesa is linked explicitly.
find_library(OSMESA_LIBRARY NAMES OSMesa REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
add_library(render encoder.cc gl_context.cc scene.cc overlay.cc video.cc still.cc)
target_include_directories(render PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${OSMESA_INCLUDE_DIR})
target_link_libraries(render PUBLIC sim PRIVATE gaitopt_util mujoco::mujoco ${OSMESA_LIBRARY} gaitopt_warnings)
