// SPDX-License-Identifier: MIT
// Plots as self-contained SVG: line charts and histograms, no dependencies.
#pragma once
#include <string>
#include <vector>

namespace hil {

struct Series {
    std::string name;
    std::string color;
    std::vector<double> x, y;
    bool dashed = false;
};

struct Panel {
    std::string title, y_label;
    std::vector<Series> series;
};

// Panels stacked vertically over a shared x axis.
std::string svg_line_panels(const std::string &title, const std::string &x_label, const std::vector<Panel> &panels);
std::string svg_histogram(const std::string &title, const std::string &x_label, const std::vector<double> &values,
                          int bins, double limit);

}  // namespace hil
