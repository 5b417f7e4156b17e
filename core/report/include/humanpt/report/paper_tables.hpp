#pragma once
// The error tables of the source paper (section 6, Tables 1-3), as published, for comparison.
// Columns x y z (mm), yaw pitch roll (deg) of X_WG. The paper gives SD only for the static test.
#include <humanpt/geometry.hpp>
#include <humanpt/report/error_stats.hpp>

#include <optional>
#include <string>
#include <vector>

namespace humanpt::report {

struct PaperTable {
  std::string experiment;          ///< "static", "circle" or "trapezium"
  int number = 0;                  ///< table number in the paper
  std::string caption;
  AxisValues me{}, mae{}, max_e{};
  std::optional<AxisValues> sd;    ///< Table 1 only
  std::optional<std::size_t> samples;  ///< state vectors recorded, when the paper says (static: 106)
};

/// All three tables, in paper order.
const std::vector<PaperTable>& paper_tables();
/// Table by experiment name, or nullptr for another name.
const PaperTable* find_paper_table(const std::string& experiment);
/// Table by experiment name. @throws std::invalid_argument naming the experiment and the valid names.
const PaperTable& paper_table(const std::string& experiment);

/// The static TOB's state in W as given by the paper (x 236.132, ..., roll -4.535).
StateVector paper_static_truth();

}  // namespace humanpt::report
