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

// A shaded x range drawn behind a panel's series (a fault window).
struct Band {
    double x0, x1;
    std::string label;
};

struct Panel {
    std::string title, y_label;
    std::vector<Series> series;
    std::vector<Band> bands = {};
};

// Text for HTML, SVG or XML, in an element or a quoted attribute: < > & " ' escaped.
// Every plot escapes the titles, labels and names it is given.
std::string xml_escape(const std::string &s);

// Panels stacked vertically over a shared x axis.
std::string svg_line_panels(const std::string &title, const std::string &x_label, const std::vector<Panel> &panels);
std::string svg_histogram(const std::string &title, const std::string &x_label, const std::vector<double> &values,
                          int bins, double limit);

}  // namespace hil
