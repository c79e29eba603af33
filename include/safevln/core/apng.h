// Animated PNG (APNG 1.0: acTL, fcTL, IDAT for the first frame, fdAT for the rest). Frames
// after the first store only the rectangle that changed since the previous frame (it replaces
// that rectangle of the previous canvas), which keeps an episode video of a mostly static map
// small.
#pragma once

#include <string>
#include <vector>

#include "safevln/core/image.h"

namespace safevln {

// Encodes RGB frames of one size, each shown `delay_ms`, looping forever. Aborts on an empty
// list or frames of different sizes.
std::string EncodeApng(const std::vector<ImageU8>& frames, int delay_ms);
// EncodeApng written atomically.
void WriteApng(const std::string& path, const std::vector<ImageU8>& frames, int delay_ms);

struct ApngInfo {
  int width = 0, height = 0;
  int declared_frames = 0;  // acTL num_frames (0 for a still PNG)
  struct Frame {
    int width = 0, height = 0, x = 0, y = 0;
    int delay_num = 0, delay_den = 0;
  };
  std::vector<Frame> frames;  // one per fcTL
};

// Reads the structure back: checks signature, CRCs, sequence numbers and that each frame's
// data inflates to exactly its scanlines. Throws InputError(`name`, "png", ...) otherwise.
ApngInfo ReadApngInfo(const std::string& bytes, const std::string& name);
// Decodes every frame into full canvases (the writer's rules: each frame's rectangle replaces
// that part of the previous canvas, no disposal), as RGB images. Throws InputError like
// ReadApngInfo.
std::vector<ImageU8> DecodeApngFrames(const std::string& bytes, const std::string& name);

}  // namespace safevln
