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

// A value over a plane (hil tune's two parameters): cells coloured on a scale from the
// smallest to the largest finite value (NaN: grey), marked points over them and a boundary
// drawn as segments between cells, with a colour bar.
struct HeatMap {
    std::string title, x_label, y_label, value_label, boundary_label;
    double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
    size_t nx = 0, ny = 0;
    std::vector<double> cells;  // row after row from y0 up, each nx from x0 right
    struct Mark {
        double x, y;
        bool filled;      // hollow: a point that fails (an infeasible evaluation)
        bool highlighted; // drawn larger (the best)
        std::string tip;
    };
    std::vector<Mark> marks;
    struct Segment {
        double xa, ya, xb, yb;
    };
    std::vector<Segment> boundary;  // in data units
};
std::string svg_heat_map(const HeatMap &m);

}  // namespace hil
