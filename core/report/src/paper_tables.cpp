#include <humanpt/report/paper_tables.hpp>

#include <stdexcept>

namespace humanpt::report {

// Values copied from the paper's text (shared/paper/000_350b8422f14a0a96.txt, Tables 1-3).
// Table 1's ME row is ~1e-13: the paper's static "truth" is evidently the mean of its samples.
const std::vector<PaperTable>& paper_tables() {
  static const std::vector<PaperTable> tables = {
      {"static", 1, "Errors and standard deviation as PSVS tracks the TOB found in a static location",
       {1.13e-13, -4.3e-15, 2.44e-14, -6.1e-16, 1.0e-15, -8.8e-15},
       {0.0089, 0.0412, 0.0949, 0.0056, 0.0026, 0.0039},
       {0.0369, 0.1403, 0.352, 0.2972, 0.1401, 0.2041},
       AxisValues{0.0116, 0.0508, 0.1170, 0.0290, 0.0137, 0.0199},
       106},
      {"circle", 2, "Errors as PSVS tracks the TOB following a circular path",
       {0.0436, 0.1093, -0.294, 0.1795, -0.0472, -0.1662},
       {0.2466, 0.4843, 0.3048, 0.6212, 0.4581, 0.4313},
       {1.1477, 1.7052, 1.0210, 1.8740, 1.7380, 0.8604},
       std::nullopt,
       std::nullopt},
      {"trapezium", 3, "Errors as PSVS tracks the TOB following a trapezium-shaped path",
       {0.1376, -0.428, -4e-4, 0.0007, -7e-4, 0.0008},
       {0.9949, 0.7873, 0.392, 0.822, 0.8333, 1.0736},
       {3.934, 3.8898, 1.344, 3.181, 2.588, 3.276},
       std::nullopt,
       std::nullopt},
  };
  return tables;
}

const PaperTable* find_paper_table(const std::string& experiment) {
  for (const auto& t : paper_tables())
    if (t.experiment == experiment) return &t;
  return nullptr;
}

const PaperTable& paper_table(const std::string& experiment) {
  if (const PaperTable* t = find_paper_table(experiment)) return *t;
  throw std::invalid_argument("no paper table for experiment '" + experiment +
                              "' (expected static, circle or trapezium)");
}

StateVector paper_static_truth() { return {236.132, 1248.772, 85.284, -2.598, -0.883, -4.535}; }

}  // namespace humanpt::report
