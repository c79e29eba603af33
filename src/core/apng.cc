#include "safevln/core/apng.h"

#include <algorithm>

#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/png_chunks.h"

namespace safevln {
namespace {

struct Rect {
  int x = 0, y = 0, w = 0, h = 0;
};

// Smallest rectangle holding every pixel where `a` and `b` differ; 1 x 1 when none does
// (APNG frames cannot be empty).
Rect ChangedRect(const ImageU8& a, const ImageU8& b) {
  int x0 = a.width, y0 = a.height, x1 = -1, y1 = -1;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      if (std::equal(&a.at(x, y), &a.at(x, y) + 3, &b.at(x, y))) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x);
      y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  if (x1 < 0) return {0, 0, 1, 1};
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

std::string FrameControl(uint32_t sequence, const Rect& r, int delay_ms) {
  std::string d;
  AppendBigEndian32(&d, sequence);
  AppendBigEndian32(&d, r.w);
  AppendBigEndian32(&d, r.h);
  AppendBigEndian32(&d, r.x);
  AppendBigEndian32(&d, r.y);
  d.push_back(static_cast<char>((delay_ms >> 8) & 255));  // delay = delay_ms / 1000 s
  d.push_back(static_cast<char>(delay_ms & 255));
  d.push_back(static_cast<char>(1000 >> 8));
  d.push_back(static_cast<char>(1000 & 255));
  d.push_back(0);  // dispose: none
  d.push_back(0);  // blend: source
  return d;
}

int ReadU16(const std::string& s, size_t at) {
  return (static_cast<uint8_t>(s[at]) << 8) | static_cast<uint8_t>(s[at + 1]);
}

// Undoes the scanline filters (types 0-4) of an 8-bit RGB rectangle.
ImageU8 Unfilter(const std::string& raw, int w, int h, const std::string& name) {
  const size_t row = static_cast<size_t>(w) * 3;
  if (raw.size() != (row + 1) * h) ThrowInput(name, "png", "frame data of the wrong size");
  ImageU8 img(w, h, 3);
  for (int y = 0; y < h; ++y) {
    const uint8_t filter = static_cast<uint8_t>(raw[y * (row + 1)]);
    if (filter > 4) ThrowInput(name, "png", "unknown scanline filter");
    for (size_t i = 0; i < row; ++i) {
      const int a = i >= 3 ? img.data[y * row + i - 3] : 0;
      const int b = y > 0 ? img.data[(y - 1) * row + i] : 0;
      const int c = y > 0 && i >= 3 ? img.data[(y - 1) * row + i - 3] : 0;
      const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
      const int predictor[5] = {0, a, b, (a + b) / 2,
                                pa <= pb && pa <= pc ? a : (pb <= pc ? b : c)};
      img.data[y * row + i] = static_cast<uint8_t>(
          static_cast<uint8_t>(raw[y * (row + 1) + 1 + i]) + predictor[filter]);
    }
  }
  return img;
}

struct ParsedFrame {
  ApngInfo::Frame control;
  std::string compressed;
};

struct ParsedApng {
  ApngInfo info;
  std::vector<ParsedFrame> frames;
};

ParsedApng Parse(const std::string& bytes, const std::string& name) {
  const std::vector<PngChunk> chunks = ParsePngChunks(bytes, name);
  if (chunks.empty() || chunks[0].type != "IHDR" || chunks[0].data.size() != 13) {
    ThrowInput(name, "png", "IHDR is not the first chunk");
  }
  ParsedApng out;
  out.info.width = static_cast<int>(ReadBigEndian32(chunks[0].data, 0));
  out.info.height = static_cast<int>(ReadBigEndian32(chunks[0].data, 4));
  if (chunks[0].data[8] != 8 || chunks[0].data[9] != 2) {
    ThrowInput(name, "png", "only 8-bit RGB is read");
  }
  uint32_t next_sequence = 0;
  for (const PngChunk& c : chunks) {
    if (c.type == "acTL" && c.data.size() == 8) {
      out.info.declared_frames = static_cast<int>(ReadBigEndian32(c.data, 0));
    } else if (c.type == "fcTL") {
      if (c.data.size() != 26) ThrowInput(name, "png", "fcTL of the wrong size");
      if (ReadBigEndian32(c.data, 0) != next_sequence++) ThrowInput(name, "png", "sequence gap");
      ApngInfo::Frame f;
      f.width = static_cast<int>(ReadBigEndian32(c.data, 4));
      f.height = static_cast<int>(ReadBigEndian32(c.data, 8));
      f.x = static_cast<int>(ReadBigEndian32(c.data, 12));
      f.y = static_cast<int>(ReadBigEndian32(c.data, 16));
      f.delay_num = ReadU16(c.data, 20);
      f.delay_den = ReadU16(c.data, 22);
      if (f.width < 1 || f.height < 1 || f.x + f.width > out.info.width ||
          f.y + f.height > out.info.height) {
        ThrowInput(name, "png", "frame outside the image");
      }
      out.frames.push_back({f, ""});
    } else if (c.type == "IDAT" || c.type == "fdAT") {
      std::string payload = c.data;
      if (c.type == "fdAT") {
        if (c.data.size() < 4 || ReadBigEndian32(c.data, 0) != next_sequence++) {
          ThrowInput(name, "png", "sequence gap");
        }
        payload = c.data.substr(4);
      }
      if (out.frames.empty()) {
        if (c.type == "fdAT") ThrowInput(name, "png", "fdAT before any fcTL");
        out.frames.push_back({{out.info.width, out.info.height, 0, 0, 0, 0}, ""});  // still
      }
      out.frames.back().compressed += payload;
    }
  }
  for (const ParsedFrame& f : out.frames) out.info.frames.push_back(f.control);
  return out;
}

}  // namespace

std::string EncodeApng(const std::vector<ImageU8>& frames, int delay_ms) {
  SAFEVLN_CHECK(!frames.empty() && delay_ms >= 0 && delay_ms < 65536);
  const int w = frames[0].width, h = frames[0].height;
  std::string ihdr;
  AppendBigEndian32(&ihdr, w);
  AppendBigEndian32(&ihdr, h);
  ihdr += std::string{8, 2, 0, 0, 0};  // 8-bit RGB
  std::string png(kPngSignature, 8);
  AppendPngChunk(&png, "IHDR", ihdr);
  std::string actl;
  AppendBigEndian32(&actl, static_cast<uint32_t>(frames.size()));
  AppendBigEndian32(&actl, 0);  // loop forever
  AppendPngChunk(&png, "acTL", actl);
  uint32_t sequence = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const ImageU8& f = frames[i];
    SAFEVLN_CHECK(f.width == w && f.height == h && f.channels == 3);
    const Rect r = i == 0 ? Rect{0, 0, w, h} : ChangedRect(frames[i - 1], f);
    AppendPngChunk(&png, "fcTL", FrameControl(sequence++, r, delay_ms));
    const std::string data = CompressScanlines(&f.at(r.x, r.y), r.w, r.h, 3, w * 3);
    if (i == 0) {
      AppendPngChunk(&png, "IDAT", data);
    } else {
      std::string fdat;
      AppendBigEndian32(&fdat, sequence++);
      AppendPngChunk(&png, "fdAT", fdat + data);
    }
  }
  AppendPngChunk(&png, "IEND", "");
  return png;
}

void WriteApng(const std::string& path, const std::vector<ImageU8>& frames, int delay_ms) {
  WriteFileAtomic(path, EncodeApng(frames, delay_ms));
}

ApngInfo ReadApngInfo(const std::string& bytes, const std::string& name) {
  const ParsedApng p = Parse(bytes, name);
  for (const ParsedFrame& f : p.frames) {
    Unfilter(Inflate(f.compressed, name), f.control.width, f.control.height, name);
  }
  return p.info;
}

std::vector<ImageU8> DecodeApngFrames(const std::string& bytes, const std::string& name) {
  const ParsedApng p = Parse(bytes, name);
  std::vector<ImageU8> out;
  ImageU8 canvas(p.info.width, p.info.height, 3, 0);
  for (const ParsedFrame& f : p.frames) {
    const ImageU8 part =
        Unfilter(Inflate(f.compressed, name), f.control.width, f.control.height, name);
    for (int y = 0; y < part.height; ++y) {
      std::copy_n(&part.at(0, y), part.width * 3, &canvas.at(f.control.x, f.control.y + y));
    }
    out.push_back(canvas);
  }
  return out;
}

}  // namespace safevln
