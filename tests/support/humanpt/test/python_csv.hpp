#pragma once
// Test support: load a CSV with pandas.read_csv(path) and numpy.genfromtxt(path, delimiter=",",
// names=True), both with their default arguments, as a user's script would, and report what each saw.
#include "process.hpp"

#include <cstdlib>
#include <filesystem>
#include <string>

namespace humanpt::test {

/// Debian's interpreter (python3-pandas installs there), else the first python3 on PATH.
inline std::string python_exe() {
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

/// True if python3 can import pandas and numpy (Debian python3-pandas, python3-numpy).
inline bool have_pandas() { return run_shell(python_exe() + " -c 'import pandas, numpy'").code == 0; }

/// What both libraries read: the column names (comma-joined, as pandas gives them), the row count
/// each found and whether numpy's names equal pandas's. `error` holds the Python output on failure.
struct PythonCsv {
  bool ok = false;
  std::string columns;
  long pandas_rows = -1, numpy_rows = -1;
  bool same_names = false;
  std::string error;
};

inline PythonCsv load_with_pandas_and_numpy(const std::filesystem::path& csv) {
  // numpy's genfromtxt turns a one-row file into a 0-d array: atleast_1d counts it as one row.
  const std::string script =
      "import sys, pandas, numpy\n"
      "d = pandas.read_csv(sys.argv[1])\n"
      "a = numpy.atleast_1d(numpy.genfromtxt(sys.argv[1], delimiter=',', names=True))\n"
      "print('columns=' + ','.join(d.columns))\n"
      "print('pandas_rows=%d' % len(d))\n"
      "print('numpy_rows=%d' % len(a))\n"
      "print('same_names=%d' % (list(a.dtype.names) == list(d.columns)))\n";
  const std::filesystem::path py = std::filesystem::temp_directory_path() / ("humanpt_load_csv_" + std::to_string(getpid()) + ".py");
  { std::ofstream(py) << script; }
  const Shell s = run_shell(python_exe() + " " + py.string() + " '" + csv.string() + "'");
  std::filesystem::remove(py);
  PythonCsv r;
  if (s.code != 0) {
    r.error = s.out;
    return r;
  }
  std::stringstream ss(s.out);
  for (std::string line; std::getline(ss, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string k = line.substr(0, eq), v = line.substr(eq + 1);
    if (k == "columns") r.columns = v;
    if (k == "pandas_rows") r.pandas_rows = std::stol(v);
    if (k == "numpy_rows") r.numpy_rows = std::stol(v);
    if (k == "same_names") r.same_names = v == "1";
  }
  r.ok = true;
  return r;
}

}  // namespace humanpt::test
