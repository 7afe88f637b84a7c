// SPDX-License-Identifier: MIT
// Case matrices (`matrix:`): one case expanded, at the YAML level and before parsing, over
// values of its keys (a product of `values` lists, or N random draws from stated
// distributions). Each instance is the case's YAML with the matrix key removed, the name
// NAME@K and every varied path set; the ordinary case parser then checks it, so an
// instance written out is exactly what ran. The draws are a fixed PRNG (SplitMix64) and
// algorithm (Box-Muller), not the standard library's implementation-defined distributions.
#pragma once
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hil/sensor_truth.hpp"  // splitmix64 (Steele, Lea, Flood 2014): the draws' hash, as the sensor noise's
#include "yaml_reader.hpp"

namespace hil {

struct Case;

constexpr size_t kMaxMatrixInstances = 10000;  // a campaign larger than this is split into cases

// One varied key: its dotted path (faults[0].start_s, rig.mass_kg, sensors.gyro_bias_dps[0],
// params.kp, seed) and where its values come from.
struct MatrixAxis {
    enum Kind { Values, Uniform, Normal, Integers, Choice };
    std::string path;
    int line = 0;
    Kind kind = Values;
    std::vector<YAML::Node> values;     // values, choice: as written
    double a = 0, b = 0;                // uniform [a, b); normal mean a, standard deviation b; integers [a, b]
    std::optional<std::pair<double, double>> clip;  // normal: clamped into [lo, hi]
    bool relative = false;              // the value is a factor on the key's nominal value
};

// A criterion on a campaign's statistics: `METRIC: {p99: {max: 10}}`, or the share of
// instances that passed every criterion (`pass_fraction: {min: 0.99}`, metric "").
struct CampaignCriterion {
    std::string metric, stat;  // stat: pass_fraction, min, max, mean, p50, p95, p99, worst
    std::optional<double> min, max;
    int line = 0;
};

struct CaseMatrix {
    bool present = false;
    int line = 0;
    std::string base_name;  // the case's name; instance K is BASE@K
    uint64_t seed = 1;      // the draws' seed
    unsigned draws = 0;     // 0: the product of every axis's values
    std::vector<MatrixAxis> axes;
    size_t instances = 0;
    std::vector<std::string> metrics;          // metrics the statistics show beyond those judged
    std::vector<CampaignCriterion> criteria;   // pass_fraction {min: 1} first unless given
};

// The case's `matrix:` key checked (paths, distributions, caps); present false if it has none.
// Throws InputError naming the file and line.
CaseMatrix read_matrix(const Reader &r, const YAML::Node &root);

// The case without its matrix key (what every instance starts from), as YAML text.
std::string matrix_base_yaml(const YAML::Node &root);

struct MatrixInstance {
    size_t index = 0;
    std::string name;  // BASE@K
    std::string yaml;  // the instance's case file
    std::vector<std::pair<std::string, std::string>> values;  // path, value as written into it
};
// Instance k of the matrix; `base` is the parsed base case (a relative axis's nominal value).
// Throws InputError naming the axis's line for a path the case does not have.
MatrixInstance matrix_instance(const Reader &r, const YAML::Node &root, const CaseMatrix &m, size_t k, const Case &base);

// "pass_fraction", "min", ...: the statistics a campaign criterion may name.
const std::vector<std::string> &campaign_stat_names();
// The matrix key's schema (docs/CASES.md).
std::string matrix_schema_markdown();

}  // namespace hil
