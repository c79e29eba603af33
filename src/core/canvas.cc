#include "safevln/core/canvas.h"

#include <stb/stb_easy_font.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/png_chunks.h"

namespace safevln {
namespace {

std::string Hex(Rgb c) {
  char buf[8];
  std::snprintf(buf, sizeof(buf), "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f", v);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string StyleAttributes(const ShapeStyle& style) {
  std::string s = " fill=\"" + (style.fill ? Hex(*style.fill) : std::string("none")) + "\"";
  if (style.stroke) {
    s += " stroke=\"" + Hex(*style.stroke) + "\" stroke-width=\"" + Num(style.stroke_px) + "\"";
  }
  return s;
}

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (char ch : text) {
    switch (ch) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += (static_cast<unsigned char>(ch) < 32 ? ' ' : ch);
    }
  }
  return out;
}

std::string PointsAttribute(const std::vector<Point2>& points) {
  std::string s;
  for (const Point2& p : points) s += (s.empty() ? "" : " ") + Num(p.x) + "," + Num(p.y);
  return s;
}

// pHYs: pixels per metre on both axes, unit metre.
std::string PhysData(double dpi) {
  std::string data;
  const uint32_t per_metre = static_cast<uint32_t>(std::lround(dpi / 0.0254));
  AppendBigEndian32(&data, per_metre);
  AppendBigEndian32(&data, per_metre);
  data.push_back(1);
  return data;
}

}  // namespace

Canvas::Canvas(int width, int height, Rgb background, bool with_svg)
    : raster_(std::max(1, width), std::max(1, height), 3), with_svg_(with_svg) {
  for (size_t i = 0; i < raster_.data.size(); i += 3) {
    raster_.data[i] = background.r;
    raster_.data[i + 1] = background.g;
    raster_.data[i + 2] = background.b;
  }
  AppendSvg("<rect x=\"0\" y=\"0\" width=\"" + std::to_string(raster_.width) + "\" height=\"" +
            std::to_string(raster_.height) + "\" fill=\"" + Hex(background) + "\"/>\n");
}

void Canvas::AppendSvg(const std::string& element) {
  if (with_svg_) svg_body_ += element;
}

void Canvas::SetClip(int x, int y, int w, int h) {
  ClearClip();
  clip_x0_ = std::max(0, x), clip_y0_ = std::max(0, y);
  clip_x1_ = std::min(raster_.width, x + w), clip_y1_ = std::min(raster_.height, y + h);
  clipped_ = true;
  const std::string id = "clip" + std::to_string(num_clips_++);
  AppendSvg("<clipPath id=\"" + id + "\"><rect x=\"" + std::to_string(x) + "\" y=\"" +
            std::to_string(y) + "\" width=\"" + std::to_string(w) + "\" height=\"" +
            std::to_string(h) + "\"/></clipPath>\n<g clip-path=\"url(#" + id + ")\">\n");
}

void Canvas::ClearClip() {
  if (!clipped_) return;
  clipped_ = false;
  AppendSvg("</g>\n");
}

void Canvas::Put(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= raster_.width || y >= raster_.height) return;
  if (clipped_ && (x < clip_x0_ || y < clip_y0_ || x >= clip_x1_ || y >= clip_y1_)) return;
  uint8_t* px = &raster_.at(x, y);
  px[0] = c.r;
  px[1] = c.g;
  px[2] = c.b;
}

void Canvas::FillDisc(double cx, double cy, double r, Rgb c) {
  for (int y = static_cast<int>(std::floor(cy - r)); y <= static_cast<int>(std::ceil(cy + r));
       ++y) {
    for (int x = static_cast<int>(std::floor(cx - r)); x <= static_cast<int>(std::ceil(cx + r));
         ++x) {
      if (std::hypot(x + 0.5 - cx, y + 0.5 - cy) <= r) Put(x, y, c);
    }
  }
}

void Canvas::StrokeSegment(Point2 a, Point2 b, Rgb c, double width_px) {
  // Pixels whose centre lies within width/2 of the segment.
  const double h = std::max(0.5, 0.5 * width_px);
  const int x0 = static_cast<int>(std::floor(std::min(a.x, b.x) - h));
  const int x1 = static_cast<int>(std::ceil(std::max(a.x, b.x) + h));
  const int y0 = static_cast<int>(std::floor(std::min(a.y, b.y) - h));
  const int y1 = static_cast<int>(std::ceil(std::max(a.y, b.y) + h));
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  for (int y = std::max(0, y0); y <= std::min(raster_.height - 1, y1); ++y) {
    for (int x = std::max(0, x0); x <= std::min(raster_.width - 1, x1); ++x) {
      const double px = x + 0.5, py = y + 0.5;
      const double t =
          len2 > 0 ? std::clamp(((px - a.x) * dx + (py - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
      if (std::hypot(px - a.x - t * dx, py - a.y - t * dy) <= h) Put(x, y, c);
    }
  }
}

void Canvas::FillPolygon(const std::vector<Point2>& points, Rgb c) {
  if (points.size() < 3) return;
  double ylo = points[0].y, yhi = points[0].y;
  for (const Point2& p : points) ylo = std::min(ylo, p.y), yhi = std::max(yhi, p.y);
  for (int y = std::max(0, static_cast<int>(std::floor(ylo)));
       y <= std::min(raster_.height - 1, static_cast<int>(std::ceil(yhi))); ++y) {
    const double py = y + 0.5;
    std::vector<double> xs;  // even-odd crossings of the scanline through pixel centres
    for (size_t i = 0; i < points.size(); ++i) {
      const Point2& p = points[i];
      const Point2& q = points[(i + 1) % points.size()];
      if ((p.y <= py) != (q.y <= py)) xs.push_back(p.x + (py - p.y) / (q.y - p.y) * (q.x - p.x));
    }
    std::sort(xs.begin(), xs.end());
    for (size_t k = 0; k + 1 < xs.size(); k += 2) {
      for (int x = static_cast<int>(std::ceil(xs[k] - 0.5)); x + 0.5 <= xs[k + 1]; ++x) {
        Put(x, y, c);
      }
    }
  }
}

void Canvas::Image(int x, int y, const ImageU8& image, int scale) {
  SAFEVLN_CHECK(scale >= 1 && (image.channels == 1 || image.channels == 3));
  ImageU8 rgb(image.width * scale, image.height * scale, 3);
  for (int v = 0; v < rgb.height; ++v) {
    for (int u = 0; u < rgb.width; ++u) {
      for (int k = 0; k < 3; ++k) {
        rgb.at(u, v, k) = image.at(u / scale, v / scale, image.channels == 1 ? 0 : k);
      }
    }
  }
  for (int v = 0; v < rgb.height; ++v) {
    for (int u = 0; u < rgb.width; ++u) {
      Put(x + u, y + v, {rgb.at(u, v, 0), rgb.at(u, v, 1), rgb.at(u, v, 2)});
    }
  }
  if (!with_svg_) return;  // skip encoding the PNG
  AppendSvg("<image x=\"" + std::to_string(x) + "\" y=\"" + std::to_string(y) + "\" width=\"" +
            std::to_string(rgb.width) + "\" height=\"" + std::to_string(rgb.height) +
            "\" style=\"image-rendering:pixelated\" href=\"data:image/png;base64," +
            Base64(EncodePng(image)) + "\"/>\n");
}

void Canvas::Line(Point2 a, Point2 b, Rgb colour, double width_px) {
  Polyline({a, b}, colour, width_px);
}

void Canvas::Polyline(const std::vector<Point2>& points, Rgb colour, double width_px,
                      double dash_px) {
  if (points.size() < 2) return;
  double phase = 0;  // distance along the line, for dashes
  for (size_t i = 1; i < points.size(); ++i) {
    const Point2 a = points[i - 1], b = points[i];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    if (dash_px <= 0 || len == 0) {
      StrokeSegment(a, b, colour, width_px);
    } else {
      for (double s = 0; s < len;) {
        const double in_period = std::fmod(phase + s, 2 * dash_px);
        const double run =
            std::min(len - s, (in_period < dash_px ? dash_px : 2 * dash_px) - in_period);
        if (in_period < dash_px) {
          StrokeSegment({a.x + (b.x - a.x) * s / len, a.y + (b.y - a.y) * s / len},
                        {a.x + (b.x - a.x) * (s + run) / len, a.y + (b.y - a.y) * (s + run) / len},
                        colour, width_px);
        }
        s += run;
      }
    }
    phase += len;
  }
  AppendSvg("<polyline points=\"" + PointsAttribute(points) + "\" fill=\"none\" stroke=\"" +
            Hex(colour) + "\" stroke-width=\"" + Num(width_px) +
            "\" stroke-linejoin=\"round\" stroke-linecap=\"round\"" +
            (dash_px > 0 ? " stroke-dasharray=\"" + Num(dash_px) + "\"" : std::string()) + "/>\n");
}

void Canvas::Circle(Point2 centre, double radius_px, const ShapeStyle& style) {
  if (style.fill) FillDisc(centre.x, centre.y, radius_px, *style.fill);
  if (style.stroke) {
    const int n = std::max(12, static_cast<int>(std::ceil(radius_px)));
    for (int i = 0; i < n; ++i) {
      const double a0 = 2 * M_PI * i / n, a1 = 2 * M_PI * (i + 1) / n;
      StrokeSegment({centre.x + radius_px * std::cos(a0), centre.y + radius_px * std::sin(a0)},
                    {centre.x + radius_px * std::cos(a1), centre.y + radius_px * std::sin(a1)},
                    *style.stroke, style.stroke_px);
    }
  }
  AppendSvg("<circle cx=\"" + Num(centre.x) + "\" cy=\"" + Num(centre.y) + "\" r=\"" +
            Num(radius_px) + "\"" + StyleAttributes(style) + "/>\n");
}

void Canvas::Rect(double x, double y, double w, double h, const ShapeStyle& style) {
  const std::vector<Point2> corners = {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}};
  if (style.fill) FillPolygon(corners, *style.fill);
  if (style.stroke) {
    for (size_t i = 0; i < 4; ++i) {
      StrokeSegment(corners[i], corners[(i + 1) % 4], *style.stroke, style.stroke_px);
    }
  }
  AppendSvg("<rect x=\"" + Num(x) + "\" y=\"" + Num(y) + "\" width=\"" + Num(w) + "\" height=\"" +
            Num(h) + "\"" + StyleAttributes(style) + "/>\n");
}

void Canvas::Polygon(const std::vector<Point2>& points, const ShapeStyle& style) {
  if (style.fill) FillPolygon(points, *style.fill);
  if (style.stroke) {
    for (size_t i = 0; i < points.size(); ++i) {
      StrokeSegment(points[i], points[(i + 1) % points.size()], *style.stroke, style.stroke_px);
    }
  }
  AppendSvg("<polygon points=\"" + PointsAttribute(points) + "\"" + StyleAttributes(style) +
            "/>\n");
}

int Canvas::TextWidth(const std::string& text, int size) {
  std::string copy = text;
  return stb_easy_font_width(copy.data()) * size;
}

void Canvas::Text(double x, double y, const std::string& text, Rgb colour, int size,
                  TextAnchor anchor) {
  const int w = TextWidth(text, size);
  const double left = anchor == TextAnchor::kStart    ? x
                      : anchor == TextAnchor::kMiddle ? x - 0.5 * w
                                                      : x - w;
  std::string copy = text;
  std::vector<float> buffer(100 * (text.size() + 1));  // up to ~270 bytes per character
  const int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, buffer.data(),
                                        static_cast<int>(buffer.size() * sizeof(float)));
  const float* v = buffer.data();
  for (int q = 0; q < quads; ++q) {
    const float* c = v + q * 16;  // 4 vertices x (x, y, z, colour)
    const int qx0 = static_cast<int>(std::lround(left + c[0] * size));
    const int qy0 = static_cast<int>(std::lround(y + c[1] * size));
    const int qx1 = static_cast<int>(std::lround(left + c[8] * size));
    const int qy1 = static_cast<int>(std::lround(y + c[9] * size));
    for (int py = qy0; py < qy1; ++py) {
      for (int px = qx0; px < qx1; ++px) Put(px, py, colour);
    }
  }
  const char* svg_anchor = anchor == TextAnchor::kStart    ? "start"
                           : anchor == TextAnchor::kMiddle ? "middle"
                                                           : "end";
  AppendSvg("<text x=\"" + Num(x) + "\" y=\"" + Num(y + 7.5 * size) + "\" font-size=\"" +
            Num(10.0 * size) + "\" font-family=\"monospace\" text-anchor=\"" + svg_anchor +
            "\" fill=\"" + Hex(colour) + "\">" + XmlEscape(text) + "</text>\n");
}

std::string Canvas::Svg(double dpi) const {
  SAFEVLN_CHECK(with_svg_ && !clipped_);
  const std::string w = std::to_string(raster_.width), h = std::to_string(raster_.height);
  const std::string size = dpi > 0 ? " width=\"" + Num(raster_.width / dpi) + "in\" height=\"" +
                                         Num(raster_.height / dpi) + "in\""
                                   : " width=\"" + w + "\" height=\"" + h + "\"";
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\"" +
         size + " viewBox=\"0 0 " + w + " " + h + "\">\n" + svg_body_ + "</svg>\n";
}

FigureFormat ResolveFigureFormat(const std::string& path, const std::string& format,
                                 const std::string& flag) {
  const bool svg_ext = path.size() >= 4 && path.compare(path.size() - 4, 4, ".svg") == 0;
  if (format.empty()) return svg_ext ? FigureFormat::kSvg : FigureFormat::kPng;
  if (format != "png" && format != "svg")
    ThrowInput("", flag, "expected png or svg, got " + format);
  const FigureFormat f = format == "svg" ? FigureFormat::kSvg : FigureFormat::kPng;
  const bool png_ext = path.size() >= 4 && path.compare(path.size() - 4, 4, ".png") == 0;
  if ((f == FigureFormat::kPng && svg_ext) || (f == FigureFormat::kSvg && png_ext)) {
    ThrowInput(path, flag, format + " does not match the file's extension");
  }
  return f;
}

void WriteFigure(const std::string& path, const Canvas& canvas, FigureFormat format, double dpi) {
  WriteFileAtomic(path,
                  format == FigureFormat::kSvg ? canvas.Svg(dpi) : EncodePng(canvas.raster(), dpi));
}

std::string EncodePng(const ImageU8& img, double dpi) {
  SAFEVLN_CHECK(img.width > 0 && img.height > 0 && img.channels >= 1 && img.channels <= 4);
  std::string ihdr;
  AppendBigEndian32(&ihdr, static_cast<uint32_t>(img.width));
  AppendBigEndian32(&ihdr, static_cast<uint32_t>(img.height));
  static const char kColourType[5] = {0, 0, 4, 2, 6};  // grey, grey+alpha, RGB, RGBA
  ihdr += std::string{8, kColourType[img.channels], 0, 0, 0};
  std::string png(kPngSignature, 8);
  AppendPngChunk(&png, "IHDR", ihdr);
  if (dpi > 0) AppendPngChunk(&png, "pHYs", PhysData(dpi));
  AppendPngChunk(&png, "IDAT",
                 CompressScanlines(img.data.data(), img.width, img.height, img.channels,
                                   img.width * img.channels));
  AppendPngChunk(&png, "IEND", "");
  return png;
}

std::string Base64(const std::string& bytes) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t v = static_cast<uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<uint8_t>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<uint8_t>(bytes[i + 2]);
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back(i + 2 < bytes.size() ? kAlphabet[v & 63] : '=');
  }
  return out;
}

}  // namespace safevln
