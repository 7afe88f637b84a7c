// SPDX-License-Identifier: MIT
// Minimal SVG charts for reports: axes with ticks, polylines, legend, histogram.
#include "plot.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace hil {

std::string xml_escape(const std::string &s) {
    std::string o;
    o.reserve(s.size());
    for (char ch : s) {
        switch (ch) {
        case '<': o += "&lt;"; break;
        case '>': o += "&gt;"; break;
        case '&': o += "&amp;"; break;
        case '"': o += "&quot;"; break;
        case '\'': o += "&#39;"; break;
        default: o += ch;
        }
    }
    return o;
}

namespace {
constexpr double kWidth = 900, kPanelHeight = 260, kLeft = 70, kRight = 20, kTop = 40, kGap = 50;

std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return b;
}

// "Nice" tick spacing for a range.
double tick_step(double span, int target = 6) {
    const double raw = span / target;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (raw <= m * mag) return m * mag;
    return 10 * mag;
}

struct Frame {
    double x0, x1, y0, y1;  // data range
    double px, py, pw, ph;  // pixel box
    double sx(double x) const { return px + (x - x0) / (x1 - x0) * pw; }
    double sy(double y) const { return py + ph - (y - y0) / (y1 - y0) * ph; }
};

void axes(std::ostringstream &o, const Frame &f, const std::string &title, const std::string &ylabel, bool xlabels) {
    o << "<rect x='" << f.px << "' y='" << f.py << "' width='" << f.pw << "' height='" << f.ph
      << "' fill='white' stroke='#888'/>\n";
    const double xs = tick_step(f.x1 - f.x0), ys = tick_step(f.y1 - f.y0, 5);
    for (double x = std::ceil(f.x0 / xs) * xs; x <= f.x1 + 1e-12; x += xs) {
        o << "<line x1='" << f.sx(x) << "' y1='" << f.py << "' x2='" << f.sx(x) << "' y2='" << f.py + f.ph
          << "' stroke='#eee'/>\n";
        if (xlabels)
            o << "<text x='" << f.sx(x) << "' y='" << f.py + f.ph + 16 << "' font-size='12' text-anchor='middle'>"
              << num(x) << "</text>\n";
    }
    for (double y = std::ceil(f.y0 / ys) * ys; y <= f.y1 + 1e-12; y += ys) {
        o << "<line x1='" << f.px << "' y1='" << f.sy(y) << "' x2='" << f.px + f.pw << "' y2='" << f.sy(y)
          << "' stroke='#eee'/>\n<text x='" << f.px - 6 << "' y='" << f.sy(y) + 4
          << "' font-size='12' text-anchor='end'>" << num(std::fabs(y) < 1e-12 ? 0 : y) << "</text>\n";
    }
    o << "<text x='" << f.px << "' y='" << f.py - 8 << "' font-size='14' font-weight='bold'>" << xml_escape(title) << "</text>\n";
    o << "<text transform='translate(" << 16 << "," << f.py + f.ph / 2 << ") rotate(-90)' font-size='12' "
      << "text-anchor='middle'>" << xml_escape(ylabel) << "</text>\n";
}
}  // namespace

namespace {
// A polyline vertex "x,y " in pixels to 0.1 px: finer than any screen, a tenth the digits.
void vertex(std::ostringstream &o, double x, double y) {
    char b[64];
    char *p = std::to_chars(b, b + 30, x, std::chars_format::fixed, 1).ptr;
    *p++ = ',';
    p = std::to_chars(p, b + 62, y, std::chars_format::fixed, 1).ptr;
    *p++ = ' ';
    o.write(b, p - b);
}
}  // namespace

std::string svg_line_panels(const std::string &title, const std::string &x_label, const std::vector<Panel> &panels) {
    const double height = kTop + panels.size() * (kPanelHeight + kGap) + 10;
    std::ostringstream o;
    o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << kWidth << "' height='" << height
      << "' font-family='sans-serif'>\n<rect width='100%' height='100%' fill='#fafafa'/>\n";
    o << "<text x='" << kLeft << "' y='22' font-size='16'>" << xml_escape(title) << "</text>\n";
    double x0 = INFINITY, x1 = -INFINITY;
    for (const auto &p : panels)
        for (const auto &s : p.series)
            for (double x : s.x) { x0 = std::min(x0, x); x1 = std::max(x1, x); }
    if (!(x1 > x0)) { x0 = 0; x1 = 1; }
    for (size_t i = 0; i < panels.size(); ++i) {
        const Panel &p = panels[i];
        double y0 = INFINITY, y1 = -INFINITY;
        for (const auto &s : p.series)
            for (double y : s.y) if (std::isfinite(y)) { y0 = std::min(y0, y); y1 = std::max(y1, y); }
        if (!(y1 > y0)) { y0 -= 1; y1 += 1; }
        const double pad = 0.06 * (y1 - y0);
        Frame f{x0, x1, y0 - pad, y1 + pad, kLeft, kTop + i * (kPanelHeight + kGap) + 20, kWidth - kLeft - kRight, kPanelHeight};
        axes(o, f, p.title, p.y_label, true);
        for (const Band &b : p.bands) {
            const double bx0 = f.sx(std::max(b.x0, x0)), bx1 = f.sx(std::min(b.x1, x1));
            o << "<rect x='" << bx0 << "' y='" << f.py << "' width='" << std::max(1.0, bx1 - bx0) << "' height='" << f.ph
              << "' fill='#cc3311' fill-opacity='0.12'><title>" << xml_escape(b.label) << "</title></rect>\n<text x='" << bx0 + 2
              << "' y='" << f.py + f.ph - 4 << "' font-size='10' fill='#cc3311'>" << xml_escape(b.label) << "</text>\n";
        }
        double lx = f.px + 10;
        for (const auto &s : p.series) {
            o << "<polyline fill='none' stroke='" << s.color << "' stroke-width='1.5'"
              << (s.dashed ? " stroke-dasharray='6,4'" : "") << " points='";
            // Decimate to at most ~2 points per pixel column.
            const size_t n = s.x.size(), stride = std::max<size_t>(1, n / 1800);
            for (size_t k = 0; k < n; k += stride) vertex(o, f.sx(s.x[k]), f.sy(s.y[k]));
            o << "'/>\n<rect x='" << lx << "' y='" << f.py + 8 << "' width='14' height='3' fill='" << s.color
              << "'/><text x='" << lx + 18 << "' y='" << f.py + 14 << "' font-size='12'>" << xml_escape(s.name) << "</text>\n";
            lx += 34 + 7.5 * static_cast<double>(s.name.size());
        }
    }
    o << "<text x='" << kLeft + (kWidth - kLeft - kRight) / 2 << "' y='" << height - 6
      << "' font-size='12' text-anchor='middle'>" << xml_escape(x_label) << "</text>\n</svg>\n";
    return o.str();
}

std::string svg_histogram(const std::string &title, const std::string &x_label, const std::vector<double> &values,
                          int bins, double limit) {
    std::ostringstream o;
    const double height = kTop + kPanelHeight + 60;
    o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << kWidth << "' height='" << height
      << "' font-family='sans-serif'>\n<rect width='100%' height='100%' fill='#fafafa'/>\n";
    double lo = 0, hi = limit;
    for (double v : values) hi = std::max(hi, v);
    std::vector<int> count(static_cast<size_t>(bins), 0);
    for (double v : values) {
        int b = static_cast<int>((v - lo) / (hi - lo) * bins);
        count[static_cast<size_t>(std::clamp(b, 0, bins - 1))]++;
    }
    const int top = std::max(1, *std::max_element(count.begin(), count.end()));
    Frame f{lo, hi, 0, top * 1.1, kLeft, kTop, kWidth - kLeft - kRight, kPanelHeight};
    axes(o, f, title, "periods", true);
    for (int b = 0; b < bins; ++b) {
        const double xa = f.sx(lo + (hi - lo) * b / bins), xb = f.sx(lo + (hi - lo) * (b + 1) / bins);
        o << "<rect x='" << xa << "' y='" << f.sy(count[static_cast<size_t>(b)]) << "' width='" << std::max(1.0, xb - xa - 1)
          << "' height='" << f.sy(0) - f.sy(count[static_cast<size_t>(b)]) << "' fill='#4477aa'/>\n";
    }
    o << "<line x1='" << f.sx(limit) << "' y1='" << f.py << "' x2='" << f.sx(limit) << "' y2='" << f.py + f.ph
      << "' stroke='#cc3311' stroke-width='2' stroke-dasharray='6,4'/><text x='" << f.sx(limit) - 4 << "' y='"
      << f.py + 14 << "' font-size='12' text-anchor='end' fill='#cc3311'>deadline</text>\n";
    o << "<text x='" << kLeft + (kWidth - kLeft - kRight) / 2 << "' y='" << height - 10
      << "' font-size='12' text-anchor='middle'>" << xml_escape(x_label) << "</text>\n</svg>\n";
    return o.str();
}

namespace {
// The viridis scale at t in [0, 1], from five of its stops.
std::string scale_colour(double t) {
    static const double stops[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
    t = std::clamp(t, 0.0, 1.0) * 4;
    const int k = std::min(3, static_cast<int>(t));
    const double f = t - k;
    char b[8];
    std::snprintf(b, sizeof b, "#%02x%02x%02x", static_cast<int>(std::lround(stops[k][0] + f * (stops[k + 1][0] - stops[k][0]))),
                  static_cast<int>(std::lround(stops[k][1] + f * (stops[k + 1][1] - stops[k][1]))),
                  static_cast<int>(std::lround(stops[k][2] + f * (stops[k + 1][2] - stops[k][2]))));
    return b;
}
}  // namespace

std::string svg_heat_map(const HeatMap &m) {
    constexpr double kSide = 560, kBarX = kLeft + kSide + 30, kBarW = 18;
    const double height = kTop + kSide + 70;
    std::ostringstream o;
    o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << kWidth << "' height='" << height
      << "' font-family='sans-serif'>\n<rect width='100%' height='100%' fill='#fafafa'/>\n";
    double lo = INFINITY, hi = -INFINITY;
    for (double v : m.cells)
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    if (!(hi > lo)) hi = lo + 1;
    const Frame f{m.x0, m.x1, m.y0, m.y1, kLeft, kTop, kSide, kSide};
    axes(o, f, m.title, m.y_label, true);
    const double cw = kSide / static_cast<double>(std::max<size_t>(1, m.nx)), ch = kSide / static_cast<double>(std::max<size_t>(1, m.ny));
    for (size_t j = 0; j < m.ny; ++j)
        for (size_t i = 0; i < m.nx && j * m.nx + i < m.cells.size(); ++i) {
            const double v = m.cells[j * m.nx + i];
            o << "<rect x='" << num(f.px + i * cw) << "' y='" << num(f.py + kSide - (j + 1) * ch) << "' width='" << num(cw + 0.5)
              << "' height='" << num(ch + 0.5) << "' fill='" << (std::isfinite(v) ? scale_colour((v - lo) / (hi - lo)) : "#bbbbbb")
              << "'/>\n";
        }
    o << "<rect x='" << f.px << "' y='" << f.py << "' width='" << f.pw << "' height='" << f.ph << "' fill='none' stroke='#888'/>\n";
    if (!m.boundary.empty()) {
        o << "<path fill='none' stroke='#ffffff' stroke-width='2.5' d='";
        for (const auto &s : m.boundary) o << "M" << num(f.sx(s.xa)) << " " << num(f.sy(s.ya)) << "L" << num(f.sx(s.xb)) << " " << num(f.sy(s.yb));
        o << "'/>\n<path fill='none' stroke='#cc3311' stroke-width='1.5' stroke-dasharray='5,3' d='";
        for (const auto &s : m.boundary) o << "M" << num(f.sx(s.xa)) << " " << num(f.sy(s.ya)) << "L" << num(f.sx(s.xb)) << " " << num(f.sy(s.yb));
        o << "'/>\n";
    }
    for (const auto &p : m.marks)
        o << "<circle cx='" << num(f.sx(p.x)) << "' cy='" << num(f.sy(p.y)) << "' r='" << (p.highlighted ? 7 : 3.5) << "' fill='"
          << (p.filled ? "#ffffff" : "none") << "' stroke='" << (p.highlighted ? "#cc3311" : "#222222") << "' stroke-width='"
          << (p.highlighted ? 2.5 : 1) << "'><title>" << xml_escape(p.tip) << "</title></circle>\n";
    // The colour bar, its ends labelled; then what the boundary and the marks mean.
    for (int k = 0; k < 50; ++k)
        o << "<rect x='" << kBarX << "' y='" << num(f.py + kSide - (k + 1) * kSide / 50) << "' width='" << kBarW << "' height='"
          << num(kSide / 50 + 0.5) << "' fill='" << scale_colour((k + 0.5) / 50) << "'/>\n";
    o << "<text x='" << kBarX + kBarW + 6 << "' y='" << f.py + 10 << "' font-size='12'>" << num(hi) << "</text>\n<text x='"
      << kBarX + kBarW + 6 << "' y='" << f.py + kSide << "' font-size='12'>" << num(lo) << "</text>\n<text transform='translate("
      << kBarX + kBarW + 60 << "," << f.py + kSide / 2 << ") rotate(-90)' font-size='12' text-anchor='middle'>" << xml_escape(m.value_label)
      << "</text>\n";
    o << "<text x='" << kLeft << "' y='" << height - 10 << "' font-size='12'>" << xml_escape(m.boundary_label) << "</text>\n";
    o << "<text x='" << kLeft + kSide / 2 << "' y='" << kTop + kSide + 34 << "' font-size='12' text-anchor='middle'>" << xml_escape(m.x_label)
      << "</text>\n</svg>\n";
    return o.str();
}

}  // namespace hil
