// A figure drawn once and written as PNG or SVG: every drawing call paints into an RGB raster
// and appends the same shape as an SVG element, so both outputs show the same picture (SVG
// keeps lines and text as vectors; raster backgrounds are embedded as PNG). Coordinates are
// pixels, x right, y down, (0, 0) the top-left corner. Text uses stb_easy_font in the raster
// (glyphs about 6 x 7 px at size 1, scaled by whole numbers) and a monospace font in SVG.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "safevln/core/image.h"

namespace safevln {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
};

struct ShapeStyle {
  std::optional<Rgb> fill;
  std::optional<Rgb> stroke;
  double stroke_px = 1.0;
};

enum class TextAnchor { kStart, kMiddle, kEnd };

struct Point2 {
  double x = 0, y = 0;
};

class Canvas {
 public:
  // `with_svg` = false keeps only the raster (video frames: no SVG text is built).
  Canvas(int width, int height, Rgb background = {255, 255, 255}, bool with_svg = true);

  int width() const { return raster_.width; }
  int height() const { return raster_.height; }
  const ImageU8& raster() const { return raster_; }

  // `image` (grey or RGB) with its top-left corner at (x, y), each pixel `scale` x `scale`.
  void Image(int x, int y, const ImageU8& image, int scale = 1);
  void Line(Point2 a, Point2 b, Rgb colour, double width_px = 1.0);
  // Dashed: dash_px on, dash_px off (0 = solid).
  void Polyline(const std::vector<Point2>& points, Rgb colour, double width_px = 1.0,
                double dash_px = 0.0);
  void Circle(Point2 centre, double radius_px, const ShapeStyle& style);
  void Rect(double x, double y, double w, double h, const ShapeStyle& style);
  void Polygon(const std::vector<Point2>& points, const ShapeStyle& style);
  // Text whose top edge is at y; `size` scales the 1x font (about 6 px advance, 7 px caps).
  void Text(double x, double y, const std::string& text, Rgb colour, int size = 1,
            TextAnchor anchor = TextAnchor::kStart);
  static int TextWidth(const std::string& text, int size = 1);
  // Later drawing stays inside this rectangle until ClearClip (one clip at a time).
  void SetClip(int x, int y, int w, int h);
  void ClearClip();
  static int TextHeight(int size = 1) { return 10 * size; }

  // The SVG document (aborts for a raster-only canvas); `dpi` > 0 gives it a physical size (width
  // in inches = pixels / dpi).
  std::string Svg(double dpi = 0.0) const;

 private:
  void Put(int x, int y, Rgb c);
  void FillDisc(double cx, double cy, double r, Rgb c);
  void StrokeSegment(Point2 a, Point2 b, Rgb c, double width_px);
  void FillPolygon(const std::vector<Point2>& points, Rgb c);

  void AppendSvg(const std::string& element);

  ImageU8 raster_;
  bool with_svg_ = true;
  int clip_x0_ = 0, clip_y0_ = 0, clip_x1_ = 0, clip_y1_ = 0;  // [x0, x1) x [y0, y1)
  bool clipped_ = false;
  int num_clips_ = 0;
  std::string svg_body_;
};

enum class FigureFormat { kPng, kSvg };

// "png" or "svg"; "" = by the extension of `path` (.svg is SVG, anything else PNG). Throws
// InputError naming `flag` for another format or an extension that contradicts it.
FigureFormat ResolveFigureFormat(const std::string& path, const std::string& format,
                                 const std::string& flag);
// Writes the canvas atomically; a PNG records `dpi` (pHYs chunk) when > 0.
void WriteFigure(const std::string& path, const Canvas& canvas, FigureFormat format,
                 double dpi = 0.0);

// PNG bytes of `img` (grey/RGB/RGBA), with a pHYs chunk for `dpi` > 0.
std::string EncodePng(const ImageU8& img, double dpi = 0.0);
// Standard base64 with padding.
std::string Base64(const std::string& bytes);

}  // namespace safevln
