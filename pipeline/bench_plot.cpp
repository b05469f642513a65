// The bench plot (pipeline/bench_report.h): frame time against frame number, one panel per
// configuration, each on its own time axis, bars stacked by the decoder's stages, p95 and median
// lines. Drawn with offline/preview's text, lines and PNG writer. No dissertation chapter.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "pipeline/bench_report.h"

namespace boneless::pipeline {

namespace {

using preview::Rgb;
using preview::RgbImage;

void fill_rect(RgbImage& im, int x0, int y0, int x1, int y1, Rgb c) {
  x0 = std::max(0, x0), y0 = std::max(0, y0), x1 = std::min(im.width, x1), y1 = std::min(im.height, y1);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const std::size_t i = 3 * (std::size_t(y) * std::size_t(im.width) + std::size_t(x));
      im.rgb[i] = c[0], im.rgb[i + 1] = c[1], im.rgb[i + 2] = c[2];
    }
}

// A round axis step (1, 2 or 5 times a power of ten) giving about `ticks` ticks up to `top`.
double nice_step(double top, int ticks) {
  const double raw = top / ticks;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

Rgb stage_colour(int stage) {
  static constexpr Rgb kColours[] = {{86, 180, 233},  {0, 158, 115}, {230, 159, 0}, {0, 114, 178},
                                     {204, 121, 167}, {150, 150, 150}, {120, 94, 240}};
  return kColours[std::clamp(stage, 0, kStageCount)];
}

RgbImage plot_bench(const BenchReport& r, int width, int panel_height) {
  BONELESS_ASSERT(width >= 400 && panel_height >= 120, "plot too small");
  const int n_panels = std::max<int>(1, int(r.configs.size()));
  const int header = 56, left = 70, right = 20, top_pad = 26, bottom_pad = 24;
  RgbImage im;
  im.width = width;
  im.height = header + n_panels * panel_height + 20;
  im.rgb.assign(std::size_t(im.width) * std::size_t(im.height) * 3, 255);
  const Rgb black{0, 0, 0}, grey{215, 215, 215}, red{220, 30, 30}, dark{40, 40, 40};

  std::string title = "BONELESS BENCH: " + std::to_string(r.end_frame - r.first_frame) + " FRAMES - " +
                      std::to_string(r.vertices) + " VERTICES - LOAD " + fmt("%.2f", r.machine.load_start[0]) + " TO " +
                      fmt("%.2f", r.machine.load_end[0]);
  preview::draw_text(im, 10, 8, title, black, 2);
  // Legend.
  int lx = 10;
  const int ly = 32;
  for (int s = 0; s <= kStageCount; ++s) {
    if (s == kStageCount && !r.render) break;
    const std::string name = s == kStageCount ? "render" : kStageNames[s];
    fill_rect(im, lx, ly, lx + 14, ly + 14, stage_colour(s));
    preview::draw_text(im, lx + 18, ly + 1, name, black, 2);
    lx += 18 + 12 * int(name.size()) + 16;
  }
  preview::draw_line(im, float(lx), ly + 7, float(lx + 24), ly + 7, red, 2);
  preview::draw_text(im, lx + 30, ly + 1, "P95", black, 2);
  lx += 30 + 36 + 16;
  preview::draw_line(im, float(lx), ly + 7, float(lx + 24), ly + 7, dark, 2);
  preview::draw_text(im, lx + 30, ly + 1, "MEDIAN", black, 2);

  for (int p = 0; p < int(r.configs.size()); ++p) {
    const BenchConfig& c = r.configs[p];
    const int y0 = header + p * panel_height;
    const int plot_top = y0 + top_pad, plot_bottom = y0 + panel_height - bottom_pad;
    const int plot_left = left, plot_right = width - right;
    // Each panel its own time axis (a baseline 10x slower must not flatten the decoder's bars): up
    // to its largest frame, but at most twice its p99 so one spike does not flatten the rest
    // (frames above are drawn to the top with a red tip).
    double top = 0;
    for (const BenchFrame& f : c.frames) top = std::max(top, f.ms.total + std::max(0.0, f.render_ms));
    const double p99 = c.decode_ms.p99 + std::max(0.0, c.render_ms.p99);
    if (p99 > 0) top = std::min(top, 2 * p99);
    if (!(top > 0)) top = 1;
    const double step = nice_step(top, 5);
    top = std::ceil(top / step) * step;
    const double ppm = double(plot_bottom - plot_top) / top;  // pixels per ms
    auto y_of = [&](double ms) { return float(plot_bottom - std::min(ms, top) * ppm); };
    // Grid and labels.
    for (double v = 0; v <= top + 1e-9; v += step) {
      const float y = y_of(v);
      preview::draw_line(im, float(plot_left), y, float(plot_right), y, grey, 1);
      preview::draw_text(im, 4, int(y) - 3, fmt(step < 1 ? "%.1f" : "%.0f", v), dark, 1);
    }
    preview::draw_text(im, 4, plot_top - 16, "MS", dark, 1);
    std::string name = c.method + " " + std::to_string(c.threads) + " THREAD" + (c.threads == 1 ? "" : "S") + ": MEDIAN " +
                       fmt("%.2f", c.decode_ms.median) + " P95 " + fmt("%.2f", c.decode_ms.p95) + " P99 " +
                       fmt("%.2f", c.decode_ms.p99) + " MAX " + fmt("%.2f", c.decode_ms.max) + " MS - FOLDS MAX " +
                       std::to_string(c.max_folds);
    preview::draw_text(im, plot_left, y0 + 6, name, black, 2);
    // Bars: each frame one column (or several frames per pixel column, each drawn over the last).
    const std::size_t n = c.frames.size();
    const double px_per_frame = n ? double(plot_right - plot_left) / double(n) : 1;
    for (std::size_t i = 0; i < n; ++i) {
      const BenchFrame& f = c.frames[i];
      const int x0 = plot_left + int(std::floor(double(i) * px_per_frame));
      const int x1 = std::max(x0 + 1, plot_left + int(std::floor(double(i + 1) * px_per_frame)) - (px_per_frame >= 4 ? 1 : 0));
      double base = 0;
      for (int s = 0; s <= kStageCount; ++s) {
        const double v = s == kStageCount ? std::max(0.0, f.render_ms) : stage_value(f.ms, s);
        if (v <= 0) continue;
        fill_rect(im, x0, int(std::lround(y_of(base + v))), x1, int(std::lround(y_of(base))), stage_colour(s));
        base += v;
      }
      if (base > top) fill_rect(im, x0, plot_top, x1, plot_top + 4, red);
    }
    // Median and p95 lines (of the decode time, plus the render's with --render).
    const double extra = r.render ? c.render_ms.median : 0;
    preview::draw_line(im, float(plot_left), y_of(c.decode_ms.median + extra), float(plot_right),
                       y_of(c.decode_ms.median + extra), dark, 2);
    const double p95 = c.decode_ms.p95 + (r.render ? c.render_ms.p95 : 0);
    preview::draw_line(im, float(plot_left), y_of(p95), float(plot_right), y_of(p95), red, 2);
    // Axes.
    preview::draw_line(im, float(plot_left), float(plot_top), float(plot_left), float(plot_bottom), black, 1);
    preview::draw_line(im, float(plot_left), float(plot_bottom), float(plot_right), float(plot_bottom), black, 1);
    if (n) {
      preview::draw_text(im, plot_left, plot_bottom + 6, "FRAME " + std::to_string(c.frames.front().clip_frame), dark, 1);
      const std::string last = "FRAME " + std::to_string(c.frames.back().clip_frame);
      preview::draw_text(im, plot_right - 6 * int(last.size()), plot_bottom + 6, last, dark, 1);
    }
  }
  return im;
}

}  // namespace boneless::pipeline
