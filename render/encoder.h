// Private: frames piped to ffmpeg (started without a shell, from its argv), written to a temporary file that
// is renamed into place only when ffmpeg has finished cleanly.
#ifndef GAITOPT_RENDER_ENCODER_H_
#define GAITOPT_RENDER_ENCODER_H_

#include <sys/types.h>

#include <cstdio>
#include <string>
#include <vector>

namespace gaitopt::render {

class Encoder {
 public:
  // Starts ffmpeg reading raw RGB frames of width x height (bottom row first, as OpenGL reads
  // them) and writing `path`: H.264 yuv420p MP4 when `png` is false, one PNG otherwise.
  Encoder(const std::string& path, int width, int height, int fps, bool png);
  ~Encoder();  // without Finish(): stops ffmpeg and removes the temporary file
  Encoder(const Encoder&) = delete;
  Encoder& operator=(const Encoder&) = delete;

  void Write(const std::vector<unsigned char>& rgb);
  // Waits for ffmpeg and renames the result into place; throws if ffmpeg failed.
  void Finish();

 private:
  std::string path_, tmp_;
  size_t frame_bytes_;
  // Waits for ffmpeg to exit; its wait status, or -1.
  int Wait();

  FILE* pipe_ = nullptr;  // ffmpeg's stdin
  pid_t pid_ = -1;
  bool pending_ = false;  // tmp_ is registered for removal on SIGINT and SIGTERM
};

}  // namespace gaitopt::render

#endif  // GAITOPT_RENDER_ENCODER_H_
